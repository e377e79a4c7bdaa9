"""Issue 13: the damper's analytic period averaging (fvthermal/damper/averaging.py) reproduces the sample-by-sample
averages of the engine's default path, for both layouts, both physics presets, refined parts, clamps and the oil's
thermal expansion; and runs through it equal runs without it."""

import numpy as np
import pytest

import clamping

from fvthermal.damper.averaging import OverlapAverager, overlap_pieces
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.periodic import period_samples, solve_periodic_averaged


def test_overlap_pieces_are_the_overlap_function_exactly():
    rng = np.random.default_rng(7)
    P = 400
    c = rng.normal(0.0, 0.1, (P, 4))
    m = rng.choice([-1.0, -0.5, 0.0, 0.5, 1.0], (P, 4))
    m[:, 2] = m[:, 0]  # the two ends of one interval share its slope, as the rows do
    mult = rng.uniform(0.1, 2.0, P)
    xs = np.sort(rng.uniform(-0.2, 0.2, 500))
    alpha, beta, lo, hi = overlap_pieces(c, m, mult, xs)
    direct = mult[:, None] * np.maximum(np.minimum(c[:, [0]] + m[:, [0]] * xs, c[:, [1]] + m[:, [1]] * xs)
                                        - np.maximum(c[:, [2]] + m[:, [2]] * xs, c[:, [3]] + m[:, [3]] * xs), 0.0)
    rebuilt = np.zeros_like(direct)
    covered = np.zeros_like(direct, dtype=int)
    for q in range(7):
        for r in range(P):
            sl = slice(lo[r, q], hi[r, q])
            rebuilt[r, sl] = alpha[r, q] + beta[r, q] * xs[sl]
            covered[r, sl] += 1
    assert np.all(covered == 1)  # the pieces tile the samples
    np.testing.assert_allclose(rebuilt, direct, rtol=0, atol=1e-14)


def _averager(system):
    return system._plan.groups[0].func._averager


def test_a_small_network_is_averaged_by_samples_and_a_refined_one_analytically():
    small = build_model(load_config()).compile()
    ts = period_samples(15.0, 256)
    small.coefficients_mean(ts, np.full(small.n, 310.0))
    assert _averager(small).answered == 0  # declined: the reference damper has fewer moving overlaps than 2 U
    big = build_model(load_config().with_overrides(**{"subdivision.rod": 200})).compile()
    big.coefficients_mean(ts, np.full(big.n, 310.0))
    assert _averager(big).answered == 1


def _flat(c):
    parts = [np.concatenate([np.ravel(np.asarray(a, dtype=float)) for a in c.exchange[k]]) for k in c.exchange]
    return np.concatenate(parts + [c.source, np.ravel(c.gas[3]), c.mdot])


CASES = [
    dict(),
    {"subdivision.rod": 40, "subdivision.pressure_tube": 6, "subdivision.reserve_tube": 5, "subdivision.rod_guide": 3, "clamp": "reference"},
    {"physics": "recommended", "subdivision.rod": 25},  # regime correlations, radiation, expansion, friction into solids
    {"layout": "monotube", "subdivision.rod": 12},
    {"layout": "monotube", "physics": "recommended"},
]


@pytest.mark.parametrize("over", CASES, ids=lambda o: ",".join(f"{k.split('.')[-1]}={v}" for k, v in o.items()) or "reference")
def test_analytic_averages_equal_the_sample_averages(over, monkeypatch):
    monkeypatch.setattr(OverlapAverager, "decline_factor", 0.0)  # the analytic path even where sampling is cheaper
    over = dict(over)
    if over.get("clamp") == "reference":  # constant clamp conductances beside the signal's entries
        over["clamp"] = [clamping.clamp_to_dict(c) for c in clamping.reference_clamps(0.3)]
    model = build_model(load_config().with_overrides(**over) if over else load_config())
    s = model.compile()
    ts = period_samples(float(model.excitation.period), 512)
    rng = np.random.default_rng(3)
    T = 300.0 + 60.0 * rng.random(s.n)
    s.group_means = True
    a = s.coefficients_mean(ts, T, want_mdot=True)
    assert s._plan.ok and _averager(s).answered == 1  # the damper's group answered every request: the analytic path ran
    s.group_means = False
    b = s.coefficients_mean(ts, T, want_mdot=True)
    fa, fb = _flat(a), _flat(b)
    np.testing.assert_allclose(fa, fb, rtol=1e-12, atol=1e-12 * np.max(np.abs(fb)))
    m_plain = s.transferred_many(ts, T)
    s.group_means = True
    np.testing.assert_allclose(s.transferred_many(ts, T), m_plain, rtol=1e-13, atol=1e-18)


