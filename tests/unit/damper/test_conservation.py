"""Mass, volume, power and energy bookkeeping of the damper model (issue 3; docs/model.md §3–§5)."""

import math

import numpy as np
import pytest
from damper_testlib import BASELINE, Dims, builder, conv_index, oil_mass

import clamping
from fvthermal import periodic as per
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model

IDX = {n: i for i, n in enumerate(BASELINE)}


def _times(model, n=997, periods=2):
    return np.linspace(0.0, periods * model.excitation.period, n)


# ---------------------------------------------------------------- 2. oil mass and gas volume
@pytest.mark.parametrize("solver,duration", [("explicit", 5.0), ("implicit", 5.0), ("periodic", 600.0)])
def test_oil_mass_is_conserved_at_every_output(short_cfg, solver, duration):
    res = run_model(build_model(short_cfg(duration, 0.25 if solver != "periodic" else 30.0)), solver)
    m = oil_mass(res.solution)
    assert len(m) >= 11
    assert np.all(np.abs(m - m[0]) <= 1e-12 * m[0])
    assert np.all(res.solution.M[:, IDX["rco"]] > 0)


def test_reserve_oil_mass_follows_the_rod_volume(short_cfg):
    """docs/model.md §4: in rebound the rod volume leaving is drawn from the reserve (mdot_bv = rho A_r |x'|) and the
    piston passes the annulus volume (mdot_p = rho (A_p - A_r) |x'|), so M(t) - M(0) = -rho A dx."""
    dt = 0.01
    model = build_model(short_cfg(5.0, 0.05))
    sol = run_model(model, "explicit", dt=dt).solution
    d = Dims(model.config)
    x = model.excitation.x(sol.t)
    v = model.excitation.v(sol.t)
    rho = model.oil.density(model.T_initial, check=False)
    # the streams move the mass the kinematics move, rho A (x(t_n+1) - x(t_n)), exactly at every step (not the
    # left-Riemann sum dt v(t_n) of sampled flows, which aliases a fast wave); rho at the current mean temperature
    dx_euler = x - x[0]
    del v
    for name, area in (("reco", d.A_r), ("rco", d.A_p - d.A_r)):
        dm = sol.M[:, IDX[name]] - sol.M[0, IDX[name]]
        want = -rho * area * dx_euler
        swing = np.max(np.abs(want))
        assert swing > 0.5 * rho * area * 0.035  # the 35 mm stroke wave is resolved
        # the remainder: only the density drift of the warming oil over 5 s
        assert np.max(np.abs(dm - want)) <= 1e-3 * swing  # alpha * dT of the oil warming ~1 K
    bco = sol.M[:, IDX["bco"]] - sol.M[0, IDX["bco"]]
    np.testing.assert_allclose(bco, rho * d.A_p * dx_euler, rtol=0, atol=1e-3 * rho * d.A_p * 0.035)


