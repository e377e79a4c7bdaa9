"""Issue 13: period means through a signal group's own ``averager`` (fvthermal.averaged) equal the sample-by-sample
means of the default path, for every coefficient kind: products with a constant and of two entries, plain means,
weighted means, mass-flow splits, gas volume ratios."""

import numpy as np
import pytest

import fvthermal as fv

W = 2 * np.pi


def drive(t, T):
    """Entries: [h, A, G, A_rad, mdot, Q, V, Vd] with a temperature dependence in h and Q."""
    t = np.asarray(t, dtype=float)
    s, c = np.sin(W * t), np.cos(W * t)
    h = 50.0 + 20.0 * np.abs(c) + 0.1 * (T[0] - 300.0)
    A = 0.01 * (1.5 + s)
    G = 2.0 + np.maximum(s, 0.0)
    Ar = 0.02 + 0.005 * c
    m = 0.03 * c
    Q = 10.0 * (1 + s) ** 2 * (1 + 0.01 * (T[1] - 300.0))
    V = 1e-4 * (1.2 + 0.3 * s)
    Vd = 1e-4 * 0.3 * W * c
    return np.stack(np.broadcast_arrays(h, A, G, Ar, m, Q, V, Vd), axis=-1)


class BruteAverager:
    """An averager that forms the products itself from ``drive`` (what a real one must reproduce)."""

    def __init__(self):
        self.calls = 0

    def __call__(self, ts, T, weights, pairs, columns):
        self.calls += 1
        s = drive(ts, T)
        w = np.full(len(ts), 1.0 / len(ts)) if weights is None else weights
        other = np.where(pairs[:, 1] >= 0, pairs[:, 1], 0)
        prod = s[:, pairs[:, 0]] * np.where(pairs[:, 1] >= 0, s[:, other], 1.0)
        return w @ prod, s[:, columns]


def network(averager=None):
    g = fv.SignalGroup("drive", drive, 8, vectorized_time=True, averager=averager)
    net = fv.Network("hooked")
    net.extend([fv.Liquid("oil1", mass0=0.2, c0=1900.0, c1=3.0), fv.Liquid("oil2", mass0=0.3, c0=1900.0, c1=3.0),
                fv.Solid("wall", C=400.0), fv.Gas("gas", mass=1e-4, cv=743.0, R=296.8, volume=g[6], volume_rate=g[7]),
                fv.Boundary("amb", T=295.0),
                fv.Convection("h1", "oil1", "wall", h=g[0], area=g[1]),  # product of two entries
                fv.Convection("h2", "oil2", "wall", h=120.0, area=g[1]),  # constant times an entry
                fv.Convection("h3", "wall", "amb", h=8.0, area=0.05),  # constant
                fv.Conduction("slide", "wall", "oil2", G=g[2]), fv.Conduction("fix", "gas", "amb", G=0.3),
                fv.Radiation("rad", "wall", "amb", area=g[3], exchange_factor=0.7),
                fv.Advection("flow", "oil1", "oil2", mdot=g[4]), fv.Advection("back", "oil2", "oil1", mdot=0.01),
                fv.Source("diss", "oil1", Q=g[5]), fv.Source("const", "wall", Q=3.0),
                fv.Conduction("og", "oil1", "gas", G=0.2)])
    return net.compile()


def _flat(c):
    parts = [np.concatenate([np.ravel(np.asarray(a, dtype=float)) for a in c.exchange[k]]) for k in c.exchange]
    return np.concatenate(parts + [c.source, np.ravel(c.gas[3]), c.mdot])


@pytest.mark.parametrize("weighted", [False, True])
def test_group_averager_gives_the_sample_means_of_every_coefficient(weighted):
    av = BruteAverager()
    hooked, plain = network(av), network(av)
    plain.group_means = False
    ts = fv.periodic.period_samples(1.0, 64)
    w = None
    if weighted:
        w = np.linspace(1.0, 3.0, len(ts))
        w /= w.sum()
    T = np.array([330.0, 320.0, 310.0, 305.0])
    a = hooked.coefficients_mean(ts, T, want_mdot=True, weights=w)
    b = plain.coefficients_mean(ts, T, want_mdot=True, weights=w)
    assert av.calls == 1  # the hooked network asked once; the plain one never
    np.testing.assert_allclose(_flat(a), _flat(b), rtol=1e-13, atol=1e-15)
    np.testing.assert_array_equal(a.samples["mdot"], b.samples["mdot"])
    # the structure the templates expect: products carried in the first factor, ones in the second
    np.testing.assert_array_equal(a.exchange["convection"][1], np.ones(3))


def test_a_group_without_averager_or_a_callable_coefficient_falls_back_to_samples():
    s = network(None)
    ts = fv.periodic.period_samples(1.0, 32)
    T = np.full(4, 300.0)
    s.coefficients_mean(ts, T)
    assert s._plan is not None and not s._plan.ok
    net = network(BruteAverager()).network
    net.paths["extra"] = fv.Conduction("extra", "wall", "amb", G=lambda t, T: 1.0 + t)
    s2 = net.compile()
    s2.coefficients_mean(ts, T)
    assert not s2._plan.ok


def test_averaged_run_through_the_hook_equals_the_plain_run():
    runs = []
    for hook in (True, False):
        s = network(BruteAverager())
        s.group_means = hook
        sol = fv.solve_periodic_averaged(s, 1.0, (0.0, 200.0), 300.0, samples=64)
        runs.append(sol.T)
    np.testing.assert_allclose(runs[0], runs[1], rtol=0, atol=1e-9)
