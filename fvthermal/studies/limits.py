"""Temperature limits of parts and fluids: margins, first crossings, and the largest safe test wave.

The ``[limits]`` parser and the margins of a run live in :mod:`fvthermal.damper.limits` (re-exported here);
this module holds the studies built on them.

The ``[limits]`` table's format (one named limit per sub-table: ``part``, ``max_K``, ``source``, ``note``) is
described once, in :mod:`fvthermal.damper.limits`.

Temperatures are the solver's: for ``periodic`` and ``periodic-steady`` the
period means, not the peaks within a stroke cycle (the gas swings by tens of
kelvin within a cycle of the reference test; docs/model.md §8 describes the
period averaging); with a resolved solver they are the instantaneous values at the
saved output times.

:func:`limit_report` gives, for a run, each limit's margin [K] (``max_K``
minus the highest temperature over the history; negative when exceeded) and the
time it is first crossed (linear interpolation between the saved outputs;
``None`` if never). :func:`find_limit_scale` bisects the periodic steady state
(``run_model(model, "periodic-steady")``) for the largest scale of the test
wave (amplitude, frequency) or of the damper's force (power) that keeps every
limit, and names the limit that binds.
"""

from __future__ import annotations

import math

from ..damper.limits import Limit, first_crossing, limit_report, parse_limits, resolve_limits
from ..errors import ConfigError, FvthermalError

__all__ = ["Limit", "parse_limits", "resolve_limits", "limit_report", "find_limit_scale", "crossing_runs", "first_crossing",
           "SCALES", "CROSSING_SOLVER"]

#: ``--scale`` choices: the alias of :mod:`fvthermal.studies.params` each one sets.
SCALES = {"amplitude": "test.amplitude_scale", "frequency": "test.frequency_scale", "power": "force.scale"}

#: Solver settings of the transient runs of :func:`crossing_runs`: re-averaging the period every 0.02 K and
#: steps of at most 0.5 K keep the periodic solver's end state within ~0.01 K of the periodic steady state
#: (the defaults, 1 K and 2 K, leave it ~0.05 K off, as large as the bisection tolerance).
CROSSING_SOLVER = {"solver.reaverage_dT_K": 0.02, "solver.max_dT_K": 0.5}


def _steady_margins(cfg, scale_key, s):
    """Margins at the periodic steady state with the wave/force scaled by ``s``; ``None`` when the wave
    does not fit the stroke (a geometry error: the scale is infeasible for the damper itself)."""
    from ..damper.model import build_model
    from ..damper.run import run_model
    from .params import apply_values

    c = apply_values(cfg, {scale_key: s})
    try:
        model = build_model(c)
    except ConfigError as exc:
        if "test.segment" in str(exc) or "stroke" in str(exc):
            return None, str(exc)
        raise
    res = run_model(model, "periodic-steady")
    return limit_report(model, res), None


