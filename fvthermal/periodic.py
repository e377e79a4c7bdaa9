"""Solvers for periodic excitation that do not resolve every stroke (docs/model.md §8).

A thermal stability test strokes the damper at 1–15 Hz while its temperatures
move over minutes. Over one period ``P`` of the excitation the temperatures
hardly change, so the network is replaced by its *period average*: every
coefficient product (h·A, the split mdot+/mdot- of each stream, F·ẋ, the gas's
dV/dt / V) is averaged over ``K`` samples of one period at the current
temperatures (midpoint rule, spectrally accurate for smooth periodic
functions). The averaged system is autonomous and is integrated with large
implicit steps; the averages are recomputed only when a temperature has moved
far enough since the last average, and extrapolated along the secant of the
last two averages in between (how far is set by that extrapolation's measured
error; held averages, recomputed every ``reaverage_dT``, on request). This is first-order
averaging (Sanders, Verhulst & Murdock, *Averaging Methods in Nonlinear
Dynamical Systems*, 2007, ch. 2): its error is O(ripple).

The *ripple correction* (``ripple=True``, off by default; second-order
averaging) targets that error. Volumes whose time constant is shorter than the period (the oil
chambers, the gas, thin parts) ripple within a period, and their ripple
correlates with the moving coefficients: a gas that is hottest when it is
most compressed, oil that is hotter when it flows one way. With the slow
temperatures frozen, :func:`ripple_correction` solves the linearised periodic
response of the fast volumes on the sample grid (Crank–Nicolson, periodic by
its monodromy matrix) and adds to every path the mean product of its
derivative and the ripple, ``mean(dQ/dT θ(t))``, as a constant correction.
The corrections of exchange paths cancel in pairs, so energy is still
conserved exactly; the gas part is the net compression work of the cycle.
:func:`averaging_error_estimate` measures what remains against the resolved
solution. On the reference damper the uncorrected average stays within 0.1 K of
explicit Euler over the whole test (benchmarks/latest.json), and the linear correction does
not improve on it reliably (what remains comes from coefficients that depend
nonlinearly on the rippling temperatures, which it linearises away), so it
stays an option.

* :func:`solve_periodic_averaged` — the transient of the averaged network;
* :func:`solve_periodic_steady` — the periodic steady state (the
  stabilisation temperatures) directly, by Newton on the averaged balance;
* :func:`averaging_error_estimate` — resolves a few periods from an averaged
  state and turns the mismatch of the mean energy rates into a temperature
  error by the averaged network's linear response.

Temperatures returned are period means; the liquid masses are their period
means (mass is conserved exactly).
"""

from __future__ import annotations

import time

import numpy as np

from .coefficient_sources import PeriodAveragedSource
from .coefficients import Coefs
from .compiled import CompiledNetwork
from .errors import SolverError
from .averaged import period_samples  # noqa: F401  (re-exported)
from .ripple import _fast_set, _sample_rates, initial_mean_offset, ripple_correction  # noqa: F401  (re-exported)
from .solvers import LinearSolver, _as_system, _initial, solve_implicit, solve_steady

__all__ = ["EXTRAPOLATE_TOL", "COARSE_SAMPLES", "coarse_rule", "solve_periodic_averaged", "solve_periodic_steady", "averaging_error_estimate", "period_samples", "mean_masses", "ripple_correction"]

#: the default tolerance [K] of the averaged coefficients' extrapolation between averagings (:class:`_Averager`),
#: measured on the reference damper over the 6000 s test: against the resolved explicit reference (every probe,
#: the benchmark's 0.05 K target) 0.041 K with 25 averagings, against 0.037 K with 48 held for 0.25 K; 3e-3 K: 0.042 K
#: with 21; 1e-2 K: 0.058 K with 16, over the target
EXTRAPOLATE_TOL = 1e-3

#: the samples per period of the coarse rule that, corrected by the full rule's ratio to it, gives the averages between
#: full averagings (:class:`_Averager`; None: every averaging by the full rule). Its cost is mostly fixed (on the
#: reference damper 0.65 ms against 2.2 ms for 2048 samples at 17 volumes, 1.4 against 3.8 ms at 10^3), so more
#: samples buy little; 32, 64 and 128 took 6, 6 and 7 full averagings of 26 at 17 volumes
COARSE_SAMPLES = 64


def mean_masses(system: CompiledNetwork, ts: np.ndarray, period: float, T, mdot_samples=None) -> np.ndarray:
    """Period-mean mass of every volume, integrating the mass flows over one period from ``M0``.

    ``mdot_samples`` (K, n_adv), the flows at ``ts`` of an averaging already done at ``T``, saves evaluating them again.
    """
    M = system.M0.copy()
    if not system.liquid.any() or system.Dm.shape[1] == 0:
        return M
    if system.adv_transferred.all():  # exact: the mean of M0 + D m(t) over the samples
        m_bar = system.transferred_many(ts, T).mean(axis=0) - system.transferred(float(ts[0]) - 0.5 * period / len(ts), T)
        Mt_mean = system.M0 + system.Dm @ m_bar
        if np.any(Mt_mean[system.liquid] <= 0):
            raise SolverError("periodic: a liquid volume empties during the period")
        return Mt_mean
    mdot = system._coef["advection"][0].many(ts, T, {"_time": system.time_cache}) if mdot_samples is None else mdot_samples
    dM = np.asarray(system.Dm @ np.asarray(mdot).T).T  # (K, n)
    step = period / len(ts)
    cum = np.cumsum(dM, axis=0) * step - 0.5 * dM * step  # midpoint samples
    Mt = system.M0 + cum
    if np.any(Mt[:, system.liquid] <= 0):
        raise SolverError("periodic: a liquid volume empties during the period")
    return Mt.mean(axis=0)


