"""Fully developed laminar flow in a concentric annulus (Incropera Table 8.2).

Used in the rebound-chamber annulus around the rod and in the reserve
annulus (D_h = D_o - D_i), docs/model.md §7; for turbulent flow use the tube
correlations with D_h (docs/data.md §1.2).

Equation and table numbers: Incropera et al., 6th ed., ch. 8, as quoted in
docs/data.md §1.1–1.2 [T] (full reference: :mod:`correlations.internal`).
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, require_between, require_choice, result

__all__ = [
    "VALIDITY",
    "ANNULUS_TABLE_DIAMETER_RATIO",
    "ANNULUS_TABLE_NU_INNER",
    "ANNULUS_TABLE_NU_OUTER",
    "nusselt_laminar_annulus",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    # the outer-wall column is tabulated over the whole domain [0, 1]
    "nusselt_laminar_annulus": {"diameter_ratio (wall='inner')": (0.05, 1.0)},
}

#: Incropera et al., 6th ed., Table 8.2 (also docs/data.md §1.2 [S]):
#: fully developed laminar flow in a concentric annulus, one surface
#: insulated and the other at constant temperature; Nu based on D_h = D_o - D_i.
ANNULUS_TABLE_DIAMETER_RATIO = np.array([0.0, 0.05, 0.10, 0.25, 0.50, 1.00])
#: Nu_i (inner wall heated, outer insulated); undefined at D_i/D_o = 0.
ANNULUS_TABLE_NU_INNER = np.array([np.nan, 17.46, 11.56, 7.37, 5.74, 4.86])
#: Nu_o (outer wall heated, inner insulated); 3.66 at D_i/D_o = 0 (a tube).
ANNULUS_TABLE_NU_OUTER = np.array([3.66, 4.06, 4.11, 4.23, 4.43, 4.86])


def nusselt_laminar_annulus(
    diameter_ratio: ArrayLike,
    wall: Literal["inner", "outer"],
    *,
    check: bool = True,
) -> Any:
    r"""Fully developed laminar flow in a concentric annulus, one wall heated, the other insulated.

    Linear interpolation in D_i/D_o of Incropera Table 8.2; Nu is based on the
    hydraulic diameter D_h = D_o - D_i:

    ======== ===== ===== ===== ===== ===== =====
    D_i/D_o   0    0.05  0.10  0.25  0.50  ≈1.00
    Nu_i      —    17.46 11.56 7.37  5.74  4.86
    Nu_o      3.66 4.06  4.11  4.23  4.43  4.86
    ======== ===== ===== ===== ===== ===== =====

    Parameters
    ----------
    diameter_ratio : float or array_like
        D_i / D_o [-], in [0, 1].
    wall : {"inner", "outer"}
        The heated wall (the other one insulated): "inner" gives Nu_i (e.g.
        the rod in the rebound chamber, the pressure tube in the reserve
        annulus), "outer" gives Nu_o (e.g. the reserve tube).
    check : bool
        Raise ValueError for a ratio outside [0, 1], and, for the inner wall,
        warn below the tabulated D_i/D_o = 0.05 (Nu_i diverges as
        D_i/D_o -> 0; the value at 0.05 is returned there).

    Returns
    -------
    float or ndarray
        Nu based on D_h [-].

    Notes
    -----
    Both walls heated at once: superposition with the influence coefficients
    of Kays & Crawford (not implemented). For turbulent flow use the tube
    correlations with D_h (docs/data.md §1.2). Tag [S].

    References
    ----------
    Incropera et al., 6th ed., Table 8.2 (from W. M. Kays, H. C. Perkins,
    in *Handbook of Heat Transfer*, McGraw-Hill 1972); docs/data.md §1.2.

    Examples
    --------
    Table 8.2 at D_i/D_o = 0.50, and the reserve annulus of the reference
    damper (35/46 mm, D_i/D_o = 0.761):

    >>> float(nusselt_laminar_annulus(0.5, "inner"))
    5.74
    >>> round(float(nusselt_laminar_annulus(35 / 46, "outer")), 2)
    4.65
    """
    require_choice("nusselt_laminar_annulus", "wall", wall, ("inner", "outer"))
    ratio = as_array(diameter_ratio)
    if check:
        func = "nusselt_laminar_annulus"
        require_between(func, "diameter_ratio", ratio, 0.0, 1.0)
        if wall == "inner":
            key = "diameter_ratio (wall='inner')"
            check_validity(func, VALIDITY[func], {key: ratio})
    if wall == "inner":
        out = np.interp(ratio, ANNULUS_TABLE_DIAMETER_RATIO[1:], ANNULUS_TABLE_NU_INNER[1:])
    else:
        out = np.interp(ratio, ANNULUS_TABLE_DIAMETER_RATIO, ANNULUS_TABLE_NU_OUTER)
    return result(out)
