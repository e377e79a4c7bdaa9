"""Result folders: exact round trip, atomic writes, refusals."""

import csv
import json
import math
import shutil
import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fvthermal
from fvthermal import results as R
from fvthermal.results import (
    IncompleteResultError,
    ResultExistsError,
    check_output_dir,
    damper_profiles,
    load_result,
    toml_dumps,
    write_damper_result,
    write_result,
)
from fvthermal.solution import EnergyLedger, Solution, SolverStats


def args_of(run):
    m = run.model
    return dict(solution=run.solution, summary=run.summary(), config_resolved=m.config.resolved(),
                probes=dict(run.probe_history_K), profiles=damper_profiles(m))


def assert_same_solution(a: Solution, b: Solution):
    for k in ("t", "T", "M"):
        x, y = getattr(a, k), getattr(b, k)
        assert x.dtype == y.dtype and x.shape == y.shape
        assert x.tobytes() == y.tobytes(), k  # to the bit
    for k in ("Q", "source_Q"):
        x, y = getattr(a, k), getattr(b, k)
        assert (x is None) == (y is None), k
        if x is not None:
            assert x.tobytes() == y.tobytes() and x.shape == y.shape, k
    assert a.names == b.names and a.path_names == b.path_names
    assert a.source_names == b.source_names and a.boundary_names == b.boundary_names
    assert a.ledger == b.ledger
    assert a.stats == b.stats
    assert a.meta == b.meta


def leftovers(parent):
    """Everything in ``parent`` (hidden temporary folders included)."""
    return sorted(p.name for p in parent.iterdir())


# ------------------------------------------------------------------ round trip
def test_round_trip_is_exact(damper_run, tmp_path):
    out = write_result(tmp_path / "run", **args_of(damper_run))
    assert out == tmp_path / "run"
    assert leftovers(tmp_path) == ["run"]  # no temporary folder left behind
    got = load_result(out)
    assert isinstance(got.solution, Solution)
    assert got.solution.Q is not None
    assert_same_solution(got.solution, damper_run.solution)
    assert got.solution["rco"].tobytes() == damper_run.solution["rco"].tobytes()
    assert got.config == damper_run.model.config.resolved()
    summary = damper_run.summary()
    assert got.summary == {**json.loads(json.dumps(summary)), "version": fvthermal.__version__}
    assert set(got.probes) == set(damper_run.probe_history_K)
    for k, v in damper_run.probe_history_K.items():
        assert got.probes[k].tobytes() == np.asarray(v, dtype=float).tobytes()  # the CSV is exact too
        np.testing.assert_allclose(got.probes_C[k], v - 273.15)
    assert got.profiles == damper_profiles(damper_run.model)
    assert got.profiles["reserve_tube"]["names"][0] == "rt1"
    assert got.path == out


def test_files_and_marker(saved_result):
    names = {p.name for p in saved_result.iterdir()}
    assert names == {"config.toml", "summary.json", "solution.npz", "history.csv", "probes.csv", "profiles.json",
                     "ledger.json", "solver.json", "reservoir.csv", "COMPLETE"}
    marker = json.loads((saved_result / "COMPLETE").read_text())
    assert marker["format"] == R.FORMAT and marker["version"] == fvthermal.__version__
    assert set(marker["files"]) == names - {"COMPLETE"}
    ledger = json.loads((saved_result / "ledger.json").read_text())
    assert set(ledger) == {"input_J", "sources_J", "stored_J", "stored_by_volume_J", "boundaries_J", "residual"}
    solver = json.loads((saved_result / "solver.json").read_text())
    assert solver["name"] == "periodic-averaged" and "wall_s" in solver


