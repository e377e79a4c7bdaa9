"""Fixtures shared by every test directory."""

import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


@pytest.fixture
def repo_script():
    """Load a script of the repository that is not part of a package (``benchmarks/run.py``, ``scripts/*.py``) as a
    module: ``repo_script("benchmarks/sizing.py")``. Each call loads it afresh."""

    def load(relpath: str, name: str | None = None):
        path = ROOT / relpath
        spec = importlib.util.spec_from_file_location(name or "fvthermal_script_" + path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return mod

    return load
