"""Windowed averaging for any known signal (docs/model.md §8).

A recorded or generated displacement (a road drive, a measured test) is known
in advance, so the network's fast coefficients can be averaged over *windows*
of time instead of over one period: the time axis from ``t_start`` is cut
into windows of length ``W`` and every coefficient product (h·A, the gross
stream flows mdot+ and mdot-, F·ẋ, the gas's dV/dt / V) is replaced by its
mean over ``samples_per_window`` midpoint samples of its window, at the
current temperatures. The model so obtained has piecewise-constant
coefficients in time; it is integrated with large implicit steps (BDF2 of
:func:`fvthermal.solvers.solve_implicit`), each step using the exact time
mean of those piecewise-constant coefficients over the step (windows weighted
by their overlap with it), so a step may span many windows or part of one.
On a periodic signal with ``W`` equal to the period every window has the same
mean and the method *is* the period averaging of :mod:`fvthermal.periodic`.

This is first-order averaging, as for periodic signals (Sanders, Verhulst &
Murdock, *Averaging Methods in Nonlinear Dynamical Systems*, 2007, ch. 2): it
is accurate when the temperatures move little within a window, i.e. for
volumes whose time constant is long against ``W``; the fast ones (oil
chambers, gas) ripple within a window and their ripple's correlation with the
coefficients is the error, which :func:`windowed_error_estimate` measures
against a resolved run, the same way :func:`fvthermal.periodic.averaging_error_estimate`
does for a period.

Masses. The liquid masses of the averaged model are window means: the state
at time ``tau`` holds the mean mass over the sliding window ``[tau - W, tau)``
(over the first window for ``tau < t_start + W``). Each step moves the
difference of these means through the streams (with the averaged gross flows
kept), so mass and energy are conserved to round-off and, if the streams carry
``transferred`` (the antiderivative of their flow), the masses are exact
window means of the known volumes. Without it the flows are integrated from
the samples (midpoint rule), once per window.

Cost: one vectorised evaluation of the network's signal groups at the samples
of each window a step touches; split groups (``SignalGroup.time_part``) have
their time-only part cached per window.
"""

from __future__ import annotations

import time

import numpy as np

from .coefficient_sources import LaggedSource, WindowAveragedSource
from .compiled import CompiledNetwork
from .errors import SolverError
from .solvers import LinearSolver, _as_system, _initial, solve_implicit

__all__ = ["solve_windowed_averaged", "windowed_error_estimate", "WindowAverager"]


def _check_window(window_s, samples_per_window):
    if not (isinstance(window_s, (int, float, np.floating, np.integer)) and np.isfinite(window_s) and window_s > 0):
        raise SolverError(f"windowed: window_s={window_s!r} s, allowed: finite > 0")
    if int(samples_per_window) != samples_per_window or samples_per_window < 2:
        raise SolverError(f"windowed: samples_per_window={samples_per_window!r}, allowed: integer >= 2")


