"""The periodic averager's coarse rule corrected by the full rule (fvthermal.periodic._Averager, docs/model.md §8).

Between full averagings the averages come from a coarse rule (every 32nd of the full rule's samples) scaled by the
full rule's ratio to it, interpolated or extrapolated along the secant of the last two full averagings; a full
averaging is made where the measured error of that correction says so."""

from __future__ import annotations

import numpy as np
import pytest

import fvthermal as fv
from fvthermal import periodic as per


def _network(separable: bool):
    """Two solids and a room. h(t, T) = 20 |sin 2 pi t|^q, q = 1 + 1e-2 (T_a - 300) (or 20 |sin 2 pi t| (1 + ...)^3
    when ``separable``); a heated source of a sharp pulse whose height moves with T_b."""

    def drive(t, T):
        t = np.asarray(t, float)
        T = np.asarray(T, float)
        s = np.abs(np.sin(2 * np.pi * t))
        if separable:
            h = 20.0 * s * (1.0 + 1e-2 * (T[0] - 300.0)) ** 3
            q = 30.0 * (1.0 + 0.5 * np.cos(2 * np.pi * t)) * (1.0 + 1e-3 * (T[1] - 300.0))
        else:
            h = 20.0 * s ** (1.0 + 1e-2 * (T[0] - 300.0))
            q = 30.0 * (1.0 + 0.5 * np.cos(2 * np.pi * t)) + 20.0 * np.exp(-((t % 1.0 - 0.3) / (0.02 + 1e-4 * (T[1] - 300.0))) ** 2)
        return np.stack([h, q], -1)

    g = fv.SignalGroup("drive", drive, 2, vectorized_time=True)
    net = fv.Network("coarse-rule")
    net.extend([fv.Solid("a", C=50.0), fv.Solid("b", C=80.0), fv.Boundary("amb", T=300.0),
                fv.Convection("h", "a", "b", h=g[0], area=0.1), fv.Source("q", "a", Q=g[1]), fv.Conduction("k", "b", "amb", G=1.0)])
    return net.compile()


RULE = slice(16, None, 32)  # 64 of 2048 samples


def _corrected_at(system, T_fulls, T):
    """The averager's corrected coarse rule at ``T`` from full averagings at ``T_fulls``, and the full rule there."""
    ts = per.period_samples(1.0, 2048)
    avg = per._Averager(system, ts, 0.25, ripple=False, extrapolate=1e-3, coarse=RULE)
    for Tf in T_fulls:
        full, coarse = system.coefficients_mean(ts, Tf, subset=RULE)
        avg.fulls.append((np.asarray(Tf, float), full, coarse))
        avg._full_moving = None
    ws, _, _ = avg._full_place(np.asarray(T, float))
    got = avg._corrected(system.coefficients_mean(ts[RULE], T), ws)
    return got, system.coefficients_mean(ts, T)


def _err(a, b):
    return max(float(np.max(np.abs(a.exchange["convection"][0] - b.exchange["convection"][0]))),
               float(np.max(np.abs(a.source - b.source))))


def test_subset_means_are_the_coarse_rules_own():
    s = _network(False)
    ts = per.period_samples(1.0, 2048)
    T = np.array([320.0, 310.0])
    full, coarse = s.coefficients_mean(ts, T, subset=RULE)
    for got, ref in ((full, s.coefficients_mean(ts, T)), (coarse, s.coefficients_mean(ts[RULE], T))):
        np.testing.assert_allclose(got.exchange["convection"][0], ref.exchange["convection"][0], rtol=1e-14)
        np.testing.assert_allclose(got.source, ref.source, rtol=1e-14)
    with pytest.raises(fv.SolverError, match="subset"):
        s.coefficients_mean(ts, T, subset=RULE, weights=np.full(len(ts), 1.0 / len(ts)))


def test_corrected_coarse_rule_is_exact_for_separable_coefficients():
    s = _network(True)
    T0, T1 = np.array([300.0, 300.0]), np.array([304.0, 302.0])
    got, full = _corrected_at(s, [T0, T1], np.array([315.0, 311.0]))
    np.testing.assert_allclose(got.exchange["convection"][0], full.exchange["convection"][0], rtol=1e-12)
    np.testing.assert_allclose(got.source, full.source, rtol=1e-12)
    coarse = s.coefficients_mean(per.period_samples(1.0, 2048)[RULE], np.array([315.0, 311.0]))
    assert _err(coarse, full) > 1e-4 * abs(full.exchange["convection"][0]).max()  # the coarse rule alone is off


def test_corrected_coarse_rule_error_is_second_order_in_the_distance():
    s = _network(False)
    errs, raw = [], []
    for d in (8.0, 4.0, 2.0):
        T0 = np.array([300.0, 300.0])
        T = [T0, T0 + np.array([d, d / 2]), T0 + np.array([2 * d, d])]
        got, full = _corrected_at(s, T[:2], T[2])
        errs.append(_err(got, full))
        raw.append(_err(s.coefficients_mean(per.period_samples(1.0, 2048)[RULE], T[2]), full))
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    np.testing.assert_allclose(order, 2.0, atol=0.25)
    assert all(e < 0.1 * r for e, r in zip(errs, raw))  # an order of magnitude below the coarse rule's own error


def test_global_error_measure_sees_a_bias_of_the_whole_network():
    s = _network(False)
    ts = per.period_samples(1.0, 2048)
    avg = per._Averager(s, ts, 0.25, ripple=False, extrapolate=1e-3)
    T = np.array([330.0, 320.0])
    c = s.coefficients_mean(ts, T)
    biased = per._with_fields(c, {("source", 0): c.source + 0.05})  # 0.05 W more into volume a
    # the network's only way out is the 1 W/K conduction to the room: a uniform shift of 0.05 K
    np.testing.assert_allclose(avg._rate_error(0.0, T, c, biased, measure="global"), 0.05, rtol=1e-9)
    assert avg._rate_error(0.0, T, c, biased, measure="local") < 0.05


def test_coarse_rule_run_conserves_energy_and_meets_the_converged_network():
    s = _network(False)
    kw = dict(samples=2048, error_tol_K=1e-3, dt=0.5)
    span = (0.0, 3000.0)
    conv = fv.solve_periodic_averaged(s, 1.0, span, 300.0, reaverage_dT=0.0, extrapolate=None, **kw)  # every step
    full = fv.solve_periodic_averaged(s, 1.0, span, 300.0, reaverage_dT=0.25, coarse_samples=None, **kw)
    cv = fv.solve_periodic_averaged(s, 1.0, span, 300.0, reaverage_dT=0.25, coarse_samples=64, **kw)
    assert cv.stats.extra["full_averagings"] < 0.5 * cv.stats.extra["averagings"]
    assert full.stats.extra["full_averagings"] == full.stats.extra["averagings"]
    assert abs(cv.ledger.residual) <= 1e-9
    e_full, e_cv = float(np.abs(full.T - conv.T).max()), float(np.abs(cv.T - conv.T).max())
    # the correction adds at most its tolerance (1e-3 K) to the extrapolation's own error, on a 60 K rise
    assert e_cv <= e_full + 1e-3
    assert float(np.ptp(conv.T[:, 0])) > 50.0