def test_periodic_run_through_the_analytic_averages_equals_the_sampled_run(monkeypatch):
    monkeypatch.setattr(OverlapAverager, "decline_factor", 0.0)
    runs = []
    for hook in (True, False):
        model = build_model(load_config().with_overrides(**{"subdivision.rod": 30, "test.duration_s": 600.0}))
        s = model.compile()
        s.group_means = hook
        T0 = np.full(s.n, 293.15)
        sol = solve_periodic_averaged(s, float(model.excitation.period), (0.0, 600.0), T0, samples=256)
        runs.append(sol)
    np.testing.assert_allclose(runs[0].T, runs[1].T, rtol=0, atol=1e-9)
    assert runs[0].stats.extra["averagings"] == runs[1].stats.extra["averagings"]


@pytest.mark.parametrize("over", [{"subdivision.rod": 300, "subdivision.reserve_tube": 7}, {"layout": "monotube"}])
def test_the_shared_internal_h_columns_are_the_distinct_parameter_rows(over):
    """ConvectionClasses.freeze groups the internal-flow paths by their distinct (chamber, D, vfac, floor, L), in the
    lexicographic order of np.unique(axis=0): the columns the analytic averaging shares h(t) over."""
    p = build_model(load_config().with_overrides(**over)).compiler.classes.arr["internal"]
    keys = np.stack([p["chamber"], p["D"], p["vfac"], p["floor"], p["L"]], axis=1)
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    got = np.stack([p["u_chamber"], p["u_D"], p["u_vfac"], p["u_floor"], p["u_L"]], axis=1)
    np.testing.assert_array_equal(got, uniq)
    np.testing.assert_array_equal(p["u_inv"], inv.ravel())


@pytest.mark.parametrize("over", [CASES[1], CASES[2]], ids=["refined-clamped", "recommended-expansion"])
def test_coarse_rule_from_the_full_rules_samples_equals_its_own_averaging(over, monkeypatch):
    # the periodic averager's pair (the full rule and a coarse one nested in it, coefficients_mean's subset): the
    # damper's group answers both from one evaluation of h and of the tail, with the same values as two averagings
    monkeypatch.setattr(OverlapAverager, "decline_factor", 0.0)
    over = dict(over)
    if over.get("clamp") == "reference":
        over["clamp"] = [clamping.clamp_to_dict(c) for c in clamping.reference_clamps(0.3)]
    model = build_model(load_config().with_overrides(**over))
    s = model.compile()
    ts = period_samples(float(model.excitation.period), 512)
    rule = slice(4, None, 8)
    T = 300.0 + 60.0 * np.random.default_rng(5).random(s.n)
    full, coarse = s.coefficients_mean(ts, T, want_mdot=True, subset=rule)
    assert _averager(s).answered == 1  # one call answered both rules
    ref_full, ref_coarse = s.coefficients_mean(ts, T, want_mdot=True), s.coefficients_mean(ts[rule], T)
    for got, ref in ((full, ref_full), (coarse, ref_coarse)):
        np.testing.assert_allclose(_flat(got), _flat(ref), rtol=1e-13, atol=1e-13 * np.max(np.abs(_flat(ref))))
    np.testing.assert_array_equal(full.samples["mdot"], ref_full.samples["mdot"])
    assert np.max(np.abs(_flat(coarse) - _flat(full))) > 1e-6 * np.max(np.abs(_flat(full)))  # two different rules
