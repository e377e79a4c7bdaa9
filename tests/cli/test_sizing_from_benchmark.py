"""The size estimate's constants come from the benchmark: benchmarks/sizing.py fits them from measured runs and
writes ``fvthermal/data/sizing.toml``, and the estimate reads nothing else.

* Runs made to follow the estimate's own model (a start-up, a build and a history per volume; per solver a fixed
  part and a part per volume, per step or per run, a resolved run's part per run, the averaged runs growing as
  duration^p), measured on a loaded machine (wall time three times the CPU time), are fitted and written by the
  benchmark's own ``fit`` and ``write``; the estimate read from that file gives back every fitted run's CPU time
  and memory (to the file's 6 digits) and the exponent.
* The committed file is the benchmark's output: its header names the benchmark, it has exactly the tables and keys
  that ``fit`` writes, one per solver of the solver table, and no other (a solver whose runs failed at the last
  fit, named in the header, keeps its earlier table).
"""

import math

import pytest

from fvthermal.commands import _sizing
from fvthermal.damper.solver_table import get_solver, solver_names


TRUE = {"resolved": dict(memory_fixed_B=2e6, memory_per_volume_B=9000.0, run_fixed_s=1.2, step_fixed_s=2e-3,
                         step_per_volume_s=3e-7),
        "averaged": dict(memory_fixed_B=1e7, memory_per_volume_B=12000.0, run_fixed_s=1.5, run_per_volume_s=4e-4),
        "steady": dict(memory_fixed_B=3e6, memory_per_volume_B=7000.0, run_fixed_s=2.5, run_per_volume_s=3e-4)}
BASE = dict(startup_s=2.5, memory_B=1.1e8, build_per_volume_s=6e-5, build_per_volume_B=5000.0, equations_per_volume_s=0.01,
            equations_per_volume_B=80000.0, history_per_volume_output_B=40.0, reference_samples=2048)
P = 0.3


def _synthetic(solver, rod, duration, dt):
    """A run that follows the model exactly, with the constants of TRUE."""
    kind = get_solver(solver).kind
    c, n = TRUE[kind], rod + 14
    outputs = 2 if kind == "steady" else _sizing.output_count(duration, 60.0)
    mem = BASE["memory_B"] + c["memory_fixed_B"] + n * c["memory_per_volume_B"] + n * outputs * BASE["history_per_volume_output_B"]
    t = BASE["startup_s"] + n * BASE["build_per_volume_s"]
    if kind == "resolved":
        t += c["run_fixed_s"] + duration / (dt or _sizing.default_dt(solver)) * (c["step_fixed_s"] + n * c["step_per_volume_s"])
    else:
        g = (duration / 6000.0 if solver != "windowed" else duration / 120.0) ** P if kind == "averaged" else 1.0
        t += (c["run_fixed_s"] + n * c["run_per_volume_s"]) * g
    # a loaded machine: the run got a third of a core
    return {"volumes": n, "wall_s": 3.0 * t, "cpu_s": t, "peak_B": mem, "solver": solver, "rod": rod, "duration_s": duration, "dt_s": dt}


@pytest.fixture
def fitted_file(tmp_path, monkeypatch, repo_script):
    bench = repo_script("benchmarks/sizing.py")
    plan = bench.PLAN["quick"]
    runs = {s: [_synthetic(s, *r) for r in rs] for s, rs in plan.items()}
    consts = bench.fit(runs, BASE)
    f = tmp_path / "sizing.toml"
    bench.write(consts, BASE, f, quick=True)
    monkeypatch.setattr(_sizing, "DATA_FILE", f)
    _sizing.constants.cache_clear()
    yield runs, consts, f
    _sizing.constants.cache_clear()


def test_the_estimate_gives_back_the_runs_the_benchmark_fitted(fitted_file):
    runs, consts, f = fitted_file
    assert "benchmarks/sizing.py" in f.read_text(encoding="utf-8")
    assert _sizing.constants()["base"]["startup_s"] == pytest.approx(BASE["startup_s"])
    for solver, rs in runs.items():
        kind = get_solver(solver).kind
        if kind == "averaged":
            assert _sizing.solver_constants(solver)["duration_exponent"] == pytest.approx(P, rel=1e-5)
        for r in rs:
            est = _sizing.estimate(r["volumes"], solver, r["duration_s"], r["dt_s"])
            assert est["time_s"] == pytest.approx(r["cpu_s"], rel=1e-5), (solver, r)
            assert est["memory_B"] == pytest.approx(r["peak_B"], rel=1e-5), (solver, r)
    # a constant changed in the file changes the estimate: nothing is taken from elsewhere
    text = f.read_text(encoding="utf-8")
    old = f"step_per_volume_s = {consts['implicit']['step_per_volume_s']:.6g}"
    head, table = text.split('[solver."implicit"]', 1)
    assert old in table
    table = table.replace(old, f"step_per_volume_s = {2 * consts['implicit']['step_per_volume_s']:.6g}", 1)
    f.write_text(head + '[solver."implicit"]' + table, encoding="utf-8")
    _sizing.constants.cache_clear()
    r = runs["implicit"][1]
    est = _sizing.estimate(r["volumes"], "implicit", r["duration_s"], r["dt_s"])
    work = r["duration_s"] / _sizing.default_dt("implicit") * r["volumes"] * TRUE["resolved"]["step_per_volume_s"]
    assert est["time_s"] - r["cpu_s"] == pytest.approx(work, rel=1e-4)


def test_the_committed_file_is_the_benchmarks_output(repo_script):
    _sizing.constants.cache_clear()
    text = _sizing.DATA_FILE.read_text(encoding="utf-8")
    assert text.startswith("# The size estimate's constants") and "measured by benchmarks/sizing.py" in text
    c = _sizing.constants()
    bench = repo_script("benchmarks/sizing.py")
    plan = bench.PLAN["quick"]
    runs = {s: [_synthetic(s, *r) for r in rs] for s, rs in plan.items()}
    keys = {s: set(v) for s, v in bench.fit(runs, BASE).items()}
    assert set(c["solver"]) == set(keys) == {s for s in solver_names() if s in plan}
    kept = set()  # solvers whose runs failed at the last fit keep their earlier tables (the header says which)
    for line in text.splitlines():
        if line.startswith("# Kept from the previous file"):
            kept = {x.strip() for x in line.split(":", 1)[1].split(",")}
    assert len(kept) < len(keys)
    for s, v in c["solver"].items():
        assert set(v) == keys[s] or (s in kept and set(v) <= keys[s]), s
        assert all(math.isfinite(x) and x >= 0 for x in v.values()), s
    assert set(c["base"]) == set(BASE)