class WindowAverager:
    """Window means of a network's coefficients and of its transferred masses.

    ``window_samples(j)`` are the midpoint sample times of window ``j``
    (``[t_start + j W, t_start + (j + 1) W)``). ``interval(t, tn, T)`` is the
    exact time mean over ``(t, tn]`` of the window-mean coefficients at
    temperatures ``T``; ``mass_transfer(tau, T)`` the mean over the sliding
    window ending at ``tau`` of the net mass moved by each stream since
    ``t_start``.
    """

    def __init__(self, system: CompiledNetwork, t_start: float, window_s: float, samples_per_window: int,
                 reaverage_dT: float = 0.0, max_cached: int = 64):
        _check_window(window_s, samples_per_window)
        self.reaverage_dT = float(reaverage_dT)
        self._cache = {}  # window -> (T, Coefs): a window's own mean, reused while T moved less than reaverage_dT
        self._max_cached = int(max_cached)
        self.system = system
        self.t0 = float(t_start)
        self.W = float(window_s)
        self.S = int(samples_per_window)
        self.evaluations = 0  # coefficient averagings (one per step)
        self.windows_evaluated = 0  # windows x samples evaluated, in windows
        self._m_start = {0: np.zeros(len(system.a["advection"]))}  # without transferred: m at window starts
        self._m_samples = {}  # window -> m at its samples (n_adv columns)
        self._exact = system.has_transferred and bool(system.adv_transferred.all())
        self._m_origin = None

    # ---- windows
    def window_samples(self, j: int) -> np.ndarray:
        return self.t0 + (j + (np.arange(self.S) + 0.5) / self.S) * self.W

    def _index(self, t: float) -> float:
        return (t - self.t0) / self.W

    def _windows(self, ta: float, tb: float):
        """Windows overlapping (ta, tb] with their overlap lengths."""
        ja = int(np.floor(self._index(ta) + 1e-9))
        jb = max(ja + 1, int(np.ceil(self._index(tb) - 1e-9)))
        js = np.arange(ja, jb)
        lo = np.maximum(self.t0 + js * self.W, ta)
        hi = np.minimum(self.t0 + (js + 1) * self.W, tb)
        return js, np.maximum(hi - lo, 0.0)

    # ---- coefficients
    def interval(self, ta: float, tb: float, T) -> "object":
        js, ov = self._windows(ta, tb)
        keep = ov > 0
        if not keep.any():  # a zero-length interval: the window of ta
            js, ov = js[:1], np.ones(1)
        else:
            js, ov = js[keep], ov[keep]
        if self.reaverage_dT > 0:
            return self._interval_cached(js, ov, np.asarray(T, float))
        ts = np.concatenate([self.window_samples(int(j)) for j in js])
        w = np.repeat(ov / ov.sum() / self.S, self.S)
        want = not self._exact and len(self.system.a["advection"]) > 0
        coefs = self.system.coefficients_mean(ts, T, want_mdot=want, weights=w)
        if want:
            md = coefs.samples["mdot"]
            for i, j in enumerate(js):
                self._store_window_flow(int(j), md[i * self.S:(i + 1) * self.S])
        self.evaluations += 1
        self.windows_evaluated += len(js)
        return coefs

    def _interval_cached(self, js, ov, T):
        """Overlap-weighted combination of per-window means, each reused while T moved < reaverage_dT."""
        want = not self._exact and len(self.system.a["advection"]) > 0
        parts = []
        for j in js:
            j = int(j)
            hit = self._cache.get(j)
            if hit is None or float(np.max(np.abs(T - hit[0]))) > self.reaverage_dT:
                c = self.system.coefficients_mean(self.window_samples(j), T, want_mdot=want)
                if want:
                    self._store_window_flow(j, c.samples["mdot"])
                hit = (T.copy(), c)
                self._cache.pop(j, None)
                while len(self._cache) >= self._max_cached:
                    self._cache.pop(next(iter(self._cache)))
                self._cache[j] = hit
                self.windows_evaluated += 1
            parts.append(hit[1])
        self.evaluations += 1
        w = ov / ov.sum()
        return parts[0] if len(parts) == 1 else _combine(parts, w)

    def _store_window_flow(self, j: int, mdot_samples: np.ndarray):
        """Integrate a window's sampled flows (midpoint rule) once: m at its samples and at the next window's start."""
        if j in self._m_samples or j < 0:
            return
        if j not in self._m_start:
            return  # an earlier window is missing: filled in order by _ensure
        d = self.W / self.S
        cum = np.cumsum(mdot_samples, axis=0) * d
        self._m_samples[j] = self._m_start[j] + cum - 0.5 * d * mdot_samples
        self._m_start[j + 1] = self._m_start[j] + cum[-1]

    def _ensure(self, j: int, T):
        """Make the sampled m of windows up to j available (evaluating missing windows' flows, in order)."""
        k = j
        while k >= 0 and k not in self._m_samples:
            k -= 1
        for i in range(k + 1, j + 1):
            ts = self.window_samples(i)
            md = self.system._coef["advection"][0].many(ts, T, {"_time": self.system.time_cache})
            self._store_window_flow(i, np.asarray(md, float))

    def _m_at_samples(self, j: int, T) -> np.ndarray:
        if self._exact:
            if self._m_origin is None:
                self._m_origin = self.system.transferred(self.t0, T)
            return self.system.transferred_many(self.window_samples(j), T) - self._m_origin
        self._ensure(j, T)
        return self._m_samples[j]

    def mass_transfer(self, tau: float, T) -> np.ndarray:
        """Mean of the net transferred mass over the sliding window ``[tau - W, tau)`` (first window before t0 + W)."""
        if len(self.system.a["advection"]) == 0:
            return np.zeros(0)
        hi = max(tau, self.t0 + self.W)
        lo = hi - self.W
        js, ov = self._windows(lo, hi)
        vals = []
        for j in js[ov > 0]:
            ts = self.window_samples(int(j))
            sel = (ts >= lo - 1e-12 * self.W) & (ts < hi - 1e-12 * self.W)
            if sel.any():
                vals.append(self._m_at_samples(int(j), T)[sel])
        return np.concatenate(vals).mean(axis=0)


