"""Issue 24: the whole explicit Euler step compiled (numba: fvthermal.explicit_numba with the damper's kernels) equals
the numpy step with the numpy signal (the oracle) to 1e-12, for both layouts, both presets, refinement, clamps and
expansion; without numba the numpy step runs and gives the same result."""

import functools

import numpy as np
import pytest

from fvthermal import explicit_numba, solvers as sv
from fvthermal.damper import compiled
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.errors import StabilityError
from fvthermal.stepping import _Recorder

from test_clamps import _ref_clamps

CASES = {
    "twintube-paper": {},
    "monotube-paper": {"layout": "monotube"},
    "twintube-recommended": {"physics": "recommended"},
    "monotube-recommended": {"layout": "monotube", "physics": "recommended"},
    # the recommended preset (regime correlations, tube_mixed over the stroke, the oil film, thermal expansion) refined
    # and clamped; the paper's preset with expansion is the twin-tube's free-surface shift with the power-law films
    "refined-recommended": {"physics": "recommended", "subdivision.rod": 12, "subdivision.reserve_tube": 5,
                            "subdivision.pressure_tube": 4},
    "clamps-recommended": {"physics": "recommended", "clamp": "ref"},
    "expansion": {"oil.thermal_expansion": True},
    "fan-raithby-hollands": {"heat_transfer.fan_air_speed_m_s": 3.0, "heat_transfer.gas_gap": "raithby_hollands"},
    "upstream-friction-fade": {"dissipation.stream_density": "upstream", "force.friction_N": 40.0,
                               "force.fade": "linear", "force.friction_deposit": "solids"},
}
# a span that is not a whole number of steps (the partial last step has its own W); output times at every step for a
# while (the benchmark's dense output: a linspace, the step times to round-off), between steps, two within one step,
# and at the partial step's end (the compiled blocks record them themselves: fvthermal.explicit_numba.record)
SPAN, DT = (0.0, 0.605), 0.01
T_EVAL = np.concatenate([np.linspace(0.0, 0.2, 21), [0.2345, 0.3, 0.3004, 0.3007, 0.5, 0.6, 0.605]])


def _model(over):
    over = dict(over)
    kw = {"clamp": _ref_clamps()} if over.pop("clamp", None) else {}
    cfg = load_config()
    return build_model(cfg.with_overrides(**over, **kw) if (over or kw) else cfg)


def _run(over, flag, path=None, t_eval=T_EVAL, **kw):
    model = _model(over)
    sig, s = model.compiler.signal, model.compile()
    sig.use_compiled(flag)
    T0 = float(model.T_initial) + 40.0  # warm: the films and the plates' regimes differ from the start state
    r = sv.solve_explicit(s, SPAN, T0, DT, t_eval, _path=path or ("kernel" if flag else "numpy"), **kw)
    return r, sig


@functools.lru_cache(maxsize=None)
def _oracle(name):
    """The numpy step with the numpy signal for case ``name`` (shared by the tests: read-only)."""
    return _run(CASES[name], False)


def _same(a, b, rtol=1e-12):
    np.testing.assert_allclose(a.T, b.T, rtol=rtol, atol=0.0)
    np.testing.assert_allclose(a.M, b.M, rtol=rtol, atol=0.0)
    # Q against the largest path heat: a path between nearly equal temperatures (g (T_a - T_b), bco-pt) carries
    # the temperatures' round-off times its large g
    np.testing.assert_allclose(a.Q, b.Q, rtol=0.0, atol=rtol * np.max(np.abs(b.Q)))
    np.testing.assert_allclose(a.source_Q, b.source_Q, rtol=rtol, atol=0.0)
    for k in ("sources_J", "boundaries_J"):
        x, y = getattr(a.ledger, k), getattr(b.ledger, k)
        assert x.keys() == y.keys()
        for n in x:
            assert abs(x[n] - y[n]) <= rtol * max(1.0, abs(y[n])), (k, n, x[n], y[n])
    assert a.stats.steps == b.stats.steps


@pytest.fixture(autouse=True)
def _short_runs_compiled(monkeypatch):
    monkeypatch.setattr(explicit_numba, "MIN_STEPS", 0)  # these runs are short (150 steps)


needs_numba = pytest.mark.skipif(not explicit_numba.numba_available(), reason="numba is not installed")


@needs_numba
@pytest.mark.parametrize("name", list(CASES))
def test_the_compiled_explicit_step_equals_the_numpy_step(name):
    got, sig = _run(CASES[name], True)
    assert got.stats.extra["path"] == "kernel-compiled", sig.explicit_reason
    assert sig.explicit_reason == "compiled"
    ref, sig0 = _oracle(name)
    assert ref.stats.extra["path"] == "kernel" and sig0._compiled is None  # the oracle: numpy step, numpy signal
    assert np.ptp(ref.T[-1]) > 0.1 and np.max(np.abs(ref.T[-1] - ref.T[0])) > 1e-3  # the run moved the temperatures
    _same(got, ref)


@needs_numba
def test_the_compiled_step_refuses_an_unstable_step_like_the_numpy_step():
    msgs = []
    for flag in (True, False):
        model = _model({})
        sig, s = model.compiler.signal, model.compile()
        sig.use_compiled(flag)
        with pytest.raises(StabilityError) as exc:
            sv.solve_explicit(s, (0.0, 20.0), float(model.T_initial), 0.2, [0.0, 20.0], _path="kernel" if flag else "numpy")
        msgs.append(str(exc.value))
    assert msgs[0] == msgs[1]


