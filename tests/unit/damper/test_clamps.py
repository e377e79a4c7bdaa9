"""Clamps of the damper to the test machine (issue 5; docs/model.md §9: conduction the paper names as missing).

A clamp adds conduction paths from the segments under its contact to the
machine side: G = w_i (1/(h_c A_c) + L_f/(k_f A_f))^-1, w_i the fraction of the
contact on segment i (Incropera §3.1: contact and fixture resistances in series).
The expected conductances below are recomputed from the clamp tables.
"""

import json
import math

import numpy as np
import pytest

import clamping
from fvthermal import cli
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.errors import ConfigError


def _ref_clamps(rod_length=0.4, **changes):
    out = []
    for c in clamping.reference_clamps(rod_length):
        d = clamping.clamp_to_dict(c)
        d.update(changes)
        out.append(d)
    return out


def _expected_G(d, cfg):
    """Series conductance [W/K] of a clamp table on the reference damper, from its numbers."""
    if d["target"] == "base":
        A = math.pi * cfg.get("geometry.reserve_tube.d_out_m") ** 2 / 4
    else:
        dia = cfg.get("geometry.rod.d_m") if d["target"] == "rod" else cfg.get("geometry.reserve_tube.d_out_m")
        A = math.pi * dia * d["contact_length_m"]
    Gc = d["contact_conductance_W_m2K"] * A
    f = d["fixture"]
    Gf = f["conductivity_W_mK"] * f["area_m2"] / f["length_m"]
    return 0.0 if Gc == 0 or Gf == 0 else 1.0 / (1.0 / Gc + 1.0 / Gf)


def _clamp_paths(sol, name):
    return [p for p in sol.path_names if p.startswith(f"clamp.{name}:")]


# ---------------------------------------------------------------- heat through a clamp
@pytest.fixture(scope="module")
def clamped_periodic(ref_cfg):
    cfg = ref_cfg.with_overrides(**{"test.duration_s": 900.0, "solver.output_interval_s": 30.0}, clamp=_ref_clamps())
    model = build_model(cfg)
    return model, run_model(model, "periodic")


@pytest.mark.parametrize("rod", [3, 7])
def test_clamp_paths_have_the_series_conductance(ref_cfg, rod):
    cfg = ref_cfg.with_overrides(**{"subdivision.rod": rod}, clamp=_ref_clamps())
    model = build_model(cfg)
    net = model.network
    segs = model.segments["rod"]
    rod_top, base = _ref_clamps()
    lo, hi = rod_top["position_m"] - rod_top["contact_length_m"] / 2, rod_top["position_m"] + rod_top["contact_length_m"] / 2
    G = _expected_G(rod_top, cfg)
    total = 0.0
    for nm, a, b in zip(segs.names, segs.edges[:-1], segs.edges[1:]):
        w = max(0.0, min(hi, b) - max(lo, a)) / (hi - lo)
        path = net.paths.get(f"clamp.rod_top:{nm}")
        if w == 0:
            assert path is None
            continue
        assert (path.a, path.b) == (nm, "clamp.rod_top")
        assert path.G == pytest.approx(w * G, rel=1e-12)
        total += path.G
    assert total == pytest.approx(G, rel=1e-12)
    assert net.paths["clamp.base:rt1"].G == pytest.approx(_expected_G(base, cfg), rel=1e-12)
    # the machine sides are sinks at the ambient temperature (reference: MachineBoundary with T = None)
    for b in ("clamp.rod_top", "clamp.base"):
        assert net.boundaries[b].temperature(0.0) == model.T_amb


def test_heat_through_a_clamp_is_G_times_the_temperature_difference(clamped_periodic):
    model, res = clamped_periodic
    sol = res.solution
    assert sol.Q is not None
    for clamp in ("rod_top", "base"):
        paths = _clamp_paths(sol, clamp)
        assert paths
        for p in paths:
            seg = p.split(":", 1)[1]
            G = model.network.paths[p].G
            dT = sol[seg] - model.network.boundaries[f"clamp.{clamp}"].temperature(0.0)
            np.testing.assert_allclose(sol.heat_rate(p), G * dT, rtol=1e-10, atol=1e-12)
            assert np.all(sol.heat_rate(p)[1:] > 0)  # the damper is warmer than the machine: heat leaves


