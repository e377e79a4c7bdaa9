"""Issue 20 on result folders: a run whose ledger does not close is failed (exit 1, marked, nothing lost);
--plot's pictures are inside the folder before COMPLETE; a killed run's temporary folder is cleaned; the
output folder is checked before the run; corrupt result files give one line naming the file."""

import dataclasses
import json
import os
import subprocess
import sys

import pytest

from fvthermal import cli
from fvthermal import results as R
from fvthermal.damper import run as damper_run_mod


def _break_ledger(monkeypatch, residual=0.74):
    real = damper_run_mod.run_model

    def fake(model, *a, **k):
        res = real(model, *a, **k)
        led = dataclasses.replace(res.solution.ledger, residual=residual)
        return dataclasses.replace(res, solution=dataclasses.replace(res.solution, ledger=led))

    monkeypatch.setattr(damper_run_mod, "run_model", fake)


def test_a_run_whose_ledger_does_not_close_fails_and_keeps_the_earlier_result(tmp_path, monkeypatch, capsys):
    out = tmp_path / "r"
    assert cli.main(["run", "--duration", "60", "--quiet", "--out", str(out)]) == 0
    before = (out / "summary.json").read_bytes()
    capsys.readouterr()
    _break_ledger(monkeypatch)
    rc = cli.main(["run", "--duration", "60", "--quiet", "--force", "--out", str(out)])
    err = capsys.readouterr().err.strip()
    assert rc == 1
    assert len(err.splitlines()) == 1 and "energy ledger does not close" in err and "0.74" in err and "1e-06" in err
    assert (out / "summary.json").read_bytes() == before  # the earlier result is not lost
    failed = tmp_path / "r.failed"
    assert (failed / "FAILED").is_file() and str(failed) in err
    assert json.loads((failed / "summary.json").read_text())["failed"].startswith("the energy ledger")
    assert json.loads((failed / "COMPLETE").read_text())["failed"]
    assert R.load_result(failed).failed
    # a new folder: written, marked
    rc = cli.main(["run", "--duration", "60", "--quiet", "--out", str(tmp_path / "n")])
    assert rc == 1 and (tmp_path / "n" / "FAILED").is_file()
    assert R.ledger_failure(R.load_result(out).solution) is None


def test_plots_are_part_of_the_folder_before_complete(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    seen = {}
    real = R._write_marker

    def spy(d, files, *args, **kwargs):
        seen["pngs"] = sorted(p.name for p in d.glob("*.png"))
        seen["files"] = list(files)
        return real(d, files, *args, **kwargs)

    monkeypatch.setattr(R, "_write_marker", spy)
    cfg = tmp_path / "t.toml"
    cfg.write_text('title = "cost in $$"\n[[probe]]\nname = "T$^$"\npart = "rod"\nposition_m = 0.2\n')
    assert cli.main(["run", str(cfg), "--duration", "60", "--quiet", "--plot", "--out", str(tmp_path / "p")]) == 0
    assert seen["pngs"] == ["ledger.png", "probes.png", "profiles.png"]
    assert {"ledger.png", "probes.png", "profiles.png"} <= set(seen["files"])
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_a_killed_runs_temporary_folder_is_removed_by_the_next_run(tmp_path, capsys):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f".r.{dead.pid}-0123456789ab.tmp"
    stale.mkdir()
    (stale / "summary.json").write_text("{}")
    mine = tmp_path / f".r.{os.getpid()}-0123456789ab.tmp"  # a live writer's: kept
    mine.mkdir()
    other = tmp_path / f".other.{dead.pid}-0123456789ab.tmp"  # another folder's: kept
    other.mkdir()
    assert cli.main(["run", "--duration", "60", "--quiet", "--out", str(tmp_path / "r")]) == 0
    assert not stale.exists() and mine.exists() and other.exists()


def test_an_unwritable_output_folder_is_refused_before_the_run(tmp_path, monkeypatch, capsys):
    calls = []
    monkeypatch.setattr(damper_run_mod, "run_model", lambda *a, **k: calls.append(1))
    real_mkdir = os.mkdir

    def ro(path, *a, **k):
        if str(path).startswith(str(tmp_path / "ro")):
            raise PermissionError(13, "Permission denied", str(path))
        return real_mkdir(path, *a, **k)

    (tmp_path / "ro").mkdir()
    monkeypatch.setattr(R.os, "mkdir", ro)
    assert cli.main(["run", "--quiet", "--out", str(tmp_path / "ro" / "x")]) == 2
    err = capsys.readouterr().err.strip()
    assert "cannot create it in" in err and "Permission denied" in err and len(err.splitlines()) == 1
    assert calls == []  # nothing computed


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    out = tmp_path_factory.mktemp("corrupt") / "run"
    assert cli.main(["run", "--duration", "60", "--quiet", "--out", str(out)]) == 0
    return out


def _corrupt_npz_flip(b: bytes) -> bytes:
    b = bytearray(b)
    for i in range(len(b) // 3, len(b) // 3 + 64):
        b[i] ^= 0xFF
    return bytes(b)


@pytest.mark.parametrize("name, damage, needle", [
    ("solution.npz", lambda b: b[: len(b) // 2], "solution.npz"),
    ("solution.npz", lambda b: b"", "empty"),
    ("solution.npz", _corrupt_npz_flip, "solution.npz"),
    ("solution.npz", lambda b: os.urandom(4096), "not a numpy .npz archive"),
    ("summary.json", lambda b: b[:-20], "not valid JSON"),
    ("summary.json", lambda b: b"[1, 2]", "not an object"),
    ("config.toml", lambda b: b + b"\n[[[", "not valid TOML"),
    ("probes.csv", lambda b: b.replace(b"\n", b"\nx,", 1), "probes.csv"),
    ("summary.json", lambda b: b"\xff\xfe" + b, "not UTF-8"),
])
def test_plot_on_a_corrupt_result_is_one_line_naming_the_file(saved, tmp_path, capsys, name, damage, needle):
    import shutil

    d = tmp_path / "copy"
    shutil.copytree(saved, d)
    (d / name).write_bytes(damage((d / name).read_bytes()))
    capsys.readouterr()
    assert cli.main(["plot", str(d)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert name in err and needle in err and "unsafe" not in err.lower()
