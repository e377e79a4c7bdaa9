"""How much of a run each convection path spent outside its correlation's validity range (docs/model.md §7).

For a set of saved states (rows of the solution) the excitation is sampled over one period (or a window of a
recorded signal) and each path's dimensionless groups are evaluated as the damper's signal does; the fraction of
the samples at which the correlation that *sets* h is outside its published range is averaged over the rows.
Ranges are the ``correlations`` package's data (:func:`correlations.fraction_outside_validity`); each convection
method says how its paths are checked (``ConvectionMethod.outside_range``, :mod:`fvthermal.damper.methods`). Every
path of the built-in methods is listed: the fitted laws against the range of the law they were derived from (the
internal law against Colburn's, the external law along the moving tube against the laminar flat plate's), the gas
gap's conduction against Raithby–Hollands' conduction limit (Ra_c* <= 100). A method a user registers without a range
is left out and named by :func:`unchecked_paths`.
"""

from __future__ import annotations

import numpy as np

from .methods.base import ConvectionMethod

_NO_RANGE = ConvectionMethod.outside_range
__all__ = ["unchecked_paths", "validity_fractions", "worst"]


def _fractions(classes, ctx):
    """{path index: fraction} at one state over the K samples of ``ctx`` (each method's ``outside_range``; a method
    that states no range is left out)."""
    out = {}
    for cls, p in classes.arr.items():
        f = classes.outside_range(cls, ctx)
        if f is None:
            continue
        for j, i in enumerate(np.atleast_1d(p["path"])):
            out[int(i)] = float(np.ravel(f)[j] if np.size(f) > 1 else np.ravel(f)[0])
    return out


def validity_fractions(model, solution, rows: int = 12, samples: int = 256) -> dict:
    """{path name: fraction of the run outside its correlation's range}, averaged over ``rows`` saved states."""
    sig = model.compiler.signal
    rec = sig.rec  # the frozen record of the compiled layout
    T_all = np.asarray(solution.T)
    t_all = np.asarray(solution.t)
    ok = np.isfinite(t_all)
    if not ok.any() or not rec.n_conv:
        return {}
    picks = np.unique(np.linspace(0, int(ok.sum()) - 1, min(rows, int(ok.sum()))).round().astype(int))
    period = getattr(model.excitation, "period", None) or 15.0
    acc = {}
    for r in picks:
        t0 = float(t_all[ok][r]) if np.isfinite(t_all[ok][r]) else 0.0
        ts = t0 + (np.arange(samples) + 0.5) * period / samples
        lo, hi = getattr(model.excitation, "t_range", lambda: (-np.inf, np.inf))()
        ts = np.clip(ts, lo, hi)
        v = np.asarray(model.excitation.v(ts), dtype=float)[:, None]
        ctx = sig.context(samples, v, T_all[ok][r])
        for i, f in _fractions(rec.classes, ctx).items():
            acc.setdefault(i, []).append(f)
    return {rec.conv_names[i]: float(np.mean(v)) for i, v in sorted(acc.items())}


def worst(fractions: dict, n: int = 5) -> list:
    """The ``n`` paths with the largest fraction outside range (fraction > 0), largest first."""
    return sorted(((k, v) for k, v in fractions.items() if v > 0), key=lambda kv: -kv[1])[:n]


def unchecked_paths(model) -> list:
    """Names of the convection paths whose method states no validity range (none of the built-in methods)."""
    rec = model.compiler.signal.rec
    cl = rec.classes
    return [rec.conv_names[int(i)] for c, p in cl.arr.items()
            if type(cl.method[c]).outside_range is _NO_RANGE for i in np.atleast_1d(p["path"])]
