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
