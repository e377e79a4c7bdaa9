"""Grid-convergence arithmetic: observed order, Richardson extrapolation, Roache's GCI.

Follows Celik et al. (2008), "Procedure for estimation and reporting of
uncertainty due to discretization in CFD applications", J. Fluids Eng. 130,
078001, with grid sizes ``h`` (here: a representative segment length, or
1/N for N segments) and three solutions ``f1`` (finest), ``f2``, ``f3``:

* ``r21 = h2/h1``, ``r32 = h3/h2``, ``e21 = f2 - f1``, ``e32 = f3 - f2``;
* the observed order ``p`` solves
  ``p = |ln|e32/e21| + q(p)| / ln r21``, ``q(p) = ln((r21^p - s)/(r32^p - s))``,
  ``s = sign(e32/e21)`` (fixed-point iteration; ``q = 0`` for constant ratio);
* ``f_ext = (r21^p f1 - f2)/(r21^p - 1)``;
* ``GCI_fine = Fs |e_a| / (r21^p - 1)``, ``e_a = (f1 - f2)/f1`` relative, with the
  safety factor ``Fs = 1.25`` for three or more grids (Roache 1998).

>>> f = lambda h: 1.0 + 0.5 * h**2           # exact second-order sequence
>>> r = convergence([f(0.4), f(0.2), f(0.1)], [0.4, 0.2, 0.1])
>>> round(r.observed_order, 6), round(r.extrapolated, 9)
(2.0, 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Convergence", "convergence", "SAFETY_FACTOR", "FORMAL_ORDER", "ORDER_BAND"]

SAFETY_FACTOR = 1.25
#: The spatial order of the finite-volume conduction between volume centres (docs/model.md): 2 on smooth fields.
FORMAL_ORDER = 2.0
#: An observed order outside ``[p_f / ORDER_BAND, p_f * ORDER_BAND]`` is "far from the scheme's": the levels are
#: not in the asymptotic range and Richardson's value and the GCI do not hold (Celik et al. 2008, §2.5; Roache 1998).
ORDER_BAND = 2.0


@dataclass(frozen=True)
class Convergence:
    """Observed order, extrapolated value and the fine-grid GCI of one quantity."""

    observed_order: float | None
    extrapolated: float | None
    gci: float | None  # relative, of the finest pair, with the safety factor
    gci_abs: float | None  # the same as an absolute band (units of f)
    monotone: bool
    note: str = ""
    reliable: bool = True  # False: the observed order is far from the formal one (or oscillatory convergence)


def convergence(values, sizes, *, reference: float = 0.0, safety_factor: float = SAFETY_FACTOR,
                max_iter: int = 100, formal_order: float | None = None) -> Convergence:
    """Convergence of the three finest ``values`` (any order, matched to ``sizes`` h).

    ``reference`` is subtracted before forming relative errors (e.g. the
    initial temperature, so that the GCI is relative to the temperature rise
    rather than to the kelvin scale). With ``formal_order`` an observed order
    outside ``[formal / ORDER_BAND, formal * ORDER_BAND]`` marks the result
    ``reliable = False`` with a note saying so.

    >>> c = convergence([1.30, 1.31, 1.3199], [0.1, 0.2, 0.4], formal_order=2.0)
    >>> round(c.observed_order, 2), c.reliable
    (0.01, False)
    """
    pairs = sorted(zip(sizes, values))
    if len(pairs) < 3:
        return Convergence(None, None, None, None, False, "needs at least three levels")
    (h1, f1), (h2, f2), (h3, f3) = pairs[:3]
    if not (h1 < h2 < h3):
        raise ValueError(f"grid sizes must be distinct: {sizes!r}")
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    if e21 == 0 or e32 == 0:
        return Convergence(None, f1, 0.0, 0.0, True, "differences vanish: converged to round-off")
    ratio = e32 / e21
    s = 1.0 if ratio > 0 else -1.0
    monotone = ratio > 0
    p = abs(math.log(abs(ratio))) / math.log(r21)
    for _ in range(max_iter):
        try:
            q = math.log((r21**p - s) / (r32**p - s))
        except (ValueError, ZeroDivisionError):
            q = 0.0
        p_new = abs(math.log(abs(ratio)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-12:
            p = p_new
            break
        p = p_new
    f_ext = (r21**p * f1 - f2) / (r21**p - 1)
    base = f1 - reference
    rel = abs((f1 - f2) / base) if base != 0 else math.inf
    gci = safety_factor * rel / (r21**p - 1)
    note = "" if monotone else "oscillatory convergence: the order and GCI are indicative only"
    reliable = monotone
    if formal_order is not None and not (formal_order / ORDER_BAND <= p <= formal_order * ORDER_BAND):
        reliable = False
        far = (f"observed order p = {p:.2g} is far from the scheme's {formal_order:g}: the levels are not in the "
               "asymptotic range, so the extrapolated value and the GCI are NOT reliable (use the finest level's "
               "change from the next as the error indication, or refine further)")
        note = far if not note else f"{note}; {far}"
    return Convergence(p, f_ext, gci, gci * abs(base), monotone, note, reliable)
