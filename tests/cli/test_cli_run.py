"""``fvthermal run`` and ``fvthermal equations``: the output contract (README) and the result folder."""

import csv
import io
import json
import math
import re
import shutil
import sys

import pytest

from fvthermal import cli

VOLUMES = ["rco", "bco", "reco", "air", "pt", "p", "ptfe", "bv", "g1", "g2",
           "rt1", "rt2", "rt3", "rt4", "r1", "r2", "r3"]
PROBES = ["T_top", "T_int", "T_low", "T_rod"]


def _run(capsys, *args):
    rc = cli.main(list(args))
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """One 600 s run to a fresh folder (module-scoped: the JSON is read by several tests)."""
    out = tmp_path_factory.mktemp("cli") / "result"
    cap = pytest.MonkeyPatch()
    buf_out, buf_err = io.StringIO(), io.StringIO()
    cap.setattr(sys, "stdout", buf_out)
    cap.setattr(sys, "stderr", buf_err)
    try:
        rc = cli.main(["run", "--json", "--out", str(out), "--duration", "600"])
    finally:
        cap.undo()
    return rc, buf_out.getvalue(), buf_err.getvalue(), out


def test_run_json_contract(first_run):
    rc, out, err, folder = first_run
    assert rc == 0, err
    s = json.loads(out)  # exactly one JSON object on stdout
    assert isinstance(s, dict)
    assert s["volumes"] == VOLUMES
    assert list(s["final_K"]) == VOLUMES
    assert list(s["probes_K"]) == PROBES
    for T in list(s["final_K"].values()) + list(s["probes_K"].values()):
        assert isinstance(T, float) and math.isfinite(T)
        assert 250.0 < T < 500.0  # kelvin, not °C
    ambient = 298.15
    assert all(T >= ambient - 1e-9 for T in s["final_K"].values())  # a heated damper in a 25 °C room
    e = s["energy"]
    assert {"input_J", "stored_J", "boundaries_J", "residual"} <= set(e)
    assert e["input_J"] > 0 and e["stored_J"] > 0 and e["boundaries_J"]["amb"] > 0
    assert abs(e["residual"]) <= 1e-6
    assert e["input_J"] == pytest.approx(e["stored_J"] + sum(e["boundaries_J"].values()), rel=1e-6)
    sv = s["solver"]
    assert sv["name"] == "periodic" and isinstance(sv["steps"], int) and sv["steps"] > 0 and sv["wall_s"] >= 0
    assert s["t_end_s"] == 600.0


def test_run_writes_history_csv(first_run):
    rc, out, _, folder = first_run
    assert rc == 0
    s = json.loads(out)
    assert s["out"] == str(folder)
    rows = list(csv.reader((folder / "history.csv").read_text().splitlines()))
    assert rows[0] == ["time_s"] + [f"{v}_K" for v in VOLUMES]
    times = [float(r[0]) for r in rows[1:]]
    assert times[0] == 0.0 and times[-1] == 600.0 and all(b > a for a, b in zip(times, times[1:]))
    last = dict(zip(rows[0][1:], map(float, rows[-1][1:])))
    for v in VOLUMES:
        assert last[f"{v}_K"] == pytest.approx(s["final_K"][v], rel=1e-9)


def test_second_run_to_the_same_folder_needs_force(first_run, capsys, tmp_path):
    rc, out, _, first = first_run
    assert rc == 0
    folder = tmp_path / "result"
    shutil.copytree(first, folder)  # work on a copy: the other tests read the first result
    before = (folder / "history.csv").read_bytes()
    rc, o, err = _run(capsys, "run", "--json", "--out", str(folder), "--duration", "300")
    assert rc == 2
    assert o == ""
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and lines[0].startswith("fvthermal: error: ") and "--force" in lines[0]
    assert "Traceback" not in err
    assert (folder / "history.csv").read_bytes() == before  # the first result is intact
    rc, o, err = _run(capsys, "run", "--json", "--out", str(folder), "--duration", "300", "--force")
    assert rc == 0, err
    assert json.loads(o)["t_end_s"] == 300.0
    rows = list(csv.reader((folder / "history.csv").read_text().splitlines()))
    assert float(rows[-1][0]) == 300.0  # replaced


def test_run_table_output(tmp_path, capsys):
    rc, out, err = _run(capsys, "run", "--out", str(tmp_path / "t"), "--duration", "600", "--quiet")
    assert rc == 0, err
    for p in PROBES:
        assert f"{p} [°C]" in out
    # the stabilisation lines: probe, a °C value between room temperature and boiling, the volume read
    stab = re.findall(r"^\s+(T_\w+)\s+(-?\d+\.\d+) °C\s+\(volume (\w+)\)$", out, flags=re.M)
    assert [m[0] for m in stab] == PROBES
    assert all(25.0 <= float(m[1]) < 100.0 for m in stab)
    assert [m[2] for m in stab] == ["rt4", "rt3", "rt2", "r3"]
    assert "Energy: input" in out and "residual" in out
    assert f"Results: {tmp_path / 't'}" in out


def test_equations_json(capsys):
    rc, out, err = _run(capsys, "equations", "--format", "json")
    assert rc == 0, err
    d = json.loads(out)
    assert d["volumes"] == VOLUMES
    assert list(d["equations"]) == VOLUMES
    for v, tex in d["equations"].items():
        assert tex.strip() and "=" in tex and f"T_{{{v}}}" in tex


@pytest.mark.parametrize("fmt,marker", [("latex", r"\begin{equation}"), ("markdown", "| volume | energy equation |")])
def test_equations_latex_and_markdown(capsys, fmt, marker):
    rc, out, err = _run(capsys, "equations", "--format", fmt)
    assert rc == 0, err
    assert out.strip() and marker in out
    for v in VOLUMES:
        assert f"T_{{{v}}}" in out
    if fmt == "latex":
        assert out.count(r"\begin{equation}") == len(VOLUMES)
        assert r"\documentclass" in out and r"\end{document}" in out


def test_run_explicit_solver(tmp_path, capsys):
    rc, out, err = _run(capsys, "run", "--solver", "explicit", "--dt", "0.01", "--duration", "15", "--json",
                        "--out", str(tmp_path / "e"))
    assert rc == 0, err
    s = json.loads(out)
    assert s["solver"]["name"] == "explicit"
    assert s["solver"]["steps"] == 1500  # one cycle of the test wave (10 s bi-frequency + 5 s single)
    assert s["solver"]["dt"] == 0.01
    assert s["t_end_s"] == 15.0
    assert abs(s["energy"]["residual"]) <= 1e-9
    assert all(math.isfinite(T) for T in s["final_K"].values())
