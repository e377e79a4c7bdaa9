"""A SIGKILLed local sweep leaves no pool worker behind (issue 20: they ran on for minutes)."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc (Linux)")


def _ppid_and_state(pid: int):
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    rest = text[text.rindex(")") + 2:].split()
    return int(rest[1]), rest[0]


def _descendants(root: int) -> set:
    parents = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            ps = _ppid_and_state(int(d))
            if ps:
                parents[int(d)] = ps[0]
    out, frontier = set(), {root}
    while frontier:
        frontier = {p for p, pp in parents.items() if pp in frontier} - out
        out |= frontier
    return out


def _alive(pid: int) -> bool:
    ps = _ppid_and_state(pid)
    return ps is not None and ps[1] not in ("Z", "X")


def test_killed_sweep_leaves_no_worker(tmp_path):
    # two workers, each on a point that takes far longer than the test (explicit steps of 1 ms over 10^4 s)
    argv = [sys.executable, "-m", "fvthermal.cli", "sweep", "--param", "oil.nu40_cSt=10,20", "--jobs", "2",
            "--solver", "explicit", "--duration", "10000", "--out", str(tmp_path / "s"), "--quiet"]
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[3])}
    proc = subprocess.Popen(argv, cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    workers = set()
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(workers) < 2:
            assert proc.poll() is None, proc.stderr.read().decode()
            workers = {p for p in _descendants(proc.pid) if _alive(p)}
            time.sleep(0.2)
        assert len(workers) >= 2, "the sweep did not start its workers"
        time.sleep(1.0)  # the workers are inside their points now
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(_alive(p) for p in workers):
            time.sleep(0.1)
        left = [p for p in workers if _alive(p)]
        assert not left, f"workers {left} outlived the killed sweep"
    finally:
        for p in _descendants(proc.pid) | {p for p in workers if _alive(p)} | ({proc.pid} if proc.poll() is None else set()):
            try:
                os.kill(p, signal.SIGKILL)
            except OSError:
                pass
        proc.stderr.close()


def test_a_point_whose_ledger_does_not_close_is_a_failed_row(short_cfg, tmp_path, monkeypatch):
    import dataclasses

    from fvthermal.damper import run as run_mod
    from fvthermal.studies.params import parse_params
    from fvthermal.studies.sweep import run_sweep

    real = run_mod.run_model

    def leaky(model, *a, **k):
        res = real(model, *a, **k)
        if model.config.get("oil.nu40_cSt") == 20:
            led = dataclasses.replace(res.solution.ledger, residual=1e-3)
            res = dataclasses.replace(res, solution=dataclasses.replace(res.solution, ledger=led))
        return res

    monkeypatch.setattr(run_mod, "run_model", leaky)
    s = run_sweep(short_cfg, parse_params(["oil.nu40_cSt=10,20"]), out=tmp_path / "s", jobs=1)
    assert s["ok"] == 1 and s["failed"] == 1
    assert "energy ledger does not close" in s["failures"][0]["error"] and s["failures"][0]["inputs"]