def find_limit_scale(cfg, scale: str = "amplitude", *, tol_K: float = 0.05, s_min: float = 1e-3, s_max: float = 64.0,
                     max_iter: int = 80) -> dict:
    """The largest scale ``s`` of the test wave (``amplitude``, ``frequency``) or of the force (``power``)
    whose periodic steady state keeps every limit, by bisection.

    ``m(s)`` = the smallest margin over the limits at the steady state of scale ``s`` (it falls as ``s``
    grows). The bracket starts at ``s = 1`` (the configured test) and doubles or halves until
    ``m(lo) >= 0 > m(hi)``; it is then halved until ``m(lo) - m(hi) <= tol_K``: the answer ``lo`` keeps
    every limit, with the binding limit's temperature within ``tol_K`` below its ``max_K``. A scale at
    which the wave leaves the damper's stroke is infeasible too (``binding = "stroke"``).

    Returns ``{scale, scale_kind, key, bracket, binding, binding_T_K, binding_max_K, margin_K, margins_K,
    evaluations, tol_K}``.
    """
    if scale not in SCALES:
        raise ConfigError(f"--scale {scale!r}; allowed: {', '.join(SCALES)}")
    if not (math.isfinite(tol_K) and tol_K > 0):
        raise ConfigError(f"tol_K = {tol_K!r}: allowed > 0")
    limits = parse_limits(cfg)
    if not limits:
        raise ConfigError("no [limits] in the configuration: add e.g. [limits.seal] part = \"rod_guide\", "
                          "max_K = 393.15, source = \"...\" (or --limit NAME=PART:MAX_K)")
    key = SCALES[scale]
    evals = []

    def margin(s):
        rep, why = _steady_margins(cfg, key, s)
        if rep is None:
            evals.append({"scale": s, "binding": "stroke", "margin_K": -math.inf, "note": why})
            return -math.inf, "stroke", rep
        name = min(rep, key=lambda n: rep[n]["margin_K"])
        evals.append({"scale": s, "binding": name, "margin_K": rep[name]["margin_K"]})
        return rep[name]["margin_K"], name, rep

    lo = hi = 1.0
    m_lo = m_hi = None
    m1 = margin(1.0)
    if m1[0] >= 0:
        lo, m_lo = 1.0, m1
        hi = 2.0
        while True:
            m_hi = margin(hi)
            if m_hi[0] < 0:
                break
            lo, m_lo = hi, m_hi
            if hi >= s_max:
                raise FvthermalError(f"limit: every limit holds up to {scale} scale {hi:g} (s_max); nothing binds")
            hi = min(2 * hi, s_max)
    else:
        hi, m_hi = 1.0, m1
        lo = 0.5
        while True:
            m_lo = margin(lo)
            if m_lo[0] >= 0:
                break
            hi, m_hi = lo, m_lo
            if lo <= s_min:
                raise FvthermalError(f"limit: a limit is exceeded even at {scale} scale {lo:g} ({m_lo[1]}, margin "
                                     f"{m_lo[0]:.2f} K): check the limits against the ambient temperature")
            lo = max(lo / 2, s_min)
    for _ in range(max_iter):
        if math.isfinite(m_hi[0]):
            if m_lo[0] - m_hi[0] <= tol_K or (hi - lo) <= 1e-12 * hi:
                break
        elif (hi - lo) <= 1e-4 * hi:  # the stroke binds: a relative tolerance on the scale
            break
        mid = 0.5 * (lo + hi)
        m_mid = margin(mid)
        if m_mid[0] >= 0:
            lo, m_lo = mid, m_mid
        else:
            hi, m_hi = mid, m_mid
    else:
        raise FvthermalError(f"limit: the bisection did not close within {max_iter} steps (bracket [{lo:g}, {hi:g}])")
    rep = m_lo[2]
    binding = m_lo[1] if math.isfinite(m_hi[0]) else "stroke"
    b = rep.get(binding) if binding != "stroke" else None
    return {
        "scale": lo,
        "scale_kind": scale,
        "key": key,
        "bracket": [lo, hi],
        "binding": binding,
        "binding_T_K": b["T_K"] if b else None,
        "binding_max_K": b["max_K"] if b else None,
        "margin_K": m_lo[0],
        "margins_K": {n: r["margin_K"] for n, r in rep.items()},
        "limits": rep,
        "stroke_note": next((e["note"] for e in evals if e["binding"] == "stroke"), None) if binding == "stroke" else None,
        "evaluations": evals,
        "tol_K": tol_K,
    }


def crossing_runs(cfg, found: dict, over_percent=(0.0, 5.0, 10.0, 20.0), duration: float | None = None,
                  output_interval: float | None = None) -> list:
    """Transient runs (``periodic`` solver, :data:`CROSSING_SOLVER`) at the answer of :func:`find_limit_scale`
    and above it: ``scale = found["scale"] * (1 + p/100)`` for each ``p`` in ``over_percent``.

    Each entry: ``{over_percent, scale, duration_s, first_crossed_s: {limit: t or None}, margin_K: {limit: m}}``
    (or ``note`` when the wave does not fit the stroke). At the answer itself (``p = 0``) the steady state is
    within ``tol_K`` below the binding limit; the transient approaches it and may touch the limit by the
    BDF2 steps' overshoot of a few hundredths of a kelvin (``margin_K`` says by how much; it is within the
    tolerance). Above it the binding limit is crossed after ``first_crossed_s`` s. ``duration`` defaults to
    10 times the configured test.
    """
    from ..damper.model import build_model
    from ..damper.run import run_model
    from .params import apply_values

    dur = float(duration if duration is not None else 10.0 * float(cfg.get("test.duration_s")))
    if not (math.isfinite(dur) and dur > 0):
        raise ConfigError(f"crossing duration = {dur!r} s: allowed > 0")
    out = []
    for p in over_percent:
        s = found["scale"] * (1.0 + float(p) / 100.0)
        over = {found["key"]: s, **CROSSING_SOLVER}
        if output_interval is not None:
            over["solver.output_interval_s"] = float(output_interval)
        c = apply_values(cfg, over)
        try:
            model = build_model(c)
        except ConfigError as exc:
            out.append({"over_percent": float(p), "scale": s, "note": f"not run: {exc}"})
            continue
        res = run_model(model, "periodic", duration=dur)
        rep = limit_report(model, res)
        out.append({"over_percent": float(p), "scale": s, "duration_s": dur,
                    "output_interval_s": float(res.solution.t[1] - res.solution.t[0]),
                    "first_crossed_s": {n: r["first_crossed_s"] for n, r in rep.items()},
                    "margin_K": {n: r["margin_K"] for n, r in rep.items()}})
    return out