def test_without_numba_the_numpy_step_runs_and_gives_the_same_result(monkeypatch):
    ref, _ = _oracle("twintube-paper")
    monkeypatch.setattr(explicit_numba, "_nb", None)
    monkeypatch.setattr(compiled, "_nb", None)
    got, sig = _run({}, True)
    assert got.stats.extra["path"] == "kernel"
    _same(got, ref, rtol=1e-12)


def test_turned_off_the_numpy_step_runs_and_says_why():
    got, sig = _run({}, False, path="kernel")
    assert got.stats.extra["path"] == "kernel" and "turned off" in sig.explicit_reason
    _same(got, _oracle("twintube-paper")[0])


@needs_numba
def test_a_block_numba_cannot_compile_falls_back_to_the_numpy_step_from_the_start(monkeypatch):
    import numba

    ref, _ = _oracle("twintube-paper")

    def cannot(*a):
        raise numba.core.errors.TypingError("no compiled form for these types")

    monkeypatch.setattr(compiled, "explicit_block", cannot)
    got, _ = _run({}, True)
    assert got.stats.extra["path"] == "kernel" and "TypingError" in got.stats.extra["compiled_failed"]
    _same(got, ref)


@needs_numba
@pytest.mark.parametrize("name", ["twintube-paper", "monotube-recommended"])
def test_an_output_at_every_step_without_heat_rates_equals_the_numpy_step(name):
    """The benchmark's reference run: an output at every step (a linspace: the step times to round-off), from a
    time after the start (the first push is not the first step), no heat rates."""
    t_eval = np.linspace(0.05, 0.605, 112)
    got, _ = _run(CASES[name], True, t_eval=t_eval, save_heat_rates=False)
    ref, _ = _run(CASES[name], False, t_eval=t_eval, save_heat_rates=False)
    assert got.stats.extra["path"] == "kernel-compiled" and ref.stats.extra["path"] == "kernel"
    assert got.Q is None and ref.Q is None
    np.testing.assert_array_equal(got.t, ref.t)
    for k in ("T", "M", "source_Q"):
        np.testing.assert_allclose(getattr(got, k), getattr(ref, k), rtol=1e-12, atol=0.0)
    assert np.max(np.abs(got.T[-1] - got.T[0])) > 1e-3
    for k in ("sources_J", "boundaries_J"):
        x, y = getattr(got.ledger, k), getattr(ref.ledger, k)
        assert all(abs(x[n] - y[n]) <= 1e-12 * max(1.0, abs(y[n])) for n in y)


class _Sys:  # what _Recorder reads of a network
    def __init__(self, n, nE, ns):
        self.n, self.n_exchange, self.source_names = n, nE, [f"s{i}" for i in range(ns)]


@needs_numba
@pytest.mark.parametrize("save_q", [True, False])
def test_the_compiled_push_records_what_the_recorder_records(save_q):
    """explicit_numba.record against _Recorder.push on the same pushes: outputs before the first push, several
    within one step, one exactly at a step time, one just past it (within the tolerance), none in a step, and the
    last output at the end: bit for bit."""
    rng = np.random.default_rng(3)
    n, ncc, nr, na, ns = 3, 2, 1, 2, 2
    nE = ncc + nr + na
    IX = np.zeros(40, np.int64)
    k0, qcc, q0, adv = 0, ns, ns + ncc, ns + ncc + nr
    IX[[explicit_numba.I_N, explicit_numba.I_NCC, explicit_numba.I_NR, explicit_numba.I_NA]] = n, ncc, nr, na
    IX[[explicit_numba.I_K0, explicit_numba.I_QCC0, explicit_numba.I_QR0, explicit_numba.I_ADV0]] = k0, qcc, q0, adv
    t_eval = np.array([-1.0, 0.0, 0.25, 0.5, 0.50000000001, 0.7, 0.75, 0.9, 1.5, 2.0])
    times = [0.0, 0.5, 1.0, 1.25, 1.5, 2.0]
    ref = _Recorder(_Sys(n, nE, ns), t_eval, save_q)
    got = _Recorder(_Sys(n, nE, ns), t_eval, save_q)
    kr, fr = np.array([0, 0, int(save_q)], np.int64), np.zeros(1)
    oQ = got.Q if save_q else np.zeros((0, nE))
    bufs = [np.empty(n), np.empty(n), np.empty(nE), np.empty(ns), np.empty(nE)]
    for t in times:
        z, T, M = rng.normal(size=adv + 2 * na), rng.normal(300.0, 10.0, n), rng.uniform(0.1, 1.0, n)
        Q = np.concatenate([z[qcc:qcc + ncc], z[q0:q0 + nr], z[adv:adv + na] + z[adv + na:adv + 2 * na]])
        ref.push(t, T, M, Q, z[k0:k0 + ns])
        nxt = explicit_numba.record(t, kr, fr, t_eval, got.T, got.M, oQ, got.S, *bufs, z, T, M, IX)
        assert kr[0] == ref.k and nxt == (t_eval[ref.k] if ref.k < len(t_eval) else np.inf)
    assert ref.k == len(t_eval)
    for k in ("T", "M", "S") + (("Q",) if save_q else ()):
        np.testing.assert_array_equal(getattr(got, k), getattr(ref, k))
