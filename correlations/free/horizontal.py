"""Free convection on horizontal plates: the upper- and lower-face forms and the choice by orientation and ΔT.

docs/model.md §7: the base of the damper (rt1) and the outer face of the guide
(g2) to ambient, the gas to the guide (air–g2) and to the reserve oil surface
(air–reco); Ra based on L = A_s / P. Package overview and references: :mod:`correlations.free`.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, require_choice, require_nonnegative, result

__all__ = [
    "VALIDITY",
    "nusselt_horizontal_plate_upper_hot",
    "nusselt_horizontal_plate_lower_hot",
    "nusselt_horizontal_plate",
]

_UPPER = (1.0e4, 1.0e11)
_LOWER = {"mcadams": (1.0e5, 1.0e10), "incropera7": (1.0e4, 1.0e9)}

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_horizontal_plate_upper_hot": {"Ra": _UPPER},
    "nusselt_horizontal_plate_lower_hot": {
        "Ra (method='mcadams')": _LOWER["mcadams"],
        "Ra (method='incropera7')": _LOWER["incropera7"],
    },
    "nusselt_horizontal_plate": {
        "Ra (hot up / cold down)": _UPPER,
        "Ra (hot down / cold up, method='mcadams')": _LOWER["mcadams"],
        "Ra (hot down / cold up, method='incropera7')": _LOWER["incropera7"],
    },
}


def _upper_hot(Ra: np.ndarray) -> np.ndarray:
    return np.where(Ra <= 1.0e7, 0.54 * Ra**0.25, 0.15 * np.cbrt(Ra))


def _lower_hot(Ra: np.ndarray, method: str) -> np.ndarray:
    if method == "mcadams":
        return 0.27 * Ra**0.25
    return 0.52 * Ra**0.2


def nusselt_horizontal_plate_upper_hot(Ra: ArrayLike, *, check: bool = True) -> Any:
    r"""Free convection, upper face of a hot plate or lower face of a cold plate (McAdams).

    .. math::
        Nu_L = 0.54\,Ra_L^{1/4} \quad (10^4 \le Ra_L \le 10^7), \qquad
        Nu_L = 0.15\,Ra_L^{1/3} \quad (10^7 < Ra_L \le 10^{11})

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on L = A_s / P (area over perimeter; D/4 for a
        disc) [-], >= 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L = h L / k [-], L = A_s / P.

    Notes
    -----
    Validity: 10^4 <= Ra_L <= 10^11, Pr >= 0.7 (Pr is not an argument, not
    checked). The switch is at Ra_L = 10^7 (the 0.54 form up to and including
    it, as ``ht``'s ``Nu_horizontal_plate_McAdams``); the two forms differ by
    6 % there, as tabulated. Tag [S ✓ht].

    References
    ----------
    W. H. McAdams, *Heat Transmission*, 3rd ed., McGraw-Hill 1954; Incropera
    et al., 6th ed., eqs. 9.30–9.31 (L = A_s/P from J. R. Lloyd, W. R. Moran,
    J. Heat Transfer 96 (1974) 443).

    Examples
    --------
    Incropera et al., 6th ed., Example 9.3 (the top of a 0.75 m wide heating
    duct at 45 °C in air at 15 °C, L = 0.375 m, T_f = 303 K, nu = 16.2e-6,
    alpha = 22.9e-6 m²/s, k = 0.0265 W/m K): Ra_L = 1.38e8, h_t = 5.5 W/m²K.

    >>> Ra = 9.8 * (1 / 303) * 30 * 0.375**3 / (16.2e-6 * 22.9e-6)
    >>> round(float(nusselt_horizontal_plate_upper_hot(Ra) * 0.0265 / 0.375), 1)
    5.5
    """
    Ra = as_array(Ra)
    if check:
        func = "nusselt_horizontal_plate_upper_hot"
        require_nonnegative(func, "Ra", Ra)
        check_validity(func, VALIDITY[func], {"Ra": Ra})
    return result(_upper_hot(Ra))


def nusselt_horizontal_plate_lower_hot(
    Ra: ArrayLike,
    method: Literal["mcadams", "incropera7"] = "mcadams",
    *,
    check: bool = True,
) -> Any:
    r"""Free convection, lower face of a hot plate or upper face of a cold plate.

    .. math::
        \text{mcadams:}\quad Nu_L = 0.27\,Ra_L^{1/4} \quad (10^5 \le Ra_L \le 10^{10})

    .. math::
        \text{incropera7:}\quad Nu_L = 0.52\,Ra_L^{1/5} \quad (10^4 \le Ra_L \le 10^9,\ Pr \ge 0.7)

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on L = A_s / P [-], >= 0.
    method : {"mcadams", "incropera7"}
        "mcadams" (older texts, Incropera 6th ed.) or "incropera7" (Incropera
        7th ed.).
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L [-], L = A_s / P.

    Notes
    -----
    Validity as above (docs/data.md §1.4 [S ✓ht]). ``ht``'s
    ``Nu_horizontal_plate_McAdams(buoyancy=False)`` switches to
    0.15 Ra^(1/3) above Ra = 10^10, which is not textbook; this function
    does not.

    References
    ----------
    W. H. McAdams, *Heat Transmission*, 3rd ed., 1954; Incropera et al., 6th
    ed., eq. 9.32 (0.27 Ra^(1/4)); 7th ed. (2011), eq. 9.32 (0.52 Ra^(1/5)).

    Examples
    --------
    Incropera et al., 6th ed., Example 9.3 (the bottom of the heating duct,
    Ra_L = 1.38e8): h_b = 2.1 W/m²K.

    >>> Ra = 9.8 * (1 / 303) * 30 * 0.375**3 / (16.2e-6 * 22.9e-6)
    >>> round(float(nusselt_horizontal_plate_lower_hot(Ra) * 0.0265 / 0.375), 1)
    2.1
    """
    func = "nusselt_horizontal_plate_lower_hot"
    require_choice(func, "method", method, ("mcadams", "incropera7"))
    Ra = as_array(Ra)
    if check:
        require_nonnegative(func, "Ra", Ra)
        key = f"Ra (method={method!r})"
        check_validity(func, {key: VALIDITY[func][key]}, {key: Ra})
    return result(_lower_hot(Ra, method))


def nusselt_horizontal_plate(
    Ra: ArrayLike,
    surface_faces: Literal["up", "down"],
    surface_hotter: ArrayLike,
    lower_method: Literal["mcadams", "incropera7"] = "mcadams",
    *,
    check: bool = True,
) -> Any:
    r"""Free convection on a horizontal plate, the form chosen by orientation and the sign of ΔT.

    A hot surface facing up and a cold surface facing down drive the same
    (unstable, plume-forming) flow: :func:`nusselt_horizontal_plate_upper_hot`.
    A hot surface facing down and a cold surface facing up give the weak
    (stable) flow: :func:`nusselt_horizontal_plate_lower_hot`. docs/model.md §7:
    the base of the damper faces down, the guide top faces up; the gas–guide
    and gas–oil-surface pairs are chosen the same way.

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number with |ΔT|, based on L = A_s / P [-], >= 0.
    surface_faces : {"up", "down"}
        The direction of the surface's outward normal (into the fluid).
    surface_hotter : bool or array_like of bool
        True where the surface is hotter than the fluid (T_s > T_inf).
        Broadcast against Ra.
    lower_method : {"mcadams", "incropera7"}
        Form used for the stable case, see
        :func:`nusselt_horizontal_plate_lower_hot`.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range
        of the form actually used for each element.

    Returns
    -------
    float or ndarray
        Nu_L [-], L = A_s / P (D/4 for a disc).

    Notes
    -----
    When ΔT = 0 exactly, Ra = 0 and both forms give Nu = 0, so the sign
    convention of ``surface_hotter`` there does not matter.

    References
    ----------
    Incropera et al., 6th ed., §9.6.2, eqs. 9.30–9.32; docs/data.md §1.4.

    Examples
    --------
    The base of the damper (facing down) hotter than the air gets the weak
    form 0.27 Ra^(1/4); a base colder than the air gets the strong form
    0.54 Ra^(1/4), like a hot guide top (facing up):

    >>> Nu = nusselt_horizontal_plate(1e6, "down", [True, False])
    >>> [round(float(x), 2) for x in Nu]
    [8.54, 17.08]
    >>> round(float(nusselt_horizontal_plate(1e6, "up", True)), 2)
    17.08
    """
    func = "nusselt_horizontal_plate"
    require_choice(func, "surface_faces", surface_faces, ("up", "down"))
    require_choice(func, "lower_method", lower_method, ("mcadams", "incropera7"))
    Ra = as_array(Ra)
    hotter = np.asarray(surface_hotter, dtype=bool)
    if check:
        require_nonnegative(func, "Ra", Ra)
    # hot facing up == cold facing down -> the unstable ("upper") form
    unstable = hotter if surface_faces == "up" else ~hotter
    Ra_b, unstable_b = np.broadcast_arrays(Ra, unstable)
    if check:
        ranges = VALIDITY[func]
        key_u = "Ra (hot up / cold down)"
        key_s = f"Ra (hot down / cold up, method={lower_method!r})"
        check_validity(func, {key_u: ranges[key_u]}, {key_u: Ra_b[unstable_b]})
        check_validity(func, {key_s: ranges[key_s]}, {key_s: Ra_b[~unstable_b]})
    return result(np.where(unstable_b, _upper_hot(Ra_b), _lower_hot(Ra_b, lower_method)))