def test_gas_volume_changes_by_exactly_A_r_dx(ref_model):
    b = builder(ref_model)
    d = Dims(ref_model.config)
    rng = np.random.default_rng(11)
    t = np.concatenate([[0.0], rng.uniform(0.0, 3 * ref_model.excitation.period, 400), _times(ref_model, 301)])
    for T in (np.full(17, 298.15), rng.uniform(290.0, 420.0, 17)):
        s = b.signal(t, T)
        x = ref_model.excitation.x(t)
        V = s[:, b.signal.off_gas]
        assert V[0] == pytest.approx(d.A_res * d.lengths(x[0])["L_air"], rel=1e-12)
        np.testing.assert_allclose(V - V[0], d.A_r * (x - x[0]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(s[:, b.signal.off_gas + 1], d.A_r * ref_model.excitation.v(t), rtol=1e-12, atol=1e-18)
        assert np.all(V > 0)


def test_chamber_lengths_and_wetted_areas_follow_the_stroke(ref_model):
    """docs/model.md §3: L_rco = L_rco0 - x, L_bco = L_bco0 + x, z_oil = z_oil0 - A_r x / A_res, L_air = L_air0 + A_r x / A_res,
    and every wetted area of §5 follows them (baseline: one pressure-tube segment)."""
    b = builder(ref_model)
    d = Dims(ref_model.config)
    t = _times(ref_model, 601)
    x = ref_model.excitation.x(t)
    L = d.lengths(x)
    f = ref_model.geometry.fluids
    np.testing.assert_allclose(f["rco"].length(x), L["L_rco"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(f["bco"].length(x), L["L_bco"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(f["reco"].length(x) + d.base, L["z_oil"], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(f["air"].length(x), L["L_air"], rtol=1e-12, atol=1e-15)
    s = b.signal(t, np.full(17, 300.0))

    def area(name):
        return s[:, b.signal.off_A + conv_index(b, name)]

    P_int, P_pto, P_rti = math.pi * d.Dpi, math.pi * d.Dpo, math.pi * d.Dri
    np.testing.assert_allclose(area("rco-pt"), P_int * L["L_rco"], rtol=1e-12)
    np.testing.assert_allclose(area("bco-pt"), P_int * L["L_bco"], rtol=1e-12)
    np.testing.assert_allclose(area("reco-pt"), P_pto * (L["z_oil"] - d.base), rtol=1e-12)
    np.testing.assert_allclose(area("air-pt"), P_pto * L["L_air"], rtol=1e-12)
    rod = sum(area(f"rco-{r}") for r in ("r1", "r2", "r3"))
    np.testing.assert_allclose(rod, math.pi * d.d_r * L["L_rco"], rtol=1e-12)
    reco_rt = sum(area(f"reco-{r}") for r in ("rt2", "rt3") if f"reco-{r}" in [c[0] for c in b.conv])
    np.testing.assert_allclose(reco_rt, P_rti * (L["z_oil"] - d.base), rtol=1e-12)
    air_rt = sum(area(f"air-{r}") for r in ("rt2", "rt3"))
    np.testing.assert_allclose(air_rt, P_rti * L["L_air"], rtol=1e-12)
    for name, A in (("air-reco", d.A_res), ("air-g2", d.A_res), ("rco-p", d.A_p - d.A_r), ("bco-p", d.A_p)):
        np.testing.assert_allclose(area(name), A, rtol=1e-12)


def test_mass_flows_of_section_4(ref_model):
    b = builder(ref_model)
    d = Dims(ref_model.config)
    t = _times(ref_model, 401)
    v = ref_model.excitation.v(t)
    T = np.full(17, 330.0)
    s = b.signal(t, T)
    rho = float(ref_model.oil.density(330.0, check=False))
    np.testing.assert_allclose(s[:, b.signal.off_mdot], rho * (d.A_p - d.A_r) * v, rtol=1e-12, atol=1e-15)  # rco -> bco in rebound
    np.testing.assert_allclose(s[:, b.signal.off_mdot + 1], rho * d.A_r * v, rtol=1e-12, atol=1e-15)  # reco -> bco in rebound


# ---------------------------------------------------------------- 3. power
def _power_check(model, rng, n_T=4):
    b = builder(model)
    beta = float(model.config.get("dissipation.beta"))
    K = float(model.config.get("dissipation.kinetic_K"))
    r_o = float(model.config.get("dissipation.orifice_velocity_ratio"))
    a_bv = model.config.get("dissipation.alpha_bv")
    a_bv = model.geometry.ns["A_r"] / model.geometry.ns["A_p"] if a_bv is None else a_bv
    t = np.concatenate([_times(model, 1201), rng.uniform(0, 100.0, 200)])
    v = model.excitation.v(t)
    assert (v > 0).any() and (v < 0).any()
    for _ in range(n_T):
        T = rng.uniform(280.0, 430.0, 17)
        s = b.signal(t, T)
        q = s[:, b.signal.off_src:b.signal.off_src + 3]
        T_up = np.where(v >= 0, T[IDX["rco"]], T[IDX["bco"]])
        P = b.force.force(v, T_up) * v
        assert np.all(P >= 0)
        np.testing.assert_allclose(q.sum(axis=1), P, rtol=1e-12, atol=1e-9)
        # the upstream chamber receives (1 - beta) P - K mdot v_o^2 / 2 (docs/model.md §5)
        ek = K * np.abs(s[:, b.signal.off_mdot]) * 0.5 * (r_o * v) ** 2
        up = np.where(v >= 0, q[:, 0], q[:, 1])
        np.testing.assert_allclose(up, (1 - beta) * P - ek, rtol=1e-12, atol=1e-9)
        down_p = np.where(v >= 0, q[:, 1], q[:, 0])  # the piston stream's downstream chamber
        np.testing.assert_allclose(down_p, np.where(v >= 0, beta, beta * (1 - a_bv)) * P + ek, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(q[:, 2], np.where(v >= 0, 0.0, beta * a_bv * P), rtol=1e-12, atol=1e-9)
    return t, v


@pytest.mark.parametrize("overrides", [{}, {"dissipation.beta": 0.3, "dissipation.kinetic_K": 0.0},
                                       {"dissipation.beta": 0.3}, {"dissipation.kinetic_K": 0.0}])
def test_deposited_power_and_kinetic_transfers_add_up_to_F_v(ref_cfg, overrides):
    model = build_model(ref_cfg.with_overrides(**overrides)) if overrides else build_model(ref_cfg)
    _power_check(model, np.random.default_rng(5))


def test_force_is_the_table_at_its_temperature_and_fades_when_hot(ref_model):
    """At the table's temperature F is the tabulated curve plus the seal/band friction (rebound +, compression −);
    hotter oil is thinner: less force."""
    f = ref_model.config.get("force")
    fr = f["friction_N"]
    assert fr > 0
    speeds = np.array([0.05, 0.13, 0.2, 0.39, 0.8])
    T0 = f["temperature_K"]
    Fr = ref_model.force.force(speeds, T0)
    Fc = ref_model.force.force(-speeds, T0)
    np.testing.assert_allclose(Fr, np.interp(speeds, f["velocity_m_s"], f["rebound_N"]) + fr, rtol=1e-12)
    np.testing.assert_allclose(Fc, -np.interp(speeds, f["velocity_m_s"], f["compression_N"]) - fr, rtol=1e-12)
    assert np.all(ref_model.force.force(speeds, 373.15) < Fr)
    assert np.all(ref_model.force.force(speeds, 373.15) > 0)
    assert ref_model.force.force(0.0, T0) == 0.0


def test_kinetic_transfer_moves_energy_only(ref_cfg):
    """K changes how the power is split between the chambers, never the total."""
    t = np.linspace(0.0, 15.0, 301)
    T = np.random.default_rng(2).uniform(290.0, 400.0, 17)
    tot = []
    rco = []
    for K in (0.0, 1.0, 3.0):
        m = build_model(ref_cfg.with_overrides(**{"dissipation.kinetic_K": K}))
        b = builder(m)
        s = b.signal(t, T)
        tot.append(s[:, b.signal.off_src:b.signal.off_src + 3].sum(axis=1))
        rco.append(s[:, b.signal.off_src])
    np.testing.assert_allclose(tot[1], tot[0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(tot[2], tot[0], rtol=1e-12, atol=1e-12)
    reb = m.excitation.v(t) > 0.05  # in rebound rco is upstream: it gives up K mdot v_o^2 / 2
    assert np.all(rco[2][reb] <= rco[1][reb]) and np.any(rco[2][reb] < rco[1][reb])


# ---------------------------------------------------------------- 4. energy ledger
def _ref_clamps(cfg):
    return [clamping.clamp_to_dict(c) for c in clamping.reference_clamps(cfg.get("geometry.rod.length_m"))]


CASES = {
    "plain": {},
    "radiation": {"heat_transfer.radiation": True},
    "clamps": "clamps",
    "radiation+clamps": "both",
}


def _case_cfg(short_cfg, case, duration, interval):
    over = CASES[case]
    if over == "clamps" or over == "both":
        cfg = short_cfg(duration, interval, **({"heat_transfer.radiation": True} if over == "both" else {}))
        return cfg.with_overrides(clamp=_ref_clamps(cfg))
    return short_cfg(duration, interval, **over)


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("solver,duration,interval", [("explicit", 2.0, 0.2), ("implicit", 2.0, 0.2), ("periodic", 600.0, 60.0)])
def test_energy_ledger_closes(short_cfg, case, solver, duration, interval):
    cfg = _case_cfg(short_cfg, case, duration, interval)
    # start hotter than the room so that every boundary path carries heat from the first step
    cfg = cfg.with_overrides(**{"test.initial_K": 320.0})
    res = run_model(build_model(cfg), solver)
    led = res.solution.ledger
    assert abs(led.residual) <= 1e-6
    assert led.input_J > 0
    assert sum(led.boundaries_J.values()) > 0  # heat leaves to the room (and the machine)
    if "clamp" in case:
        assert {"clamp.rod_top", "clamp.base"} <= set(led.boundaries_J)
        assert led.boundaries_J["clamp.base"] > 0
    if "radiation" in case:
        assert any(n.startswith("rad:") for n in res.solution.path_names)
    # the input is the dissipated power plus the gas's compression work
    assert set(led.sources_J) == {"power:rco", "power:bco", "power:reco", "air.work"}


def test_energy_ledger_closes_with_the_ripple_correction(short_cfg):
    cfg = short_cfg(600.0, 60.0, **{"heat_transfer.radiation": True})
    cfg = cfg.with_overrides(clamp=_ref_clamps(cfg))
    model = build_model(cfg)
    system = model.compile()
    t_eval = np.linspace(0.0, 600.0, 11)
    sol = per.solve_periodic_averaged(system, model.excitation.period, (0.0, 600.0), model.T_initial, t_eval,
                                      samples=256, ripple=True)
    assert sol.stats.extra["ripple_correction"] is True
    assert sol.stats.extra["fast_volumes"]  # the correction is actually exercised (oil and gas ripple)
    assert abs(sol.ledger.residual) <= 1e-6
    assert sol.ledger.input_J > 0


def test_gas_work_is_small_and_the_power_is_the_input(short_cfg):
    """The gas's net compression work over whole cycles is tiny next to F x' (a near-adiabatic, reversible spring)."""
    res = run_model(build_model(short_cfg(600.0, 60.0)), "periodic")
    src = res.solution.ledger.sources_J
    power = src["power:rco"] + src["power:bco"] + src["power:reco"]
    assert power > 0
    assert abs(src["air.work"]) < 1e-2 * power
    assert src["power:reco"] == 0.0  # beta = 0: the reserve oil receives no power (docs/model.md §5)


@pytest.mark.parametrize("solver,dt", [("implicit", 0.05), ("implicit", 0.125), ("explicit", 0.04)])
def test_chamber_masses_follow_the_kinematics_at_an_aliasing_step(short_cfg, solver, dt):
    """Issue 11: a step that aliases the 10 Hz wave (0.05 s is half its period) used to make the chamber masses
    drift (+-15 % in 300 s); the streams now move exactly the mass the kinematics move, rho A (x(t_n+1) - x(t_n))."""
    cfg = short_cfg(120.0, 10.0)  # output times on the step grid
    model = build_model(cfg)
    sol = run_model(model, solver, dt=dt).solution
    x = model.excitation.x(sol.t)
    for name in ("rco", "bco", "reco"):
        i = sol.names.index(name)
        rho = sol.M[:, i] / model.geometry.fluids[name].volume(x)
        assert np.ptp(rho) / rho.mean() < 1e-6, name
    assert abs(sol.ledger.residual) < 1e-9