def test_clamp_ledger_boundary_is_the_time_integral(clamped_periodic):
    model, res = clamped_periodic
    sol = res.solution
    for clamp in ("rod_top", "base"):
        q = sum(sol.heat_rate(p) for p in _clamp_paths(sol, clamp))
        integral = np.trapezoid(q, sol.t)
        # trapezoid on the 30 s outputs vs the solver's own (BDF2) quadrature: both second order on a history that
        # changes over ~1000 s, so they agree to ~(30/1000)^2
        assert integral > 0
        assert sol.ledger.boundaries_J[f"clamp.{clamp}"] == pytest.approx(integral, rel=2e-3)


def test_clamp_ledger_boundary_is_the_exact_sum_for_explicit_euler(ref_cfg):
    dt = 0.01
    cfg = ref_cfg.with_overrides(**{"test.duration_s": 2.0, "solver.output_interval_s": dt, "test.initial_K": 330.0},
                                 clamp=_ref_clamps())
    sol = run_model(build_model(cfg), "explicit", dt=dt).solution
    assert len(sol.t) == 201
    for clamp in ("rod_top", "base"):
        q = sum(sol.heat_rate(p) for p in _clamp_paths(sol, clamp))
        # explicit Euler: E^{n+1} = E^n + dt R(T^n): the ledger is the left Riemann sum of the rates
        assert sol.ledger.boundaries_J[f"clamp.{clamp}"] == pytest.approx(dt * q[:-1].sum(), rel=1e-9)
    assert abs(sol.ledger.residual) <= 1e-9


# ---------------------------------------------------------------- a clamp of zero conductance is no clamp
@pytest.mark.parametrize("solver,duration", [("periodic", 900.0), ("explicit", 1.0)])
def test_zero_contact_conductance_reproduces_the_no_clamp_results(ref_cfg, solver, duration):
    base = ref_cfg.with_overrides(**{"test.duration_s": duration, "test.initial_K": 320.0})
    free = run_model(build_model(base), solver).solution
    zero = run_model(build_model(base.with_overrides(clamp=_ref_clamps(contact_conductance_W_m2K=0.0))), solver).solution
    assert zero.names == free.names
    assert np.max(np.abs(zero.T - free.T)) <= 1e-12 * 400
    assert zero.ledger.boundaries_J["clamp.rod_top"] == 0.0 and zero.ledger.boundaries_J["clamp.base"] == 0.0
    assert zero.ledger.boundaries_J["amb"] == pytest.approx(free.ledger.boundaries_J["amb"], rel=1e-12)


# ---------------------------------------------------------------- ledger and equations
def test_ledger_closes_with_clamps(clamped_periodic):
    _, res = clamped_periodic
    led = res.solution.ledger
    assert abs(led.residual) <= 1e-6
    assert set(led.boundaries_J) == {"amb", "clamp.rod_top", "clamp.base"}
    assert led.boundaries_J["clamp.base"] > 0 and led.boundaries_J["clamp.rod_top"] > 0


def test_exported_equations_show_the_clamp_terms(ref_cfg):
    model = build_model(ref_cfg.with_overrides(clamp=_ref_clamps()))
    md = model.network.equations().to_markdown()
    rows = {ln.split("`")[1]: ln for ln in md.splitlines() if ln.startswith("| `")}
    assert r"G_{clamp.rod\_top:r3}" in rows["r3"] and r"T_{clamp.rod\_top}" in rows["r3"]
    assert r"G_{clamp.base:rt1}" in rows["rt1"] and r"T_{clamp.base}" in rows["rt1"]
    assert not any("clamp" in rows[v] for v in rows if v not in ("r3", "rt1"))
    assert "clamp" not in build_model(ref_cfg).network.equations().to_markdown()