def _combine(parts, w):
    """Weighted sum of averaged coefficient sets (the same network): the mean over the union of their samples."""
    from .compiled import Coefs

    first = parts[0]
    ex = {}
    for k, vals in first.exchange.items():
        if k == "advection":
            mp = sum(wi * c.exchange[k][0] for c, wi in zip(parts, w))
            mn = sum(wi * c.exchange[k][1] for c, wi in zip(parts, w))
            ex[k] = (mp, mn) + tuple(vals[2:])
        else:
            ex[k] = (sum(wi * c.exchange[k][0] for c, wi in zip(parts, w)),) + tuple(vals[1:])
    src = sum(wi * c.source for c, wi in zip(parts, w))
    gas = first.gas[:3] + (sum(wi * c.gas[3] for c, wi in zip(parts, w)),)
    mdot = sum(wi * c.mdot for c, wi in zip(parts, w))
    return Coefs(ex, src, gas, mdot, averaged=True)


def solve_windowed_averaged(
    system,
    t_span,
    T0,
    t_eval=None,
    *,
    window_s: float,
    samples_per_window: int = 256,
    dt: float | None = None,
    max_dT: float = 10.0,
    dt_max: float | None = None,
    method: str = "bdf2",
    reaverage_dT: float = 0.25,
    mean_start: bool = False,
    save_heat_rates: bool = True,
    progress=None,
):
    """Integrate the window-averaged network over ``t_span`` with large implicit steps.

    Parameters
    ----------
    system : Network or CompiledNetwork
        Its signal groups should be ``vectorized_time`` (one call per window);
        scalar-time groups and callables work, one call per sample.
    t_span : (t_start, t_end)
        Windows are counted from ``t_start``; the last one may be cut by ``t_end``.
    T0 : float or array
        Initial temperatures [K].
    window_s : float
        Window length [s]: long against the signal's fast content (strokes),
        short against the thermal time constants that matter (tens of seconds
        for a damper's oil). A periodic signal's period makes this the period average.
    samples_per_window : int
        Midpoint samples per window (a 1-ms recorded signal: window / 1 ms).
    dt, max_dT, dt_max, method
        First step (default: one window), the largest change of a window-mean
        temperature per step [K] (default 10 K: the window already bounds the step,
        and the window means of fast volumes such as a gas jump by several kelvin
        from one window to the next, which smaller steps would not resolve any
        better; on the damper with a recorded signal 2 K took 2.5x the steps for
        the same probe accuracy), the largest step (default: one window, so that
        the slow content of a non-periodic signal is followed window by window;
        a periodic signal with ``W`` = period may take longer steps),
        ``"bdf2"`` or ``"backward_euler"`` (see :func:`~fvthermal.solvers.solve_implicit`).
    reaverage_dT : float
        A window's mean is kept and reused by later steps in the same window
        while no temperature has moved more than this [K] since it was taken
        (as the periodic solver's ``reaverage_dT``); 0 re-averages at every step.
    mean_start : bool
        Start from the window mean that ``T0`` belongs to: ``T0`` plus
        :func:`fvthermal.periodic.initial_mean_offset` over the first window
        (as the periodic solver; the first window taken as one period). Off by default, as there.

    Returns
    -------
    Solution
        Window-mean temperatures and masses at ``t_eval``; the ledger closes
        to the Newton tolerance. ``stats.extra`` has ``window_s``,
        ``samples_per_window``, ``averagings`` and ``windows_evaluated``.

    Examples
    --------
    >>> import numpy as np, fvthermal as fv
    >>> from fvthermal.windowed import solve_windowed_averaged
    >>> net = fv.Network("pulsed heater")
    >>> sig = fv.SignalGroup("pulses", lambda t, T: (np.sin(2 * np.pi * 3.0 * np.asarray(t)) ** 2 * 20.0)[..., None], 1,
    ...                      vectorized_time=True)
    >>> _ = net.extend([fv.Solid("body", C=2000.0), fv.Boundary("amb", T=300.0),
    ...                 fv.Conduction("k", "body", "amb", G=1.0), fv.Source("q", "body", Q=sig[0])])
    >>> sol = solve_windowed_averaged(net, (0.0, 600.0), 300.0, window_s=1.0, samples_per_window=64)
    >>> round(float(sol["body"][-1]) - 300.0, 1)  # mean power 10 W: 10 (1 - exp(-600/2000)) K
    2.6
    >>> abs(sol.ledger.residual) < 1e-9
    True
    """
    system = _as_system(system)
    _check_window(window_s, samples_per_window)
    t0, t1 = map(float, t_span)
    if not t1 > t0:
        raise SolverError(f"windowed: t_span={t_span!r}, allowed: t_end > t_start")
    T = _initial(system, T0)
    wall0 = time.perf_counter()
    avg = WindowAverager(system, t0, window_s, samples_per_window, reaverage_dT=reaverage_dT)
    M_start = None
    transfer = None
    if len(system.a["advection"]) and system.liquid.any():
        m0 = avg.mass_transfer(t0, T)
        M_start = system.M0 + system.Dm @ m0
        if np.any(M_start[system.liquid] <= 0):
            i = int(np.flatnonzero(system.liquid & (M_start <= 0))[0])
            raise SolverError(f"windowed: liquid {system.names[i]!r} empties within the first window")
        transfer = avg.mass_transfer
    if mean_start:
        from .periodic import initial_mean_offset

        W = float(window_s)
        T = T + initial_mean_offset(system, W, samples_per_window, T, t0, M=M_start,
                                    coefs_mean=avg.interval(t0, t0 + W, T))
    sol = solve_implicit(
        system, (t0, t1), T, dt or float(window_s), t_eval, method=method, coefficients="lagged", max_dT=max_dT,
        dt_max=dt_max or float(window_s), save_heat_rates=save_heat_rates, progress=progress,
        name="windowed-averaged", source=WindowAveragedSource(system, avg.interval, transfer, M_start),
    )
    sol.stats.wall_s = time.perf_counter() - wall0
    sol.stats.extra.update({"window_s": float(window_s), "samples_per_window": int(samples_per_window),
                            "averagings": avg.evaluations, "windows_evaluated": avg.windows_evaluated,
                            "exact_masses": bool(avg._exact)})
    sol.meta["window_mean"] = True
    return sol


