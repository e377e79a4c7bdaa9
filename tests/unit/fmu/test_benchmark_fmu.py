"""benchmarks/fmu.py runs alone and writes its documented section (no timing is asserted)."""

import pytest


def test_fmu_benchmark_smoke_section(repo_script):
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    mod = repo_script("benchmarks/fmu.py")
    sec = mod.section(smoke=True, duration=12.0, step=0.01)
    loop = sec["fmpy_loop"]
    for key in ("real_time_factor", "real_time_factor_cpu", "us_per_step", "thermal_share", "get_set_floor_us"):
        assert loop[key] > 0, key
    assert set(sec["target"]["fmu_real_time_factor"]) >= {"target", "measured", "met"}
