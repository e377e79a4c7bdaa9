"""Windowed averaging (issue 13): the period average on a periodic signal, within its estimated error on a
recorded (non-periodic) one, exact window-mean masses, a closed ledger."""

import numpy as np
import pytest

import fvthermal as fv
from fvthermal.windowed import WindowAverager, solve_windowed_averaged, windowed_error_estimate

PHI = (1 + 5**0.5) / 2  # incommensurate frequencies: the signal never repeats


def drive(periodic: bool):
    def f(t, T):
        t = np.asarray(t, float)
        a = np.sin(2 * np.pi * 1.3 * t) + (0.0 if periodic else 0.5 * np.sin(2 * np.pi * 1.3 * PHI * t + 1.0)
                                          + 0.5 * np.sin(2 * np.pi * 0.01 * t))
        q = 50.0 * (1.0 + 0.5 * a)
        h = 2.0 * (1.0 + 0.7 * np.sin(2 * np.pi * 1.3 * t + 0.4) + (0.0 if periodic else 0.2 * np.sin(2 * np.pi * 1.3 * PHI * t)))
        return np.stack([q, h], -1)

    return f


def network(periodic: bool, C_fast=0.5):
    g = fv.SignalGroup("drive", drive(periodic), 2, vectorized_time=True)
    net = fv.Network("recorded")
    net.extend([fv.Solid("fast", C=C_fast), fv.Solid("slow", C=300.0), fv.Boundary("amb", T=300.0),
                fv.Source("q", "fast", Q=g[0]), fv.Convection("h", "fast", "slow", h=g[1], area=1.0),
                fv.Conduction("k", "slow", "amb", G=1.5)])
    return net.compile()


P = 1.0 / 1.3


def test_window_average_at_one_temperature_is_the_period_average():
    s = network(True)
    T = np.array([340.0, 320.0])
    per = s.coefficients_mean(fv.periodic.period_samples(P, 256), T)
    avg = WindowAverager(s, 0.0, P, 256)
    for j in (0, 7):  # any window of a periodic signal
        win = avg.interval(j * P, (j + 1) * P, T)
        np.testing.assert_allclose(win.exchange["convection"][0], per.exchange["convection"][0], rtol=1e-12)
        np.testing.assert_allclose(win.source, per.source, rtol=1e-12)
    part = avg.interval(2.25 * P, 5.5 * P, T)  # a step over parts of windows: overlap-weighted, still the period mean
    np.testing.assert_allclose(part.source, per.source, rtol=1e-12)


def test_windowed_on_a_periodic_signal_equals_the_periodic_solver():
    s = network(True, C_fast=5.0)
    t_eval = np.linspace(0.0, 600.0, 31)
    per = fv.solve_periodic_averaged(s, P, (0.0, 600.0), 300.0, t_eval, samples=256, reaverage_dT=0.0)
    win = solve_windowed_averaged(s, (0.0, 600.0), 300.0, t_eval, window_s=P, samples_per_window=256, dt_max=60.0, max_dT=2.0,
                                  reaverage_dT=0.0)
    assert np.max(np.abs(win.T - per.T)) < 1e-9  # same steps, same averages: the same solution to round-off
    assert win["slow"][-1] - 300.0 > 20.0  # and it is not a trivial one
    assert abs(win.ledger.residual) < 1e-9