def test_csv_headers_have_units(saved_result, damper_run):
    sol = damper_run.solution
    with open(saved_result / "history.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time_s", *(f"{n}_K" for n in sol.names)]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (len(sol.t), 1 + len(sol.names))
    assert np.array_equal(data[:, 0], sol.t) and np.array_equal(data[:, 1:], sol.T)
    with open(saved_result / "probes.csv", newline="") as f:
        rows = list(csv.reader(f))
    probes = [p.name for p in damper_run.model.probes]
    assert rows[0] == ["time_s", *(f"{p}_K" for p in probes), *(f"{p}_C" for p in probes)]
    data = np.array(rows[1:], dtype=float)
    np.testing.assert_allclose(data[:, 1:1 + len(probes)] - 273.15, data[:, 1 + len(probes):], rtol=0, atol=1e-9)


def test_steady_state_inf_time_is_valid_json_and_reads_back(steady_run, tmp_path):
    assert math.isinf(steady_run.solution.t[-1])
    out = write_damper_result(tmp_path / "steady", steady_run)
    text = (out / "summary.json").read_text()
    assert "Infinity" not in text and "NaN" not in text
    summary = json.loads(text)  # strict JSON
    assert summary["t_end_s"] is None
    got = load_result(out)
    assert got.solution.Q is None and got.solution.source_Q is None
    assert_same_solution(got.solution, steady_run.solution)
    assert got.solution.t[-1] == np.inf
    assert got.summary["t_end_s"] is None
    with open(out / "history.csv", newline="") as f:
        last = list(csv.reader(f))[-1]
    assert float(last[0]) == np.inf


def tiny_solution(T=None, t=(0.0, 1.0), Q=True):
    t = np.asarray(t, dtype=float)
    T = np.array([[300.0, 310.0], [301.0, 305.0]]) if T is None else np.asarray(T, dtype=float)
    return Solution(t=t, T=T, names=["a", "b"], M=np.ones_like(T), path_names=["a-b"],
                    Q=np.array([[-10.0], [-4.0]]) if Q else None, source_names=[], source_Q=None,
                    ledger=EnergyLedger.close({}, {"a": 1.0, "b": -1.0}, {}),
                    stats=SolverStats("test", steps=1, extra={"note": "x", "tol": np.float64(1e-9)}), boundary_names=[],
                    meta={"k": [1, 2]})


def test_small_solution_without_probes_or_profiles(tmp_path):
    sol = tiny_solution(Q=False)
    out = write_result(tmp_path / "r", solution=sol, summary={"n": np.int64(2), "x": np.array([1.5, np.inf])},
                       config_resolved={"title": "t"})
    assert not (out / "probes.csv").exists() and not (out / "profiles.json").exists()
    got = load_result(out)
    assert got.probes == {} and got.profiles == {}
    assert got.summary == {"n": 2, "x": [1.5, None], "version": fvthermal.__version__}
    assert got.solution.stats.extra == {"note": "x", "tol": 1e-9}
    assert_same_solution(got.solution, sol)


# ------------------------------------------------------------------ atomicity
STEPS = ["_write_config", "_write_summary", "_write_npz", "_write_history_csv", "_write_probes_csv",
         "_write_profiles", "_write_ledger", "_write_solver", "_write_marker"]


class Boom(RuntimeError):
    pass


def boom(*a, **k):
    raise Boom("simulated failure")


@pytest.mark.parametrize("step", STEPS)
def test_interrupted_write_leaves_nothing(damper_run, tmp_path, monkeypatch, step):
    monkeypatch.setattr(R, step, boom)
    with pytest.raises(Boom):
        write_result(tmp_path / "run", **args_of(damper_run))
    assert not (tmp_path / "run").exists()
    assert leftovers(tmp_path) == []  # the temporary folder was removed


