"""Engine items of issue 11: adiabatic networks, exact masses under an aliasing step, named error volume, plurals."""

import numpy as np
import pytest

import fvthermal as fv
from fvthermal.periodic import averaging_error_estimate

# ---------------------------------------------------------------- (a) a network without boundary
C1, C2, G, Q, T0 = 500.0, 1500.0, 2.0, 40.0, 300.0


def adiabatic():
    net = fv.Network("closed box")
    net.extend([fv.Solid("hot", C=C1), fv.Solid("cold", C=C2), fv.Conduction("k", "hot", "cold", G=G),
                fv.Source("heater", "hot", Q=Q)])
    return net


def exact(t):
    """T1, T2 of the two bodies: the sum rises by Q t / (C1 + C2); the difference relaxes to Q C2 / (G (C1 + C2))."""
    mean = T0 + Q * t / (C1 + C2)
    tau = 1.0 / (G * (1.0 / C1 + 1.0 / C2))
    theta = Q * C2 / (G * (C1 + C2)) * (1.0 - np.exp(-t / tau))
    return mean + theta * C2 / (C1 + C2), mean - theta * C1 / (C1 + C2)


@pytest.mark.parametrize("solver", ["explicit", "implicit"])
def test_adiabatic_network_conserves_energy_and_rises_by_input_over_capacity(solver):
    t_eval = np.linspace(0.0, 2000.0, 11)
    if solver == "explicit":
        sol = fv.solve_explicit(adiabatic(), (0.0, 2000.0), T0, 1.0, t_eval)
    else:
        sol = fv.solve_implicit(adiabatic(), (0.0, 2000.0), T0, 2.0, t_eval, newton_tol=1e-11)
    stored = C1 * (sol["hot"] - T0) + C2 * (sol["cold"] - T0)
    np.testing.assert_allclose(stored, Q * t_eval, rtol=1e-10, atol=1e-9)  # every joule put in stays in
    assert sol.ledger.boundaries_J == {} and abs(sol.ledger.residual) < 1e-10
    T1, T2 = exact(t_eval)
    tol = 0.02 if solver == "explicit" else 2e-3  # first-order explicit at dt = 1 s, BDF2 at 2 s (tau = 187.5 s)
    assert np.max(np.abs(sol["hot"] - T1)) < tol and np.max(np.abs(sol["cold"] - T2)) < tol


def test_adiabatic_network_has_no_steady_state():
    with pytest.raises(fv.SolverError, match=r"no boundary \(an adiabatic system\)"):
        fv.solve_steady(adiabatic())


def test_a_volume_cut_off_from_existing_boundaries_is_still_refused():
    net = adiabatic()
    net.extend([fv.Solid("body", C=1.0), fv.Boundary("amb", T=300.0), fv.Conduction("b", "body", "amb", G=1.0)])
    with pytest.raises(fv.NetworkError, match=r"'hot', 'cold' have no heat path to any boundary"):
        net.compile()


def test_connection_table_counts_in_the_right_number():
    net = fv.Network("one")
    net.extend([fv.Solid("body", C=1.0), fv.Boundary("amb", T=300.0), fv.Conduction("k", "body", "amb", G=1.0)])
    assert net.connection_table().splitlines()[0].startswith("one: 1 volume, 1 boundary, 1 path ")
    assert adiabatic().connection_table().splitlines()[0].startswith("closed box: 2 volumes, 0 boundaries, 2 paths ")


# ---------------------------------------------------------------- (b) masses follow the known volumes at any step
RHO, AREA, X, F = 850.0, 5e-4, 0.02, 10.0  # a 10 Hz stroke of 20 mm moving oil between two chambers
W = 2 * np.pi * F
MA0, MB0 = 0.1, 0.12


def chambers(exact_masses: bool):
    """Two oil chambers exchanging oil by a 10 Hz stroke (and a slow one), each cooled by a wall to ambient."""
    net = fv.Network("two chambers")
    mdot = lambda t, T: RHO * AREA * X * (W * np.cos(W * t) + 0.3 * 0.7 * np.cos(0.7 * t))  # noqa: E731
    m = lambda t, T: RHO * AREA * X * (np.sin(W * t) + 0.3 * np.sin(0.7 * t))  # noqa: E731  (m(0) = 0, dm/dt = mdot)
    net.extend([
        fv.Liquid("a", mass0=MA0, c0=1900.0, c1=3.0, T_ref=293.15), fv.Liquid("b", mass0=MB0, c0=1900.0, c1=3.0, T_ref=293.15),
        fv.Solid("wall", C=800.0), fv.Boundary("amb", T=293.15),
        fv.Advection("stroke", "a", "b", mdot=mdot, transferred=m if exact_masses else None),
        fv.Source("damping", "a", Q=lambda t, T: 60.0 * (1 + np.cos(W * t) ** 2)),
        fv.Conduction("a-wall", "a", "wall", G=0.8), fv.Conduction("b-wall", "b", "wall", G=0.6),
        fv.Conduction("wall-amb", "wall", "amb", G=0.5),
    ])
    return net