def coefficient_change(system: CompiledNetwork, new, old) -> float:
    """Largest change between two sets of (averaged) coefficients, as a heat rate per kelvin of
    temperature difference relative to the network's total conductance: ``max |d(hA, G, mdot c, ...)| / mean |.|``,
    plus the change of the source powers relative to their total (a dimensionless measure of how far the
    linear operator and the load moved)."""
    num, den = 0.0, 0.0
    for k in ("conduction", "convection", "radiation"):
        if len(system.a[k]):
            a, b = new.exchange[k][0] * (new.exchange[k][1] if k != "conduction" else 1.0), \
                old.exchange[k][0] * (old.exchange[k][1] if k != "conduction" else 1.0)
            num = max(num, float(np.max(np.abs(a - b))))
            den += float(np.sum(np.abs(b)))
    if len(system.a["advection"]):
        c0 = system._adv_u[0]
        for j in (0, 1):
            num = max(num, float(np.max(np.abs(new.exchange["advection"][j] - old.exchange["advection"][j]) * c0)))
            den += float(np.sum(np.abs(old.exchange["advection"][j]) * c0))
    rel = num / max(den / max(1, system.n_exchange), 1e-300)
    if len(new.source):
        rel = max(rel, float(np.max(np.abs(new.source - old.source))) / max(float(np.sum(np.abs(old.source))), 1e-300))
    return rel


def _fields(c):
    """The arrays of a set of coefficients, in a fixed order: ``(kind, position)`` -> array."""
    out = {(k, j): x for k, v in c.exchange.items() for j, x in enumerate(v)}
    out.update({("gas", j): x for j, x in enumerate(c.gas)})
    out[("source", 0)], out[("mdot", 0)] = c.source, c.mdot
    if c.dQ is not None:
        out[("dQ", 0)], out[("dgas", 0)] = c.dQ, c.dgas
    return out


def _moving_fields(cs) -> set:
    """The fields (:func:`_fields`) of float arrays that differ between the averagings ``cs`` (the others are constants:
    the unit factors, the streams' specific heats, the gases' masses)."""
    fs = [_fields(c) for c in cs]
    moving = set()
    for key, y in fs[-1].items():
        if not isinstance(y, np.ndarray) or y.dtype.kind != "f":
            continue
        xs = [f.get(key) for f in fs[:-1]]
        if any(x is None or not isinstance(x, np.ndarray) or x.shape != y.shape for x in xs):
            continue
        yb = None
        for x in xs:
            if x is y:
                continue
            if yb is None:
                yb = y.tobytes()
            if x.tobytes() != yb:  # bitwise (np.array_equal's tests cost ~10x more on these small arrays)
                moving.add(key)
                break
    return moving


def _blend(cs, ws, moving=None):
    """The coefficients ``sum_i ws[i] cs[i]`` of a few averagings (weights summing to 1: an interpolation or
    extrapolation of every averaged array; the constants, and every field not in ``moving`` when it is given,
    are the last one's).

    Gross stream flows and conductances stay non-negative (an extrapolation past a flow's zero clips at it)."""
    last = cs[-1]
    if ws[-1] == 1.0 and not any(ws[:-1]):
        return last
    if moving is None:
        moving = _moving_fields(cs)
    fs = [_fields(c) for c in cs]

    def lin(key, keep_sign=False):
        y = fs[-1][key]
        if key not in moving:
            return y
        z = ws[-1] * y
        for w, f in zip(ws[:-1], fs[:-1]):
            z = z + w * f[key]
        return np.maximum(z, 0.0) if keep_sign else z

    ex = {k: tuple(lin((k, j), keep_sign=_nonnegative((k, j))) for j in range(len(v))) for k, v in last.exchange.items()}
    gas = tuple(lin(("gas", j)) for j in range(len(last.gas)))
    out = Coefs(ex, lin(("source", 0)), gas, lin(("mdot", 0)), averaged=last.averaged)
    if all(c.dQ is not None for c in cs):
        out.dQ, out.dgas = lin(("dQ", 0)), lin(("dgas", 0))
    else:
        out.dQ, out.dgas = last.dQ, last.dgas
    return out


def _nonnegative(key) -> bool:
    """Whether the field ``key`` (:func:`_fields`) is a conductance or a gross stream flow (never negative)."""
    return (key[0] == "advection" and key[1] < 2) or key[0] in ("conduction", "convection")


def _with_fields(c, new, clip=True):
    """A copy of the coefficients ``c`` with the fields (:func:`_fields`) in ``new`` replaced (conductances and
    gross flows clipped at zero, unless ``clip`` is false: already done)."""
    old = _fields(c)

    def get(key):
        if key not in new:
            return old[key]
        z = new[key]
        return np.maximum(z, 0.0) if clip and _nonnegative(key) else z

    ex = {k: tuple(get((k, j)) for j in range(len(v))) for k, v in c.exchange.items()}
    gas = tuple(get(("gas", j)) for j in range(len(c.gas)))
    out = Coefs(ex, get(("source", 0)), gas, get(("mdot", 0)), averaged=c.averaged)
    out.dQ, out.dgas = c.dQ, c.dgas
    return out