def test_a_killed_write_leaves_only_a_hidden_incomplete_folder(damper_run, tmp_path, monkeypatch):
    """Without the clean-up (as after kill -9), the leftover is hidden and refuses to load."""
    monkeypatch.setattr(R, "_write_solver", boom)
    monkeypatch.setattr(R.shutil, "rmtree", lambda *a, **k: None)
    with pytest.raises(Boom):
        write_result(tmp_path / "run", **args_of(damper_run))
    left = list(tmp_path.iterdir())
    assert len(left) == 1 and left[0].name.startswith(".")
    assert not (left[0] / "COMPLETE").exists()
    with pytest.raises(IncompleteResultError, match="COMPLETE"):
        load_result(left[0])


def test_existing_folder_is_refused_without_force(saved_result, damper_run):
    before = {p.name: p.read_bytes() for p in saved_result.iterdir()}
    with pytest.raises(ResultExistsError, match="--force") as exc:
        write_damper_result(saved_result, damper_run)
    assert str(saved_result) in str(exc.value)
    assert isinstance(exc.value, FileExistsError)
    with pytest.raises(ResultExistsError):
        check_output_dir(saved_result)
    assert {p.name: p.read_bytes() for p in saved_result.iterdir()} == before


@pytest.mark.parametrize("failure", ["step", "swap"])
def test_a_failed_forced_write_keeps_the_old_result(damper_run, tmp_path, monkeypatch, failure):
    old = write_result(tmp_path / "run", solution=tiny_solution(), summary={"which": "old"}, config_resolved={})
    if failure == "step":
        monkeypatch.setattr(R, "_write_history_csv", boom)
    else:  # moving the new folder in fails after the old one was moved aside
        real = R._rename
        calls = []

        def flaky(src, dst):
            calls.append((src, dst))
            if len(calls) == 2:
                raise Boom("rename failed")
            real(src, dst)

        monkeypatch.setattr(R, "_rename", flaky)
    with pytest.raises(Boom):
        write_result(old, **args_of(damper_run), force=True)
    got = load_result(old)
    assert got.summary["which"] == "old"
    assert_same_solution(got.solution, tiny_solution())
    assert leftovers(tmp_path) == ["run"]


def test_forced_write_replaces(damper_run, tmp_path):
    old = write_result(tmp_path / "run", solution=tiny_solution(), summary={"which": "old"}, config_resolved={})
    write_damper_result(old, damper_run, force=True)
    assert "which" not in load_result(old).summary
    assert leftovers(tmp_path) == ["run"]


def test_force_replaces_only_result_folders(tmp_path):
    mine = tmp_path / "documents"
    mine.mkdir()
    (mine / "thesis.tex").write_text("precious")
    with pytest.raises(ResultExistsError, match="not an fvthermal result"):
        write_result(mine, solution=tiny_solution(), summary={}, config_resolved={}, force=True)
    assert (mine / "thesis.tex").read_text() == "precious"
    (tmp_path / "file").write_text("x")
    with pytest.raises(ResultExistsError, match="not a folder"):
        write_result(tmp_path / "file", solution=tiny_solution(), summary={}, config_resolved={}, force=True)
    empty = tmp_path / "empty"
    empty.mkdir()
    write_result(empty, solution=tiny_solution(), summary={}, config_resolved={}, force=True)
    assert (empty / "COMPLETE").is_file()


# ------------------------------------------------------------------ refusals
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_temperatures_are_refused(tmp_path, bad):
    T = np.array([[300.0, 310.0], [301.0, bad]])
    with pytest.raises(ValueError, match="volume 'b'"):
        write_result(tmp_path / "r", solution=tiny_solution(T), summary={}, config_resolved={})
    assert leftovers(tmp_path) == []


def test_non_finite_probe_or_heat_rate_is_refused(tmp_path):
    with pytest.raises(ValueError, match="probe 'T_top'"):
        write_result(tmp_path / "r", solution=tiny_solution(), summary={}, config_resolved={},
                     probes={"T_top": np.array([300.0, np.nan])})
    sol = tiny_solution()
    sol.Q[1, 0] = np.nan
    with pytest.raises(ValueError, match="path 'a-b'"):
        write_result(tmp_path / "r", solution=sol, summary={}, config_resolved={})
    with pytest.raises(ValueError, match="one per output time"):
        write_result(tmp_path / "r", solution=tiny_solution(), summary={}, config_resolved={}, probes={"x": [300.0]})
    assert leftovers(tmp_path) == []


