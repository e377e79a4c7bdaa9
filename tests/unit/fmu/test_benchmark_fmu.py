"""benchmarks/fmu.py runs alone and writes its documented section (no timing is asserted)."""

import importlib.util
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_fmu_benchmark_smoke_section():
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    spec = importlib.util.spec_from_file_location("bench_fmu", ROOT / "benchmarks" / "fmu.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    sec = mod.section(smoke=True, duration=12.0, step=0.01)
    loop = sec["fmpy_loop"]
    for key in ("real_time_factor", "real_time_factor_cpu", "us_per_step", "thermal_share", "get_set_floor_us"):
        assert loop[key] > 0, key
    assert set(sec["target"]["fmu_real_time_factor"]) >= {"target", "measured", "met"}