class _Layout:
    """The float arrays of a network's averaged coefficients (:func:`_fields`, in its order) laid end to end in one
    vector, so that the averager's comparisons, blends and corrections are a few whole-vector operations instead of
    a few per field. Elementwise and in the same order as the field-by-field functions (:func:`_moving_fields`,
    :func:`_blend`), so the same values to the bit. Empty arrays are left out (they never move)."""

    def __init__(self, c):
        f = _fields(c)
        self.keys = [k for k, y in f.items() if isinstance(y, np.ndarray) and y.dtype.kind == "f" and y.size]
        self.shapes = [f[k].shape for k in self.keys]
        sizes = [f[k].size for k in self.keys]
        ends = np.cumsum(sizes).tolist()
        self.starts = np.array([e - n for n, e in zip(sizes, ends)], dtype=np.intp)
        self.bounds = [(e - n, e) for n, e in zip(sizes, ends)]
        self.size = ends[-1] if ends else 0
        self.nonneg = np.repeat([_nonnegative(k) for k in self.keys], sizes).astype(bool)
        # the structure every laid-out set must share: its exchange tuples' lengths, its gas tuple's, dQ or not
        self.structure = (tuple((k, len(v)) for k, v in c.exchange.items()), len(c.gas), c.dQ is None)
        self.flat_1d = all(len(sh) == 1 for sh in self.shapes)
        # the energy rates are linear in each of these alone: a source, a rate correction (sums)
        self.additive = np.array([k[0] in ("source", "dQ", "dgas") for k in self.keys], dtype=bool)
        # ... and in each factor of a template's product (docs/model.md §2: G; h A; F A; m R Vd / V) where the
        # product's other factors are fixed; in the two gross flows of a stream together (mp u(Ta) - mn u(Tb))
        self._products = {}
        for n, k in enumerate(self.keys):
            kind, j = k
            if kind == "advection":
                self._products.setdefault(("advection", "flows" if j < 2 else j), []).append(n)
            elif kind in c.exchange or kind == "gas":
                self._products.setdefault((kind, None), []).append(n)
        self._parts = {}

    def linear_part(self, differs):
        """``(elements, plan)`` of the fields whose difference between two sets of averages gives the difference of
        their energy rates (:meth:`~fvthermal.compiled.CompiledNetwork.energy_rate` is linear in it), where the
        fields that differ, ``differs``, allow that (at most one factor of each product, a stream's two gross flows
        together, a gas's V fixed, the advection's specific heats fixed); None where they do not."""
        key = differs.tobytes()
        got = self._parts.get(key)
        if got is None:
            ok = True
            take = differs | self.additive
            for (kind, what), fields in self._products.items():
                n_diff = int(np.count_nonzero(differs[fields]))
                if kind == "advection" and what != "flows":
                    ok &= n_diff == 0
                    continue
                if kind == "gas":
                    ok &= n_diff <= 1 and not any(differs[n] and self.keys[n][1] == 2 for n in fields)
                elif kind != "advection":
                    ok &= n_diff <= 1
                if n_diff == 0:  # a product the same in both: its difference is zero (one factor, the flows: a - a)
                    take[fields if kind == "advection" else fields[:1]] = True
            got = self._parts[key] = self.part(take) if ok else None
        return got

    def _get(self, c, key):
        kind, j = key
        if kind in c.exchange:
            return c.exchange[kind][j]
        return c.gas[j] if kind == "gas" else getattr(c, kind)

    def flat(self, c):
        """The vector of ``c``'s float arrays (computed once per set: kept on it), or None where ``c`` is not laid
        out as this layout's."""
        got = getattr(c, "_flat", None)
        if got is not None and got[0] is self:
            return got[1]
        if not self.keys or (tuple((k, len(v)) for k, v in c.exchange.items()), len(c.gas), c.dQ is None) != self.structure:
            return None
        parts = [self._get(c, k) for k in self.keys]
        for y, shape in zip(parts, self.shapes):
            if not isinstance(y, np.ndarray) or y.dtype.kind != "f" or y.shape != shape:
                return None
        z = np.concatenate(parts if self.flat_1d else [y.ravel() for y in parts])
        c._flat = (self, z)
        return z

    def moving(self, flats) -> np.ndarray:
        """Per field of the layout: whether it differs (bitwise) between the vectors ``flats`` and the last of them."""
        last = flats[-1].view(np.int64)
        neq = np.zeros(self.size, dtype=bool)
        for x in flats[:-1]:
            if x is not flats[-1]:
                neq |= x.view(np.int64) != last
        return np.logical_or.reduceat(neq, self.starts) if self.size else np.zeros(0, dtype=bool)

    def part(self, mask):
        """``(elements, plan)`` of the fields flagged in ``mask``: their positions in the vector, and where each of
        them lies in the gathered part (what :meth:`build` reads)."""
        idx, fields, at = [], [], 0
        for k, shape, (a, b), m in zip(self.keys, self.shapes, self.bounds, mask):
            if m:
                idx.append(np.arange(a, b))
                fields.append((k, at, at + b - a, shape))
                at += b - a
        ex, other = {}, []
        for k, a, b, shape in fields:
            (ex.setdefault(k[0], []) if k[0] not in ("gas", "source", "mdot", "dQ", "dgas") else other).append(
                (k, a, b, shape if len(shape) != 1 else None))
        return (np.concatenate(idx) if idx else np.zeros(0, dtype=np.intp)), (fields, ex, other)

    @staticmethod
    def build(c, z, plan):
        """The coefficients ``c`` with the fields of ``plan`` (:meth:`part`) replaced by their slices of ``z`` (the
        dQ and dgas corrections too: what :func:`_blend` carries); the other arrays are ``c``'s own."""
        _, ex_plan, other = plan
        ex = dict(c.exchange)
        for kind, lst in ex_plan.items():
            t = list(ex[kind])
            for (_, j), a, b, shape in lst:
                t[j] = z[a:b] if shape is None else z[a:b].reshape(shape)
            ex[kind] = tuple(t)
        src, gas, mdot, dQ, dgas = c.source, c.gas, c.mdot, c.dQ, c.dgas
        if other:
            gas = list(gas)
            for (kind, j), a, b, shape in other:
                v = z[a:b] if shape is None else z[a:b].reshape(shape)
                if kind == "gas":
                    gas[j] = v
                elif kind == "source":
                    src = v
                elif kind == "mdot":
                    mdot = v
                elif kind == "dQ":
                    dQ = v
                else:
                    dgas = v
            gas = tuple(gas)
        out = Coefs(ex, src, gas, mdot, averaged=c.averaged)
        out.dQ, out.dgas = dQ, dgas
        return out