def test_load_refuses_missing_and_incomplete_folders(tmp_path, saved_result):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_result(tmp_path / "nowhere")
    (tmp_path / "half").mkdir()
    (tmp_path / "half" / "summary.json").write_text("{}")
    with pytest.raises(IncompleteResultError, match="COMPLETE"):
        load_result(tmp_path / "half")
    copy = tmp_path / "copy"
    shutil.copytree(saved_result, copy)
    (copy / "history.csv").unlink()
    with pytest.raises(IncompleteResultError, match="history.csv"):
        load_result(copy)


# ------------------------------------------------------------------ TOML
def test_resolved_configurations_round_trip(damper_run):
    cfg = damper_run.model.config.with_overrides(**{
        "subdivision.rod": {"n": 6, "ratio": 0.5},
        "materials": {"steel x": {"rho_kg_m3": 7800.0, "cp_J_kgK": 460.0, "k_W_mK": 40.0}},
        "clamp": [{"name": "base", "target": "base", "fixture": {"length_m": 0.08, "area_m2": 0.0015, "conductivity_W_mK": 45.0}}],
    })
    tree = cfg.resolved()
    assert tomllib.loads(toml_dumps(tree)) == tree


def test_toml_details():
    d = {"a": None, "s": 'q"\\\n\t\x01\x7fé', "weird key.x": 1, "": 2, "f": [1e-300, -0.0, 1e300, math.inf, -math.inf],
         "n": np.float64(2.5), "i": np.int32(7), "arr": np.array([1, 2]), "mixed": [1, "x", [True], {"k": 1}],
         "t": {"u": {}, "v": [{"w": {"x": 1}, "list": [{"y": 2}, {}]}]}, "empty": []}
    back = tomllib.loads(toml_dumps(d))
    assert "a" not in back
    assert back["s"] == d["s"] and back["weird key.x"] == 1 and back[""] == 2
    assert back["f"] == d["f"] and back["n"] == 2.5 and back["i"] == 7 and back["arr"] == [1, 2]
    assert back["mixed"] == [1, "x", [True], {"k": 1}]
    assert back["t"] == {"u": {}, "v": [{"w": {"x": 1}, "list": [{"y": 2}, {}]}]}
    assert back["empty"] == []
    assert math.isnan(tomllib.loads(toml_dumps({"x": math.nan}))["x"])
    with pytest.raises(ValueError, match="None"):
        toml_dumps({"x": [1, None]})
    with pytest.raises(TypeError):
        toml_dumps({"x": object()})


_keys = st.text(st.characters(blacklist_categories=("Cs",)), max_size=8)
_scalars = (st.integers(-(2**63), 2**63 - 1) | st.floats(allow_nan=False) | st.booleans()
            | st.text(st.characters(blacklist_categories=("Cs",)), max_size=12))
_values = st.recursive(_scalars, lambda c: st.lists(c, max_size=4) | st.dictionaries(_keys, c, max_size=4), max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(st.dictionaries(_keys, _values | st.lists(st.dictionaries(_keys, _values, max_size=3), min_size=1, max_size=3),
                       max_size=6))
def test_toml_round_trip_property(doc):
    assert tomllib.loads(toml_dumps(doc)) == doc


def test_result_folder_gets_ordinary_permissions(tmp_path):
    """The temporary folder is a plain mkdir (umask), not mkdtemp's private 0700."""
    out = write_result(tmp_path / "r", solution=tiny_solution(), summary={}, config_resolved={})
    (tmp_path / "plain").mkdir()
    assert out.stat().st_mode == (tmp_path / "plain").stat().st_mode