def test_windowed_stays_within_its_estimated_error_of_the_resolved_solution_on_a_recorded_signal():
    s = network(False)
    W, dt, span = 2.0, 0.02, (0.0, 120.0)
    t_res = np.arange(0.0, 120.0 + 1e-9, dt)
    res = fv.solve_explicit(s, span, 300.0, dt, t_res, save_heat_rates=False)
    win = solve_windowed_averaged(s, span, 300.0, np.arange(0.0, 121.0, W), window_s=W, samples_per_window=200)
    assert abs(win.ledger.residual) < 1e-9 and win.stats.steps < 0.02 * (len(t_res) - 1)
    for tk in (40.0, 80.0, 110.0):
        sel = (t_res >= tk - W / 2 - 1e-9) & (t_res <= tk + W / 2 + 1e-9)
        resolved_mean = np.trapezoid(res.T[sel], t_res[sel], axis=0) / W  # the window mean around tk
        est = windowed_error_estimate(s, tk, win.at(tk), window_s=W, samples_per_window=200, dt=dt)
        err = np.abs(resolved_mean - win.at(tk))
        assert np.all(err <= 1.5 * np.abs(est["dT_K"]) + 0.05), (tk, err, est["dT_K"])
        # the estimate is informative: well below the ripple the averaging removed
        assert est["max_abs_K"] < 0.2 * np.max(est["ripple_K"]) and est["max_volume"] == "fast"


RHO_A, X, F = 0.4, 0.02, 3.0


def chambers(transferred: bool):
    """Two oil chambers; the stroke drifts (a recorded signal with a slow offset), so their mean masses move."""
    w = 2 * np.pi * F
    x = lambda t: X * np.sin(w * np.asarray(t)) + 0.004 * np.asarray(t) / 100.0  # noqa: E731
    v = lambda t: X * w * np.cos(w * np.asarray(t)) + 0.004 / 100.0  # noqa: E731
    g = fv.SignalGroup("stroke", lambda t, T: np.stack([RHO_A * v(t), 40.0 * (1 + np.cos(w * np.asarray(t)) ** 2)], -1), 2,
                       vectorized_time=True)
    gm = fv.SignalGroup("moved", lambda t, T: (RHO_A * (x(t) - x(0.0)))[..., None], 1, vectorized_time=True)
    net = fv.Network("chambers")
    net.extend([fv.Liquid("a", mass0=0.1, c0=1900.0, c1=3.0), fv.Liquid("b", mass0=0.1, c0=1900.0, c1=3.0),
                fv.Boundary("amb", T=300.0),
                fv.Advection("s", "a", "b", mdot=g[0], transferred=gm[0] if transferred else None),
                fv.Source("q", "a", Q=g[1]), fv.Conduction("ka", "a", "amb", G=0.5), fv.Conduction("kb", "b", "amb", G=0.5)])
    return net.compile(), x


@pytest.mark.parametrize("transferred", [True, False], ids=["exact", "integrated"])
def test_windowed_masses_are_the_window_means_of_the_known_volumes(transferred):
    s, x = chambers(transferred)
    W = 1.0
    t_eval = np.arange(1.0, 100.0 + 1e-9, 1.0)
    sol = solve_windowed_averaged(s, (0.0, 100.0), 300.0, t_eval, window_s=W, samples_per_window=256)
    ts = np.linspace(0.0, 100.0, 2000001)
    for k in (9, 49, 98):
        tk = t_eval[k]
        sel = (ts >= tk - W) & (ts < tk)
        exact_mean = 0.1 - RHO_A * (np.mean(x(ts[sel])) - x(0.0))
        assert sol.M[k, 0] == pytest.approx(exact_mean, abs=1e-7 * 0.1)
    assert sol.M[-1, 0] < 0.1 - 0.5 * RHO_A * 0.004  # the offset moved the mean mass (not a vacuous check)
    np.testing.assert_allclose(sol.M[:, 0] + sol.M[:, 1], 0.2, rtol=1e-12)
    assert abs(sol.ledger.residual) < 1e-9


@pytest.mark.parametrize("kw, msg", [
    (dict(window_s=0.0), r"window_s=0.0 s, allowed: finite > 0"),
    (dict(window_s=1.0, samples_per_window=1), r"samples_per_window=1, allowed: integer >= 2"),
])
def test_bad_window_is_refused(kw, msg):
    with pytest.raises(fv.SolverError, match=msg):
        solve_windowed_averaged(network(True), (0.0, 10.0), 300.0, **kw)
