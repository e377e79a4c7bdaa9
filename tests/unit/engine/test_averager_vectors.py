"""The periodic averager's coefficients laid out as vectors (fvthermal.periodic._Layout, docs/model.md §8).

The averager blends, corrects and compares its averagings as one vector each instead of field by field; that must
give the very same numbers as the field-by-field functions it replaces (:func:`fvthermal.periodic._blend`,
``_Averager._corrected_fields``), and fall back to them for averages laid out differently."""

from __future__ import annotations

import numpy as np

import fvthermal as fv
from fvthermal import periodic as per


def _network():
    """Two solids and a room: a moving h(t, T), a heated source that moves with T_b, a fixed conduction."""

    def drive(t, T):
        t = np.asarray(t, float)
        T = np.asarray(T, float)
        h = 20.0 * np.abs(np.sin(2 * np.pi * t)) ** (1.0 + 1e-2 * (T[0] - 300.0))
        q = 30.0 * (1.0 + 0.5 * np.cos(2 * np.pi * t)) * (1.0 + 1e-3 * (T[1] - 300.0))
        return np.stack([h, q], -1)

    g = fv.SignalGroup("drive", drive, 2, vectorized_time=True)
    net = fv.Network("vectors")
    net.extend([fv.Solid("a", C=50.0), fv.Solid("b", C=80.0), fv.Boundary("amb", T=300.0),
                fv.Convection("h", "a", "b", h=g[0], area=0.1), fv.Source("q", "a", Q=g[1]),
                fv.Conduction("k", "b", "amb", G=1.0)])
    return net.compile()


def _same(a, b):
    """Every field of two sets of coefficients equal to the bit (the same constants too)."""
    fa, fb = per._fields(a), per._fields(b)
    assert list(fa) == list(fb)
    for k in fa:
        assert np.array_equal(np.asarray(fa[k]), np.asarray(fb[k])), k
    assert (a.dQ is None) == (b.dQ is None)


TS = per.period_samples(1.0, 256)
PATH = [np.array([300.0, 300.0]), np.array([303.0, 301.0]), np.array([307.0, 303.5])]


def test_blend_of_vectors_is_the_field_by_field_blend_to_the_bit():
    s = _network()
    for order in (1, 2):
        avg = per._Averager(s, TS, 1e9, ripple=False, extrapolate=1e-3)
        avg.order = order
        for T in PATH:
            avg._keep(T, s.coefficients_mean(TS, T))
        assert avg._mv is not None  # laid out as vectors
        for Tq in (np.array([310.0, 305.0]), np.array([305.0, 302.0])):  # extrapolated, interpolated
            ws, _, _ = avg._place(Tq)
            got = avg._blend_kept(ws)
            ref = per._blend([h[1] for h in avg.hist], ws)
            _same(got, ref)
            assert not np.array_equal(got.exchange["convection"][0], avg.hist[-1][1].exchange["convection"][0])


def test_corrected_coarse_rule_of_vectors_is_the_field_by_field_one_to_the_bit():
    s = _network()
    rule = slice(2, None, 4)
    avg = per._Averager(s, TS, 0.25, ripple=False, extrapolate=1e-3, coarse=rule)
    for T in PATH[:2]:
        full, coarse = s.coefficients_mean(TS, T, subset=rule)
        avg.fulls.append((np.asarray(T, float), full, coarse))
    Tq = PATH[2]
    ws, _, _ = avg._full_place(Tq)
    got = avg._corrected(s.coefficients_mean(TS[rule], Tq), ws)
    _same(got, avg._corrected_fields(s.coefficients_mean(TS[rule], Tq), ws, avg.fulls))


def test_averages_laid_out_otherwise_fall_back_to_the_fields():
    s = _network()
    avg = per._Averager(s, TS, 1e9, ripple=False, extrapolate=1e-3)
    cs = [s.coefficients_mean(TS, T) for T in PATH]
    avg._keep(PATH[0], cs[0])
    cs[1].dQ, cs[1].dgas = np.zeros(s.n_exchange), np.zeros(0)  # a ripple correction the first did not carry
    avg._keep(PATH[1], cs[1])
    assert avg._layout.flat(cs[1]) is None and avg._mv is None
    ws, _, _ = avg._place(PATH[2])
    _same(avg._blend_kept(ws), per._blend([h[1] for h in avg.hist], ws))


def test_a_run_on_vectors_equals_the_run_field_by_field(monkeypatch):
    s = _network()
    kw = dict(samples=256, error_tol_K=1e-3, dt=0.5, reaverage_dT=0.25, coarse_samples=32)
    fast = fv.solve_periodic_averaged(s, 1.0, (0.0, 2000.0), 300.0, **kw)
    monkeypatch.setattr(per._Layout, "flat", lambda self, c: None)  # every set "not laid out": the field path
    ref = fv.solve_periodic_averaged(s, 1.0, (0.0, 2000.0), 300.0, **kw)
    assert fast.stats.extra["averagings"] == ref.stats.extra["averagings"] > 4
    assert np.array_equal(fast.T, ref.T)


def test_rate_difference_by_one_evaluation_is_the_difference_of_two():
    s = _network()
    avg = per._Averager(s, TS, 1e9, ripple=False, extrapolate=1e-3)
    for T in PATH[:2]:
        avg._keep(T, s.coefficients_mean(TS, T))
    Tq = PATH[2]
    pred = avg._blend_kept(avg._place(Tq)[0])
    c = s.coefficients_mean(TS, Tq)
    Tx = s.extended(0.0, Tq)
    two = s.energy_rate(c, Tx)[0] - s.energy_rate(pred, Tx)[0]
    one = avg._rate_difference(c, pred, Tx)
    assert np.max(np.abs(two)) > 1e-3  # the prediction is visibly off: a difference to measure
    np.testing.assert_allclose(one, two, rtol=0, atol=1e-12 * np.max(np.abs(s.energy_rate(c, Tx)[0])))
    # the fixed conduction (the same in both) drops out; with both factors of the convection's product different
    # the rates are not linear in the difference: two evaluations
    c2 = per._with_fields(c, {("convection", 1): 1.5 * c.exchange["convection"][1]})
    assert avg._rate_difference(c2, pred, Tx) is None
    G = s.jacobian_diagonal_sum(c2, Tx)
    two2 = s.energy_rate(c2, Tx)[0] - s.energy_rate(pred, Tx)[0]
    np.testing.assert_allclose(avg._rate_error(0.0, Tq, c2, pred), np.max(np.abs(two2) / G), rtol=1e-12)
