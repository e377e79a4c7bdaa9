"""The explicit-Euler stability limit: one function, used by the API and by every explicit path's refusal."""

from __future__ import annotations

import numpy as np

from .errors import StabilityError

__all__ = ["explicit_stable_step", "step_limit", "refuse_step"]


def step_limit(system, t: float, T, M=None, h: float | None = None) -> tuple:
    """``min_i M_i c_i / |J_ii|`` [s] for a step of length ``h`` from ``(t, T)`` and the volume that sets it.

    ``J_ii`` is the diagonal of the Jacobian of the step's rates: where a stream carries its transferred mass
    (the explicit solver moves ``m(t + h) - m(t)`` over the step), with the mean flow over the step; otherwise (or
    with ``h`` None) with the flows sampled at ``t``.
    """
    M = system.M0 if M is None else M
    T = np.asarray(T, float)
    coefs = system.coefficients(t, T)
    if h is not None and h > 0 and system.has_transferred:
        coefs = system.with_mdot(coefs, (system.transferred(t + h, T) - system.transferred(t, T)) / h)
    Tx = system.extended(t, T)
    diag = system.jacobian_diagonal_sum(coefs, Tx)
    cap = M * system.specific_heat(T)
    with np.errstate(divide="ignore"):
        lim = np.where((diag > 0) & ~system.junction, cap / np.where(diag > 0, diag, 1), np.inf)
    i = int(np.argmin(lim))
    return float(lim[i]), system.names[i]


def explicit_stable_step(system, t: float, T, M=None) -> tuple:
    """The largest explicit-Euler step from ``(t, T)`` the solver accepts [s], and the volume that sets it.

    For a network of linear paths this is the classic diagonal bound ``C / sum G``; with temperature-dependent
    coefficients it is evaluated at the state given. Where streams carry their transferred mass the step's own
    mean flow enters the bound, so the limit is the fixed point ``dt = step_limit(dt)`` (a few evaluations); it is
    the number the explicit solver's refusal quotes (:func:`refuse_step`).
    """
    lim, who = step_limit(system, t, T, M)
    if not system.has_transferred or not np.isfinite(lim):
        return lim, who
    for _ in range(50):
        new, who_n = step_limit(system, t, T, M, lim)
        if not np.isfinite(new):
            break
        done = abs(new - lim) <= 1e-12 * lim
        lim, who = new, who_n
        if done:
            break
    return lim, who


def refuse_step(system, t: float, T, M, h: float, step: int | None = None):
    """Raise :class:`~fvthermal.errors.StabilityError` for a step ``h`` beyond the limit at ``(t, T, M)``."""
    lim, who = explicit_stable_step(system, t, T, M)
    at = "" if step is None else f" at t = {t:.6g} s (step {step})"
    raise StabilityError(f"explicit step dt = {h:.4g} s exceeds the stability limit {lim:.4g} s set by volume {who!r}{at}; "
                         f"allowed: dt <= {lim:.4g} s (or use an implicit solver)")