class _Averager:
    """Caches the period-averaged coefficients, refreshed when T has moved by ``threshold`` K.

    With ``rtol`` the threshold is not fixed but measured: each re-averaging
    compares the new averages with the previous ones (:func:`coefficient_change`)
    and, from the temperature move that caused the change, sets the next
    threshold so that the coefficients are expected to move by ``rtol``
    (relative) before they are averaged again; ``threshold`` is then the upper
    bound and ``threshold / 100`` the lower.

    With ``extrapolate`` (a temperature tolerance [K], e.g. 1e-3) the averages
    between averagings are not held constant but extrapolated along the path of
    the last ``order`` + 1 averagings (Lagrange in the path's length, the
    query placed on it by its projection on the last secant). The averaged
    coefficients are smooth functions of the temperatures (docs/model.md §8),
    so along the slow trajectory of a heating test this is of order ``order`` +
    1 in the distance moved, and the network the stepper sees varies
    continuously instead of jumping at each re-averaging. The tolerance is an
    error estimate: each re-averaging compares the new averages with the
    extrapolation's prediction at the same T, as the temperature error its
    missing energy rates would cause (:meth:`_rate_error`: each volume's rate
    error over its own conductance), and sets the next threshold so that this
    is expected to be ``extrapolate`` (error ~ distance^(order + 1)), between
    ``threshold`` and ``threshold × max_stretch``, growing at most
    ``max_grow`` times per averaging. Off the last secant's line the
    extrapolation is trusted only up to ``threshold``: there it is re-averaged
    as held averages are.

    With ``coarse`` (a slice of ``ts``: a coarse rule nested in the full one) most of those averagings are made by
    the coarse rule as a control variate (docs/model.md §8). The averaged network stays the full rule's
    (first-order averaging over ``ts``: Sanders, Verhulst & Murdock, *Averaging Methods in Nonlinear Dynamical
    Systems*, 2007, ch. 2); the coarse rule approximates it between full averagings. Each coarse average is scaled
    by the full rule's ratio to it, and that ratio is interpolated or extrapolated along the secant of the last two full
    averagings (held after the first). The ratio depends on T only through the shape of each
    coefficient's period wave, so the correction is exact where time and temperature separate and otherwise second
    order in the distance from the full averagings (first order while it is held). Every full averaging
    compares the corrected coarse rule with the full one at the same T, by the global measure of
    :meth:`_rate_error` (a bias of one sign persists from one averaging to the next and moves the whole network). It
    then sets how far [K, max norm] the state may move from the last full averaging, or off their secant's line, before the
    next one: so that the error's mean over that interval (what persists; for an error growing as the distance to the
    power p + 1, 1/(p + 2) of its end value) is expected to be ``full_share × extrapolate``, between ``threshold``
    and ``threshold × full_stretch``, growing at most ``max_grow`` times per full averaging. Both rules of a full averaging come from
    one sampling (:meth:`~fvthermal.compiled_means.CoefficientMeans.coefficients_mean`'s ``subset``).
    """

    #: the largest threshold of the extrapolating averager, in units of ``threshold``
    max_stretch = 32.0
    #: the largest growth of the threshold from one averaging to the next
    max_grow = 2.0
    #: the extrapolation's polynomial order (1: the secant of the last two averagings; 2: the parabola of three).
    #: On the reference damper over the 6000 s test (the coarse rule on), against the same stepper averaging at every
    #: step: order 1 took 26 averagings for 0.0058 K at 17 volumes and 24 for 0.027 K at 10^3; order 2 took 21 for
    #: 0.0015 K and 23 for 0.0029 K, and 0.037 K against the resolved run (order 1: 0.041 K). But order 1's error partly
    #: cancels BDF2's, so against the converged averaged network (the benchmark's same-physics error) order 2 is
    #: 0.042 / 0.038 K against 0.037 / 0.033 K; order 1 stays the default while the stepper's error dominates
    order = 1

    #: the largest distance [in units of ``threshold``] between two full averagings of the coarse-rule averager
    full_stretch = 128.0
    #: the first distance [in units of ``threshold``] a coarse-rule averager goes before its second full averaging
    full_first = 8.0
    #: the tolerance of the coarse rule's correction (the mean of its global error over an interval between full
    #: averagings), in units of ``extrapolate``. The global measure is the steady response of the slowest mode, an
    #: upper bound of what a bias moves the network within an interval much shorter than its time constant, so 3 is
    #: taken: on the reference damper over the 6000 s test, against the same stepper averaging at every step, 1 took
    #: 7 full averagings (of 23) for 0.0138 K at 10^3 volumes and 6 (of 26) for 0.0058 K at 17; 3 takes 5 for
    #: 0.0148 K and 5 for 0.0062 K (2: 6 for 0.0140 K at 10^3; 4: 5 for 0.0176 K), and the default run against the
    #: resolved one moves from 0.0410 to 0.0417 K
    full_share = 3.0

    def __init__(self, system, ts, threshold, period=None, masses=None, ripple=True, rtol=None, extrapolate=None,
                 coarse=None):
        self.system, self.ts, self.threshold = system, ts, threshold
        self.period, self.masses, self.ripple = period, masses, ripple
        self.rtol = rtol
        self.extrapolate = extrapolate
        self.current = threshold
        # the coarse rule (its rows of ts) whose ratio to the full one is extrapolated between full averagings
        self.coarse_rows = None if coarse is None or not extrapolate else coarse
        self.ts_coarse = None if self.coarse_rows is None else np.asarray(ts)[coarse]
        self.fulls = []  # (T, full averages, coarse averages) of the last two full averagings, oldest first
        self.full_current = threshold * self.full_first
        self.full_evaluations = 0
        self.full_errors = []
        self._full_moving = None
        self.T = None
        self.coefs = None
        self.hist = []  # (T, coefs, path length) of the last averagings, oldest first
        self._moving = None  # the fields that differ between them (:func:`_moving_fields`)
        self._layout = self._coarse_layout = None  # the kept and the coarse averages laid out as vectors (_Layout)
        self._flats = []  # the kept averagings' vectors (None: not laid out)
        self._mv = None  # (their moving parts, where those are non-negative, the moving fields): what _blend_kept needs
        self.evaluations = 0
        self.info = {}
        self.thresholds = []
        self.predicted_errors = []

    def _average(self, T, t=0.0):
        coefs = self.system.coefficients_mean(self.ts, T) if self.ts_coarse is None else self._estimate(t, T)
        return self._with_ripple(T, coefs)

    def _with_ripple(self, T, coefs):
        """``coefs`` with the ripple correction at ``T`` when it is on (:func:`ripple_correction`)."""
        if self.ripple and self.period is not None:
            M = self.system.M0 if self.masses is None else self.masses
            dQ, dgas, self.info = ripple_correction(self.system, self.period, self.ts, T, M, coefs)
            coefs.dQ, coefs.dgas = dQ, dgas
        return coefs

    def _full_place(self, T):
        """``(weights, off, moved)`` of ``T`` on the secant of the last two full averagings (one: held)."""
        Tf = self.fulls[-1][0]
        dT = T - Tf
        moved = float(np.max(np.abs(dT))) if len(dT) else 0.0
        if len(self.fulls) < 2:
            return [1.0], moved, moved
        d = Tf - self.fulls[-2][0]
        dd = _dot(d)
        s = _dot(dT, d) / dd if dd > 0 else 0.0
        off = float(np.max(np.abs(dT - s * d))) if len(dT) else 0.0
        return [-s, 1.0 + s], off, moved

    def _corrected(self, coarse, ws):
        """The coarse rule's averages ``coarse`` corrected by the full rule: each averaged array times the ratio of the
        full to the coarse rule at the kept full averagings, interpolated or extrapolated with their weights ``ws``
        (:meth:`_full_place`). Where the coarse average is near zero or the ratio far from 1 (a net flow that
        cancels over the period), their difference is carried instead of the ratio."""
        fulls = self.fulls[-len(ws):]
        if self._coarse_layout is None:
            self._coarse_layout = _Layout(coarse)
        lay = self._coarse_layout
        fc = lay.flat(coarse)
        if self._full_moving is None:  # per pair of full averagings: the fields that move and their corrections, flat
            flats = [fc] + [lay.flat(c) for f in fulls for c in f[1:]]
            self._flat_ok = all(f is not None for f in flats)
            if not self._flat_ok:
                return self._corrected_fields(coarse, ws, fulls)
            idx, fields = lay.part(lay.moving(flats))
            self._full_moving = [f[0] for f in fields[0]]
            self._slices = (idx, fields)
            self._nonneg = lay.nonneg[idx]
            starts = np.array([a for _, a, _, _ in fields[0]], dtype=np.intp)
            sizes = np.array([b - a for _, a, b, _ in fields[0]], dtype=np.intp)
            R, D = [], []
            for _, full, crs in fulls:
                a, b = lay.flat(full)[idx], lay.flat(crs)[idx]
                scale = np.repeat(np.maximum.reduceat(np.abs(b), starts), sizes) if len(idx) else b
                big = np.abs(b) > 1e-3 * scale
                r = np.where(big, a / np.where(big, b, 1.0), 1.0)
                ok = big & (r > 0.5) & (r < 2.0)
                R.append(np.where(ok, r, 1.0))
                D.append(np.where(ok, 0.0, a - b))
            self._R, self._D = np.array(R), np.array(D)
        if not self._flat_ok or fc is None:
            return self._corrected_fields(coarse, ws, fulls)
        idx, fields = self._slices
        if not fields[0]:
            return coarse
        w = np.asarray(ws, dtype=float)
        flat = fc[idx] * (w @ self._R) + w @ self._D
        np.maximum(flat, 0.0, out=flat, where=self._nonneg)
        return lay.build(coarse, flat, fields)

    def _corrected_fields(self, coarse, ws, fulls):
        """:meth:`_corrected` field by field: averages not laid out as the first coarse rule's (the same values)."""
        keys = sorted(_moving_fields([coarse] + [c for f in fulls for c in f[1:]]))
        f0 = _fields(coarse)
        sizes = [np.size(f0[k]) for k in keys]
        nonneg = np.repeat([_nonnegative(k) for k in keys], sizes).astype(bool)
        R, D = [], []
        for _, full, crs in fulls:
            ff, fc = _fields(full), _fields(crs)
            a = np.concatenate([np.ravel(ff[k]) for k in keys]) if keys else np.zeros(0)
            b = np.concatenate([np.ravel(fc[k]) for k in keys]) if keys else np.zeros(0)
            scale = np.repeat([float(np.max(np.abs(fc[k]), initial=0.0)) for k in keys], sizes)
            big = np.abs(b) > 1e-3 * scale
            r = np.where(big, a / np.where(big, b, 1.0), 1.0)
            ok = big & (r > 0.5) & (r < 2.0)
            R.append(np.where(ok, r, 1.0))
            D.append(np.where(ok, 0.0, a - b))
        if not keys:
            return coarse
        w = np.asarray(ws, dtype=float)
        flat = np.concatenate([np.ravel(f0[k]) for k in keys]) * (w @ np.array(R)) + w @ np.array(D)
        np.maximum(flat, 0.0, out=flat, where=nonneg)
        ends = np.cumsum(sizes).tolist()
        return _with_fields(coarse, {k: flat[e - n:e].reshape(np.shape(f0[k])) for k, n, e in zip(keys, sizes, ends)},
                            clip=False)

    def _estimate(self, t, T):
        """The averages at ``T`` by the coarse rule (``coarse``) corrected by the full rule's ratio to it, or a full
        averaging where that correction is no longer trusted (see the class text)."""
        sysm = self.system
        if self.fulls:
            ws, off, moved = self._full_place(T)
            if moved <= self.full_current and off <= self.full_current:
                return self._corrected(sysm.coefficients_mean(self.ts_coarse, T), ws)
        full, coarse = sysm.coefficients_mean(self.ts, T, subset=self.coarse_rows)  # both rules from one sampling
        if self.fulls:  # the corrected coarse rule's error here sets how far it is trusted next
            err = self._rate_error(t, T, full, self._corrected(coarse, ws), measure="global")
            self.full_errors.append(err)
            p = len(ws) - 1  # held ratio: first order in the distance; extrapolated: second
            # the bias that persists is the interval's mean error, 1/(p + 2) of its end value for an error ~ d^(p+1)
            tol = (p + 2) * self.full_share * self.extrapolate
            grow = (tol / err) ** (1.0 / (p + 1)) if err > 0 else self.max_grow
            self.full_current = float(np.clip(moved * min(grow, self.max_grow), self.threshold,
                                              self.threshold * self.full_stretch))
        self.fulls.append((np.array(T, dtype=float), full, coarse))
        del self.fulls[:-2]
        self._full_moving = None
        self.full_evaluations += 1
        return full

    def _keep(self, T, coefs):
        T = np.array(T, dtype=float)
        tau = self.hist[-1][2] + float(np.sqrt(_dot(T - self.hist[-1][0]))) if self.hist else 0.0
        self.hist.append((T, coefs, tau))
        del self.hist[:-(self.order + 1)]
        self.coefs, self.T = coefs, T
        self._moving = self._mv = None
        if not self.extrapolate:
            return
        if self._layout is None:
            self._layout = _Layout(coefs)
        self._flats.append(self._layout.flat(coefs))
        del self._flats[:-(self.order + 1)]
        if len(self.hist) < 2:
            return
        if len(self._flats) == len(self.hist) and all(f is not None for f in self._flats):
            idx, fields = self._layout.part(self._layout.moving(self._flats))
            self._moving = {k for k, _, _, _ in fields[0]}
            self._mv = ([f[idx] for f in self._flats], self._layout.nonneg[idx], fields)
        else:
            self._moving = _moving_fields([h[1] for h in self.hist])

    def _blend_kept(self, ws):
        """:func:`_blend` of the kept averagings with the weights ``ws``, on their vectors (the same values)."""
        if self._mv is None:
            return _blend([h[1] for h in self.hist], ws, self._moving)
        last = self.hist[-1][1]
        if ws[-1] == 1.0 and not any(ws[:-1]):
            return last
        X, nonneg, fields = self._mv
        z = ws[-1] * X[-1]
        for w, x in zip(ws[:-1], X[:-1]):
            z = z + w * x
        np.maximum(z, 0.0, out=z, where=nonneg)
        return self._layout.build(last, z, fields)

    def seed(self, T, coefs, coarse=None):
        """Start from averages already computed at ``T`` (as if this averager had computed them), and the coarse
        rule's there (computed here if not given)."""
        self._with_ripple(T, coefs)
        coefs.samples = None
        if self.ts_coarse is not None:
            if coarse is None:
                coarse = self.system.coefficients_mean(self.ts_coarse, T)
            self.fulls = [(np.array(T, dtype=float), coefs, coarse)]
            self.full_evaluations += 1
        self._keep(T, coefs)
        self.evaluations += 1

    #: how the error of predicted averages is measured (:meth:`_rate_error`): "global" adds the response of the
    #: network's slowest mode (a uniform shift, against the conductance to its boundaries) to the local one
    error_measure = "local"

    def _rate_error(self, t, T, coefs, pred, measure=None) -> float:
        """The temperature error [K] of the predicted averages ``pred`` against the averaged ``coefs`` at ``T``.

        Two responses to the missing energy rates ``dR`` are estimated and the larger is taken:

        * local: each volume's rate error over its conductance to the rest, ``max_i |dR_i| / |J_ii|`` (the
          quasi-steady response of one volume with its neighbours held);
        * global (``error_measure``): the shift of the whole network, ``|sum_i dR_i| / G_b``, ``G_b`` its
          conductance to the boundaries (``-sum_i dR_i/dT`` for a uniform ``dT``). A bias of the same sign in many
          volumes (a source power, a loss to the room) moves the slowest mode, and its steady response is this
          shift: on the reference damper a rate bias of 0.06 W moved it 0.03 K where the local measure saw 5e-5 K
          (the linear response ``J^-1 dR`` gave 0.031 K).
        """
        sysm = self.system
        Tx = sysm.extended(t, T)
        glob = (measure or self.error_measure) == "global"
        dR = None if glob else self._rate_difference(coefs, pred, Tx)
        if dR is None:
            R = sysm.energy_rate(coefs, Tx)[0]
            dR = R - sysm.energy_rate(pred, Tx)[0]
        if not len(dR):
            return 0.0
        G = sysm.jacobian_diagonal_sum(coefs, Tx)  # |J_ii| alone (at 10^5 volumes 1/20 of the whole Jacobian)
        err = float(np.max(np.abs(dR) / np.maximum(G, 1e-300)))
        if glob:
            step = 0.01  # K: the exchange rates are linear in the temperatures up to radiation's T^4 (1e-4 relative here)
            Gb = -float(np.sum(sysm.energy_rate(coefs, sysm.extended(t, T + step))[0] - R)) / step
            if Gb > 0:
                err = max(err, abs(float(np.sum(dR))) / Gb)
        return err

    def _rate_difference(self, coefs, pred, Tx):
        """``R(coefs) - R(pred)`` at ``Tx`` by one evaluation, of the difference of the averages (the rates are
        linear in them: :meth:`_Layout.linear_part`), or None where that does not apply (then two evaluations)."""
        lay = self._layout
        fa = lay.flat(coefs) if lay is not None else None
        fb = lay.flat(pred) if fa is not None else None
        if fb is None:
            return None
        got = lay.linear_part(lay.moving([fb, fa]))
        if got is None:
            return None
        idx, plan = got
        return self.system.energy_rate(lay.build(coefs, fa[idx] - fb[idx], plan), Tx)[0]

    def _place(self, T):
        """``(weights, off, s)``: the extrapolation's weights of the kept averagings at ``T``, how far ``T`` lies off
        the last secant's line [K, max norm], and where its projection falls on it (0 at the last averaging, -1 at
        the one before)."""
        dT = T - self.T
        if len(self.hist) < 2:
            return None, float(np.max(np.abs(dT))) if len(dT) else 0.0, 0.0
        d = self.T - self.hist[-2][0]
        dd = _dot(d)
        s = _dot(dT, d) / dd if dd > 0 else 0.0
        off = float(np.max(np.abs(dT - s * d))) if len(dT) else 0.0
        taus = [h[2] for h in self.hist]
        tq = taus[-1] + s * (taus[-1] - taus[-2])
        ws = []
        for i, ti in enumerate(taus):
            w = 1.0
            for j, tj in enumerate(taus):
                if j != i:
                    w *= (tq - tj) / (ti - tj) if ti != tj else 0.0
            ws.append(w)
        return ws, off, s

    def __call__(self, t, T):
        moved = None if self.T is None else float(np.max(np.abs(T - self.T)))
        ws, off = (None, 0.0)
        if self.extrapolate and moved is not None:
            ws, off, _ = self._place(T)
        # extrapolating: trusted up to the measured threshold along the path, up to the held one off its line
        if moved is None or self.threshold <= 0 or moved > self.current or off > self.threshold:
            pred = self._blend_kept(ws) if ws is not None else None
            p = len(self.hist) - 1  # the prediction's order
            coefs = self._average(T, t)
            if self.extrapolate and moved and self.threshold > 0:
                if pred is not None:
                    err = self._rate_error(t, T, coefs, pred)
                    self.predicted_errors.append(err)
                    grow = (self.extrapolate / err) ** (1.0 / (p + 1)) if err > 0 else self.max_grow
                    self.current = float(np.clip(moved * min(grow, self.max_grow), self.threshold,
                                                 self.threshold * self.max_stretch))
                else:
                    self.current = self.threshold
                self.thresholds.append(self.current)
            elif self.rtol is not None and self.coefs is not None and moved and self.threshold > 0:
                rel = coefficient_change(self.system, coefs, self.coefs)
                per_K = rel / moved
                self.current = float(np.clip(self.rtol / per_K if per_K > 0 else self.threshold,
                                             self.threshold / 100.0, self.threshold))
                self.thresholds.append(self.current)
            self._keep(T, coefs)
            self.evaluations += 1
            return coefs
        if ws is not None:
            return self._blend_kept(ws)
        return self.coefs