def exact_mass_a(t):
    return MA0 - RHO * AREA * X * (np.sin(W * t) + 0.3 * np.sin(0.7 * t))


DT = 0.0549  # aliases the 10 Hz stroke (0.549 strokes per step)
N = 600  # ~33 s


@pytest.mark.parametrize("solver", ["explicit", "implicit-bdf2", "implicit-be"])
def test_masses_follow_the_transferred_mass_exactly_at_an_aliasing_step(solver):
    t_eval = np.arange(N + 1) * DT
    span = (0.0, N * DT)
    run = {
        "explicit": lambda net: fv.solve_explicit(net, span, 300.0, DT, t_eval),
        "implicit-bdf2": lambda net: fv.solve_implicit(net, span, 300.0, DT, t_eval, method="bdf2"),
        "implicit-be": lambda net: fv.solve_implicit(net, span, 300.0, DT, t_eval, method="backward_euler"),
    }[solver]
    exact_run, sampled_run = run(chambers(True)), run(chambers(False))
    ia, ib = exact_run.names.index("a"), exact_run.names.index("b")
    Ma = exact_mass_a(t_eval)
    # with the antiderivative: the masses are the known ones to round-off (interpolation of output times included)
    assert np.max(np.abs(exact_run.M[:, ia] - Ma)) < 1e-10 * MA0
    np.testing.assert_allclose(exact_run.M[:, ia] + exact_run.M[:, ib], MA0 + MB0, rtol=1e-12)
    assert abs(exact_run.ledger.residual) < 1e-9
    # the test is not vacuous: sampling the flow at this step drifts the mass by far more
    assert np.max(np.abs(sampled_run.M[:, ia] - Ma)) > 1e-2 * MA0


def test_explicit_and_implicit_agree_with_a_resolved_run_when_masses_are_exact():
    t_eval = np.arange(N + 1) * DT
    span = (0.0, N * DT)
    ex = fv.solve_explicit(chambers(True), span, 300.0, DT, t_eval)
    im = fv.solve_implicit(chambers(True), span, 300.0, DT, t_eval, method="backward_euler")
    ref = fv.solve_implicit(chambers(False), span, 300.0, 0.005, t_eval, method="bdf2", save_heat_rates=False)  # resolves the stroke
    np.testing.assert_allclose(ex.M, im.M, rtol=0, atol=1e-10 * MA0)
    # the aliasing step keeps the stream's mixing (sampled gross flow) and moves the exact net mass:
    # both solvers stay within 0.05 K of the resolved run (the temperatures rise by ~20 K)
    assert np.max(np.abs(ex.T - ref.T)) < 0.05 and np.max(np.abs(im.T - ref.T)) < 0.05


def test_transferred_is_checked_like_a_coefficient():
    with pytest.raises(fv.NetworkError, match=r"advection 's': transferred \[kg\]=nan"):
        fv.Advection("s", "a", "b", mdot=0.0, transferred=float("nan"))


# ---------------------------------------------------------------- (c) the error estimate names its volume
def test_averaging_error_estimate_names_the_volume_of_the_largest_error():
    P = 1.0
    net = fv.Network("fast and slow")
    net.extend([fv.Solid("fast", C=5.0), fv.Solid("slow", C=4000.0), fv.Boundary("amb", T=300.0),
                fv.Source("q", "fast", Q=lambda t, T: 50.0 * (1 + np.sin(2 * np.pi * t / P))),
                fv.Convection("h", "fast", "slow", h=lambda t, T: 2.0 * (1 + 0.8 * np.sin(2 * np.pi * t / P)), area=1.0),
                fv.Conduction("k", "slow", "amb", G=1.0)])
    s = net.compile()
    T_ss, _ = fv.solve_periodic_steady(s, P, 320.0, samples=256)
    est = averaging_error_estimate(s, P, T_ss, dt=P / 400, samples=256)
    i = int(np.argmax(np.abs(est["dT_K"])))
    assert est["max_volume"] == s.names[i] and est["max_abs_K"] == pytest.approx(abs(est["dT_K"][i]))
    assert est["max_volume"] in ("fast", "slow")