def windowed_error_estimate(system, t_start: float, T_mean, *, window_s: float, samples_per_window: int = 256,
                            windows: int = 5, dt: float = 0.01) -> dict:
    """Estimate the error of window-mean temperatures ``T_mean`` (at ``t_start``) against the resolved solution.

    The same estimate as :func:`fvthermal.periodic.averaging_error_estimate`:
    resolves ``windows`` windows from ``T_mean`` (and the liquid masses the
    signal gives at ``t_start``) with backward Euler at ``dt``, drops the
    first window (the ripple builds up in it) and takes the mean energy rate
    over the others; the averaged network predicts ``R``, the time mean of its
    window-mean rates over the same span at the resolved mean temperatures;
    ``dT = -J^{-1} (dE_res - R)`` (J the averaged Jacobian) is the estimate.
    A non-periodic signal does not return to its start, so the rates of the
    fastest volumes (a gas under compression) carry the end points' phase:
    the span of several windows divides that noise. Returns ``{"dT_K", "max_abs_K", "max_volume", "ripple_K", "resolved_mean_K"}``.
    """
    system = _as_system(system)
    _check_window(window_s, samples_per_window)
    if int(windows) != windows or windows < 2:
        raise SolverError(f"windowed_error_estimate: windows={windows!r}, allowed: integer >= 2")
    if not (np.isfinite(dt) and dt > 0):
        raise SolverError(f"windowed_error_estimate: dt={dt!r} s, allowed: finite > 0")
    if system.nb == 0:
        raise SolverError("windowed_error_estimate: the network has no boundary (its averaged Jacobian is singular)")
    from .solvers import solve_implicit as _si

    T_mean = np.asarray(T_mean, dtype=float)
    W = float(window_s)
    t_end = float(t_start) + int(windows) * W
    t_a = float(t_start) + W
    L = t_end - t_a
    n_out = max(64, int(round(L / dt)))
    t_eval = np.linspace(t_a, t_end, n_out + 1)
    avg0 = WindowAverager(system, 0.0, W, samples_per_window)  # windows counted from t = 0, as the solver's
    M_inst = None
    if len(system.a["advection"]) and system.liquid.any():
        # the liquid masses at t_start (the resolved run must start from the volumes' actual state, not M0)
        if avg0._exact:
            m_inst = system.transferred(float(t_start), T_mean) - system.transferred(0.0, T_mean)
        else:
            j = int(np.floor(float(t_start) / W + 1e-9))
            avg0._ensure(j, T_mean)
            d = W / samples_per_window
            ts = avg0.window_samples(j)
            md = system._coef["advection"][0].many(ts, T_mean, {"_time": system.time_cache})
            sel = ts < float(t_start)
            m_inst = avg0._m_start[j] + d * np.asarray(md)[sel].sum(axis=0)
        M_inst = system.M0 + system.Dm @ m_inst
    res = _si(system, (float(t_start), t_end), T_mean, dt, t_eval, method="backward_euler", save_heat_rates=False,
              name="resolved-check", source=LaggedSource(system, M_inst))
    E_a = system.energy(res.M[0], res.T[0])
    E_b = system.energy(res.M[-1], res.T[-1])
    dE_res = (E_b - E_a) / L
    T_bar = np.trapezoid(res.T, res.t, axis=0) / L
    coefs = avg0.interval(t_a, t_end, T_bar)
    if system.has_transferred or len(system.a["advection"]):
        # the resolved span's net flow: the mass change over it (the averaged R must move the same mass)
        dM = (res.M[-1] - res.M[0]) / L
        mdot_net = _net_flow(system, dM)
        if mdot_net is not None:
            coefs = system.with_mdot(coefs, mdot_net, where=np.ones(len(system.a["advection"]), bool))
    bT = system.boundary_T(t_end)
    Tx = np.concatenate([T_bar, bT]) if system.nb else T_bar
    R, _ = system.energy_rate(coefs, Tx)
    J = system.jacobian(coefs, Tx)
    lin = LinearSolver()
    lin.factor(J.tocsc())
    dT = -lin.solve(dE_res - R)
    imax = int(np.argmax(np.abs(dT)))
    return {"dT_K": dT, "max_abs_K": float(abs(dT[imax])), "max_volume": system.names[imax],
            "ripple_K": res.T.max(axis=0) - res.T.min(axis=0), "resolved_mean_K": T_bar}


def _net_flow(system, dM):
    """Stream flows that give the mass rates ``dM`` (least squares over the incidence), or None if none do."""
    Dm = system.Dm.toarray()
    if Dm.shape[1] == 0:
        return None
    x, *_ = np.linalg.lstsq(Dm, dM, rcond=None)
    return x