def _dot(x, y=None) -> float:
    """``x · y`` (``x · x`` without ``y``) by numpy's own loop, not BLAS: a threaded BLAS ``ddot`` of 10^5 numbers
    costs ~4 ms on a loaded two-core machine (its threads wake and spin) against 0.05 ms here."""
    return float(np.einsum("i,i->", x, x if y is None else y))


def coarse_rule(samples: int, coarse_samples: int | None):
    """The coarse rule nested in a full rule of ``samples`` points: every stride-th of its samples (a rectangle rule
    of ``coarse_samples`` points), as a slice of the full rule's rows; None when ``coarse_samples`` is None or does
    not divide ``samples`` at least 4 times (:class:`_Averager`'s ``coarse``)."""
    if coarse_samples is None:
        return None
    if int(coarse_samples) != coarse_samples or coarse_samples < 8:
        raise SolverError(f"periodic: coarse_samples={coarse_samples!r}, allowed: integer >= 8 (or None)")
    stride = int(samples) // int(coarse_samples)
    return slice(stride // 2, None, stride) if stride >= 4 and stride * int(coarse_samples) == int(samples) else None


def solve_periodic_averaged(
    system,
    period: float,
    t_span,
    T0,
    t_eval=None,
    *,
    samples: int = 1024,
    dt: float | None = None,
    max_dT: float = 2.0,
    error_tol_K: float | None = None,
    dt_max: float | None = None,
    reaverage_dT: float = 0.25,
    reaverage_rtol: float | None = None,
    extrapolate: float | None = EXTRAPOLATE_TOL,
    coarse_samples: int | None = COARSE_SAMPLES,
    newton_tol: float = 1e-6,
    method: str = "bdf2",
    ripple: bool = False,
    mean_start: bool = False,
    save_heat_rates: bool = True,
    progress=None,
):
    """Integrate the period-averaged network over ``t_span`` with large implicit steps.

    ``dt`` is the first step (default: one period); the step then adapts so
    that no period-mean temperature changes by more than ``max_dT`` [K] per
    step, up to ``dt_max`` (default: a tenth of the span); with
    ``error_tol_K`` [K] the step is also bounded by BDF2's local-error
    estimate (:func:`~fvthermal.solvers.solve_implicit`).

    ``T0`` is the resolved state at ``t_start``. With ``mean_start`` the
    averaged network starts from the period mean that this state belongs to,
    ``T0`` plus :func:`initial_mean_offset` (the ripple of a load that varies
    within the period, e.g. strokes of different amplitudes; on the reference
    damper it halves the averaging error against the resolved run, 0.055 ->
    0.024 K over the test); the returned temperatures at ``t_start`` are then
    that period mean. Off by default until the configuration schema carries it
    (``solver.mean_start``).

    The averages are recomputed when a temperature has moved by more than
    ``reaverage_dT`` [K] since the last average. With ``reaverage_rtol`` (e.g.
    1e-3) that threshold is measured instead: after each re-averaging the
    relative change of the averaged coefficients per kelvin moved sets the
    next threshold so that they move by about ``reaverage_rtol``
    (``reaverage_dT`` is then the largest threshold allowed).

    With ``extrapolate`` [K] (default :data:`EXTRAPOLATE_TOL`; None: held averages) the averages between two
    averagings are extrapolated along the secant of the last two, and the threshold is set by that
    extrapolation's measured error, as a temperature (:class:`_Averager`): from ``reaverage_dT`` up to 32 times
    it. On the reference damper this takes 25 averagings over the 6000 s test instead of 48-52, every probe within
    0.041 K of the resolved run (0.037 K held). ``reaverage_rtol`` (the measured threshold of held averages) turns it
    off.

    With ``coarse_samples`` (default :data:`COARSE_SAMPLES`; it must divide ``samples`` at least 4 times, else
    ignored; None: every averaging by the full rule) the extrapolating averages come mostly from a coarse rule
    of that many of the samples. The rule is corrected by the full rule's ratio to it, which is refreshed by a full
    averaging when its measured error asks (:class:`_Averager`, docs/model.md §8). On the reference damper:
    26 averagings at 17 volumes, 6 of them full (24 and 6 at 10^3). ``stats.extra["full_averagings"]`` counts the
    full ones.
    ``newton_tol`` [K] ends each step's modified Newton iteration (1e-6 K: four orders below the step's error
    tolerance; the ledger closes to the residual it leaves, ~1e-9 of the energy moved).
    """
    system = _as_system(system)
    t0, t1 = map(float, t_span)
    ts = period_samples(period, samples)
    T = _initial(system, T0)
    wall0 = time.perf_counter()
    if reaverage_rtol is not None and not (np.isfinite(reaverage_rtol) and reaverage_rtol > 0):
        raise SolverError(f"periodic: reaverage_rtol={reaverage_rtol!r}, allowed: finite > 0 (or None)")
    if extrapolate is not None and not (np.isfinite(extrapolate) and extrapolate > 0):
        raise SolverError(f"periodic: extrapolate={extrapolate!r}, allowed: finite > 0 (or None)")
    if reaverage_rtol is not None:  # the measured threshold of held averages, as asked
        extrapolate = None
    coarse = coarse_rule(len(ts), coarse_samples) if extrapolate is not None else None

    def first_averaging(T):  # with the flows the mean masses are integrated from, and the coarse rule's averages
        got = system.coefficients_mean(ts, T, want_mdot=True, subset=coarse)
        return got if coarse is not None else (got, None)

    # the first average also gives the flows the mean masses are integrated from: one evaluation of the signals, not two
    first, first_coarse = first_averaging(T)
    Mbar = mean_masses(system, ts, period, T, mdot_samples=first.samples["mdot"])
    if mean_start:
        off = initial_mean_offset(system, period, samples, T, t0, M=Mbar, coefs_mean=first)
        if np.any(off):  # the averages at the start the run takes (a fast gas's offset can exceed the threshold)
            T = T + off
            first, first_coarse = first_averaging(T)
            Mbar = mean_masses(system, ts, period, T, mdot_samples=first.samples["mdot"])
    avg = _Averager(system, ts, reaverage_dT, period, Mbar, ripple, rtol=reaverage_rtol, extrapolate=extrapolate,
                    coarse=coarse)
    avg.seed(T, first, first_coarse)
    sol = solve_implicit(
        system, (t0, t1), T, dt or period, t_eval, method=method, coefficients="lagged", max_dT=max_dT,
        error_tol_K=error_tol_K, dt_max=dt_max or (t1 - t0) / 10, save_heat_rates=save_heat_rates, progress=progress,
        name="periodic-averaged", source=PeriodAveragedSource(system, avg, Mbar), newton_tol=newton_tol,
    )
    sol.stats.wall_s = time.perf_counter() - wall0
    sol.stats.extra.update({"period_s": period, "samples": samples, "averagings": avg.evaluations,
                            "full_averagings": avg.full_evaluations if coarse is not None else avg.evaluations,
                            "ripple_correction": ripple,
                            "fast_volumes": avg.info.get("fast", [])})
    if reaverage_rtol is not None or extrapolate is not None:
        sol.stats.extra["reaverage_dT_used_K"] = [float(x) for x in avg.thresholds]
    sol.meta["period_mean"] = True
    return sol


def solve_periodic_steady(system, period: float, T_guess, *, samples: int = 1024, tol: float = 1e-7, max_iter: int = 100,
                          ripple: bool = False):
    """The periodic steady state of the averaged network: ``mean over a period of dE/dt = 0``.

    Returns ``(T, info)``; T are the period-mean stabilisation temperatures [K].
    """
    system = _as_system(system)
    ts = period_samples(period, samples)
    wall0 = time.perf_counter()
    T_g = _initial(system, T_guess)
    avg = _Averager(system, ts, 0.0, period, mean_masses(system, ts, period, T_g), ripple)
    T, info = solve_steady(system, T_g, tol=tol, max_iter=max_iter, source=PeriodAveragedSource(system, avg))
    info["averagings"] = avg.evaluations
    info["wall_s"] = time.perf_counter() - wall0
    return T, info


def averaging_error_estimate(system, period: float, T_mean, *, t_start: float = 0.0, periods: int = 2,
                             dt: float = 0.01, samples: int = 1024) -> dict:
    """Estimate the error of period-mean temperatures ``T_mean`` against the resolved solution.

    Resolves ``periods`` periods from ``T_mean`` (phase ``t_start``, masses
    ``M0``) with backward Euler at ``dt`` and takes the mean energy rate of
    the last period, ``dE_res``. The averaged network predicts ``R(T_mean)``;
    their difference is the rate the averaging misses, and its steady
    response ``dT = -J^{-1} (dE_res - R)`` (J the averaged Jacobian) is the
    estimate. Returns ``{"dT_K": array, "max_abs_K": float, "max_volume": name, "ripple_K": array,
    "resolved_mean_K": array}``, ``max_volume`` being the volume of the largest ``|dT|`` and the ripple
    each volume's peak-to-peak swing in the last period.
    """
    system = _as_system(system)
    T_mean = np.asarray(T_mean, dtype=float)
    nper = int(periods)
    if nper < 1:
        raise SolverError(f"averaging_error_estimate: periods={periods!r}, allowed: >= 1")
    t_end = t_start + nper * period
    n_out = max(64, int(round(period / dt)))
    t_eval = np.linspace(t_end - period, t_end, n_out + 1)
    res = solve_implicit(system, (t_start, t_end), T_mean, dt, t_eval, method="backward_euler",
                         save_heat_rates=False, name="resolved-check")
    E_a = system.energy(res.M[0], res.T[0])
    E_b = system.energy(res.M[-1], res.T[-1])
    dE_res = (E_b - E_a) / period
    ts = period_samples(period, samples, t_start)
    # evaluate the averaged network at the resolved period mean (not at the start state, whose phase ripple would leak in)
    T_bar = np.trapezoid(res.T, res.t, axis=0) / period
    coefs = system.coefficients_mean(ts, T_bar)
    bT = system.boundary_T(t_start)
    Tx = np.concatenate([T_bar, bT]) if system.nb else T_bar
    R, _ = system.energy_rate(coefs, Tx)
    J = system.jacobian(coefs, Tx)
    lin = LinearSolver()
    lin.factor(J.tocsc())
    dT = -lin.solve(dE_res - R)
    imax = int(np.argmax(np.abs(dT)))
    return {
        "dT_K": dT,
        "max_abs_K": float(np.abs(dT[imax])),
        "max_volume": system.names[imax],
        "ripple_K": res.T.max(axis=0) - res.T.min(axis=0),
        "resolved_mean_K": res.T.mean(axis=0),
    }