# ---------------------------------------------------------------- effect and subdivision
@pytest.fixture(scope="module")
def clamp_effects(ref_cfg):
    """Probe temperatures [K] with and without the reference clamps at the baseline, (6, 3) and (24, 12)."""
    out = {}
    for rod, rt, duration in ((3, 3, 6000.0), (6, 3, 3000.0), (24, 12, 3000.0)):
        cfg = ref_cfg.with_overrides(**{"subdivision.rod": rod, "subdivision.reserve_tube": rt, "test.duration_s": duration})
        for clamped in (False, True):
            c = cfg.with_overrides(clamp=_ref_clamps() if clamped else [])
            out[(rod, rt, clamped)] = run_model(build_model(c), "periodic").probes_K
    return out


def test_clamps_lower_the_rod_and_the_bottom_of_the_reserve_tube(clamp_effects):
    """docs/model.md §9: conduction to the machine lowers the rod and the bottom reserve-tube temperatures."""
    for rod, rt in ((3, 3), (6, 3), (24, 12)):
        free, clamped = clamp_effects[(rod, rt, False)], clamp_effects[(rod, rt, True)]
        assert clamped["T_rod"] < free["T_rod"] - 1.0
        assert clamped["T_low"] < free["T_low"] - 1.0
        for p in free:  # a heat sink cannot warm any probe
            assert clamped[p] < free[p]


def test_clamp_effect_is_independent_of_the_subdivision_within_the_refinement_error(clamp_effects):
    """effect = T(clamps) - T(no clamps) at (rod 6, tube 3) and (rod 24, tube 12). A consistently modelled clamp's
    effect converges with refinement: it changes between the levels by a small part of itself (the clamped rod has
    its steepest gradient at the clamp, so T_rod's effect moves most). A clamp modelled inconsistently (e.g. a
    conductance that scaled with the number of segments under it: 4x between the levels) would change it by far more.
    On the reserve tube, where the clamped run is no worse resolved than the unclamped one, the change is also within
    twice the unclamped runs' own refinement difference."""
    for p in ("T_top", "T_int", "T_low", "T_rod"):
        eff_c = clamp_effects[(6, 3, True)][p] - clamp_effects[(6, 3, False)][p]
        eff_f = clamp_effects[(24, 12, True)][p] - clamp_effects[(24, 12, False)][p]
        assert eff_c < 0 and eff_f < 0
        assert abs(eff_c - eff_f) < abs(eff_f) / 3, (p, eff_c, eff_f)
    for p in ("T_top", "T_int", "T_low"):
        eff_c = clamp_effects[(6, 3, True)][p] - clamp_effects[(6, 3, False)][p]
        eff_f = clamp_effects[(24, 12, True)][p] - clamp_effects[(24, 12, False)][p]
        e = abs(clamp_effects[(6, 3, False)][p] - clamp_effects[(24, 12, False)][p])
        assert abs(eff_c - eff_f) <= 2 * e + 0.05, (p, eff_c, eff_f, e)


# ---------------------------------------------------------------- bad input
FIX = {"length_m": 0.08, "area_m2": 1.5e-3, "conductivity_W_mK": 45.0}


def _rod_clamp(name="c", **kw):
    d = {"name": name, "target": "rod", "position_m": 0.39, "contact_length_m": 0.02, "fixture": dict(FIX)}
    d.update(kw)
    return d


