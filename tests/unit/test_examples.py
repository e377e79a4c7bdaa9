"""The examples/ scripts run (short tests) and print what they promise."""

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("script,expect", [("rod_refinement.py", "rod N =  24"), ("add_clamp.py", "heat through the clamp"),
                                           ("new_layout.py", "16 volumes")])
def test_example_runs(tmp_path, script, expect):
    args = [sys.executable, str(EXAMPLES / script), "300"]
    if script == "new_layout.py":
        args.append(str(tmp_path / "layout.toml"))
    run = subprocess.run(args, capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    assert expect in run.stdout


def test_new_layout_writes_into_a_temporary_folder_not_the_checkout(tmp_path):
    before = sorted(p.name for p in EXAMPLES.iterdir())
    run = subprocess.run([sys.executable, str(EXAMPLES / "new_layout.py"), "60"], capture_output=True, text=True,
                         timeout=300, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    assert sorted(p.name for p in EXAMPLES.iterdir()) == before and not list(tmp_path.iterdir())
    written = Path(run.stdout.split("layout file: ", 1)[1].split("\n", 1)[0])
    assert written.is_file() and EXAMPLES not in written.parents
    written.unlink()
    written.parent.rmdir()


def test_fmu_example_drives_an_exported_fmu(tmp_path):
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from fvthermal.damper.config import load_config
    from fvthermal.fmu import build_fmu

    fmu = build_fmu(load_config(None), tmp_path / "damper.fmu")
    run = subprocess.run([sys.executable, str(EXAMPLES / "fmu_drive.py"), str(fmu), "12", "0.01"], capture_output=True,
                         text=True, timeout=300, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "T_top_K" in run.stdout and "x real time" in run.stdout and "thermal outputs at t = " in run.stdout