@pytest.mark.parametrize("clamps,pattern", [
    ([_rod_clamp(position_m=0.5)], r"clamp 'c': position_m = 0\.5 m .* \[0\.49, 0\.51\] m, outside the 'rod' part's extent \[0(\.0)?, 0\.4\] m; "
                                    r"allowed: 0\.01 <= position_m <= 0\.39 m"),
    ([{"name": "t", "target": "reserve_tube", "position_m": 0.39, "contact_length_m": 0.04, "fixture": dict(FIX)}],
     r"clamp 't': .* \[0\.37, 0\.41\d*\] m, outside the 'reserve_tube' part's extent \[0\.003, 0\.38\] m; allowed: 0\.023 <= "
     r"position_m <= 0\.36 m"),
    ([_rod_clamp(target="seal")], r"clamp 'c': target 'seal' is not a part of this damper \(available: 'pressure_tube', "),
    ([_rod_clamp(contact_conductance_W_m2K=-100.0)], r"clamp 'c'.*contact_conductance.*-100"),
    ([_rod_clamp(contact_length_m=0.0)], r"clamp 'c'.*contact_length.*0"),
    ([_rod_clamp("a"), _rod_clamp("b", position_m=0.385)], r"clamp 'a' .* and clamp 'b' .* overlap .* two clamps claiming the same surface"),
    ([{"name": "b1", "target": "base", "fixture": dict(FIX)}, {"name": "b2", "target": "base", "fixture": dict(FIX)}],
     r"clamp 'b1' and clamp 'b2' both grip the 'base' face"),
    ([_rod_clamp(), _rod_clamp(position_m=0.1)], r"clamp name 'c' is used 2 times"),
    ([_rod_clamp(lenght_m=0.02)], r"clamp 'c': unknown key\(s\) 'lenght_m'"),
    ([{"name": "c", "target": "rod", "position_m": 0.39, "fixture": dict(FIX)}], r"clamp 'c': missing required key\(s\) 'contact_length_m'"),
])
def test_bad_clamps_are_refused(ref_cfg, clamps, pattern):
    with pytest.raises(ConfigError, match=pattern):
        build_model(ref_cfg.with_overrides(clamp=clamps))


def test_clamps_that_touch_are_allowed(ref_cfg):
    model = build_model(ref_cfg.with_overrides(clamp=[_rod_clamp("a"), _rod_clamp("b", position_m=0.37)]))
    assert {"clamp.a", "clamp.b"} <= set(model.network.boundaries)


def test_cli_reports_a_bad_clamp_in_one_line(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text('[[clamp]]\nname = "a"\ntarget = "rod"\nposition_m = 0.5\ncontact_length_m = 0.02\n'
                 'fixture = {length_m = 0.08, area_m2 = 1.5e-3, conductivity_W_mK = 45.0}\n', encoding="utf-8")
    rc = cli.main(["run", str(f), "--out", str(tmp_path / "o"), "--duration", "60"])
    err = capsys.readouterr().err
    assert rc == 2
    assert len(err.strip("\n").split("\n")) == 1, err


# ---------------------------------------------------------------- CLI
@pytest.mark.parametrize("flag", ["--clamps", "--no-clamps"])
def test_cli_run_with_and_without_clamps(tmp_path, capsys, flag):
    out = tmp_path / "run"
    rc = cli.main(["run", flag, "--json", "--out", str(out), "--duration", "600"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    s = json.loads(cap.out)
    keys = set(s["energy"]["boundaries_J"])
    if flag == "--clamps":
        assert {"clamp.rod_top", "clamp.base"} <= keys
        assert all(s["energy"]["boundaries_J"][k] > 0 for k in keys)
    else:
        assert keys == {"amb"}
    assert abs(s["energy"]["residual"]) <= 1e-6
    assert (out / "history.csv").is_file()


def test_cli_compare_clamps(capsys):
    rc = cli.main(["compare-clamps", "--json", "--duration", "600"])
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    rep = json.loads(cap.out)
    assert set(rep["probes_K"]) == {"T_top", "T_int", "T_low", "T_rod"}
    for p, d in rep["probes_K"].items():
        assert set(d) >= {"without", "with", "difference"}
        assert d["difference"] == pytest.approx(d["with"] - d["without"], abs=1e-12)
        assert d["difference"] < 0
    assert set(rep["clamps_J"]) == {"clamp.rod_top", "clamp.base"}
    assert all(v > 0 for v in rep["clamps_J"].values())
    assert rep["clamps_J"]["clamp.base"] == pytest.approx(rep["energy_with"]["boundaries_J"]["clamp.base"])
