"""Enclosures: the gas gap between the pressure tube and the reserve tube.

docs/model.md §7: air–pt and air–rt exchange heat by free convection in an
enclosure; the narrow gas gap (the reference damper: N₂ at 6 bar, 80 °C,
L_c = 5.5 mm, ΔT = 2–10 K gives Ra_c* = 35–174) is close to pure conduction,
k_eff/k ≈ 1 (docs/data.md §1.7 [C]). The heat flow per unit length is
q' = 2π k_eff (T_i - T_o) / ln(D_o/D_i), i.e. the conductance of
:func:`conductance_cylindrical_gap` with k replaced by k_eff.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "RAITHBY_HOLLANDS_RA_CONDUCTION",
    "conductivity_ratio_concentric_annulus_raithby_hollands",
    "conductance_cylindrical_gap",
    "rayleigh_modified_concentric_annulus",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "conductivity_ratio_concentric_annulus_raithby_hollands": {
        "Ra_c*": (0.0, 1.0e7),
        "Pr": (0.7, 6000.0),
    },
    "conductance_cylindrical_gap": {},
}

#: Below this modified Rayleigh number the annulus is in pure conduction,
#: k_eff = k (Incropera et al., 6th ed., §9.8).
RAITHBY_HOLLANDS_RA_CONDUCTION = 100.0


def _require_annulus(func: str, D_i: np.ndarray, D_o: np.ndarray) -> None:
    require_positive(func, "D_i", D_i)
    require_positive(func, "D_o", D_o)
    bad = np.broadcast_to(D_o <= D_i, np.broadcast_shapes(D_i.shape, D_o.shape))
    if np.any(bad):
        Di_b, Do_b = np.broadcast_arrays(D_i, D_o)
        raise ValueError(
            f"{func}: D_o = {float(Do_b[bad].flat[0])!r} is not allowed with "
            f"D_i = {float(Di_b[bad].flat[0])!r}; D_o must be > D_i"
        )


def _ra_modified(Ra_L, D_i, D_o):
    L_c = 0.5 * (D_o - D_i)
    return np.log(D_o / D_i) ** 4 * Ra_L / (L_c**3 * (D_i**-0.6 + D_o**-0.6) ** 5)


def rayleigh_modified_concentric_annulus(Ra_L: ArrayLike, D_i: ArrayLike, D_o: ArrayLike, *, check: bool = True) -> Any:
    r"""Raithby & Hollands' modified Rayleigh number of a concentric annulus, Ra_c*.

    .. math::
        Ra_c^* = \frac{[\ln(D_o/D_i)]^4}{L_c^3 (D_i^{-3/5} + D_o^{-3/5})^5}\,Ra_{L_c}, \qquad L_c = (D_o - D_i)/2

    Parameters
    ----------
    Ra_L : float or array_like
        Rayleigh number based on the gap L_c [-], >= 0.
    D_i, D_o : float or array_like
        Inner and outer diameters [m], 0 < D_i < D_o.
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        Ra_c* [-]: the variable of the validity range of
        :func:`conductivity_ratio_concentric_annulus_raithby_hollands`
        (for :func:`correlations.fraction_outside_validity`).

    References
    ----------
    Incropera et al., 6th ed., eq. 9.60; docs/data.md §1.7.

    Examples
    --------
    >>> round(float(rayleigh_modified_concentric_annulus(2606.0, 0.035, 0.046)))
    173
    """
    Ra_L, D_i, D_o = as_array(Ra_L), as_array(D_i), as_array(D_o)
    if check:
        func = "rayleigh_modified_concentric_annulus"
        require_nonnegative(func, "Ra_L", Ra_L)
        _require_annulus(func, D_i, D_o)
    return result(_ra_modified(Ra_L, D_i, D_o))


def conductivity_ratio_concentric_annulus_raithby_hollands(
    Ra_L: ArrayLike,
    Pr: ArrayLike,
    D_i: ArrayLike,
    D_o: ArrayLike,
    *,
    check: bool = True,
) -> Any:
    r"""Raithby–Hollands, free convection between long horizontal concentric cylinders: k_eff / k.

    .. math::
        \frac{k_{eff}}{k} = \max\left\{1,\ 0.386\left(\frac{Pr}{0.861 + Pr}\right)^{1/4}
        Ra_c^{*\,1/4}\right\}, \qquad
        Ra_c^* = \frac{[\ln(D_o/D_i)]^4}{L_c^3\,(D_i^{-3/5} + D_o^{-3/5})^5}\,Ra_{L_c}

    with L_c = (D_o - D_i)/2, and k_eff/k = 1 (pure conduction) for
    Ra_c* < 100.

    Parameters
    ----------
    Ra_L : float or array_like
        Rayleigh number based on L_c = (D_o - D_i)/2 and |T_i - T_o| [-],
        >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    D_i, D_o : float or array_like
        Inner and outer diameters of the gap [m], 0 < D_i < D_o.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        k_eff / k [-], >= 1. The heat flow per unit length is
        q' = 2π k_eff (T_i - T_o) / ln(D_o/D_i).

    Notes
    -----
    Validity: Ra_c* <= 10^7, 0.7 <= Pr <= 6000 [T]. The floor max(1, ...)
    keeps the conduction limit where the fit dips below 1 just above
    Ra_c* = 100 (k_eff/k = 0.999 at Pr = 0.7, Ra_c* = 100). The correlation
    is for a *horizontal* annulus; the damper's gas gap is vertical, and
    narrow enough to be close to pure conduction either way
    (docs/data.md §1.7).

    References
    ----------
    G. D. Raithby, K. G. T. Hollands, "A general method of obtaining
    approximate solutions to laminar and turbulent free convection problems",
    Adv. Heat Transfer 11 (1975) 265–315; Incropera et al., 6th ed.,
    eqs. 9.58–9.60 [T].

    Examples
    --------
    docs/data.md §1.7 [C], the reference damper's gas gap (N₂ at 6 bar,
    80 °C, Pr = 0.70, D_i = 35 mm, D_o = 46 mm): ΔT = 10 K gives
    Ra_L = 2606 (Ra_c* = 173) and k_eff/k = 1.15; ΔT = 2 K gives Ra_c* = 35,
    where docs/data.md §1.7 quotes the raw fit 0.77 and the conduction floor
    applies:

    >>> f = conductivity_ratio_concentric_annulus_raithby_hollands
    >>> round(float(f(2606.0, 0.70, 0.035, 0.046)), 2), float(f(521.0, 0.70, 0.035, 0.046))
    (1.15, 1.0)
    """
    Ra_L, Pr, D_i, D_o = as_array(Ra_L), as_array(Pr), as_array(D_i), as_array(D_o)
    func = "conductivity_ratio_concentric_annulus_raithby_hollands"
    if check:
        require_nonnegative(func, "Ra_L", Ra_L)
        require_positive(func, "Pr", Pr)
        _require_annulus(func, D_i, D_o)
    Ra_c = _ra_modified(Ra_L, D_i, D_o)
    if check:
        check_validity(func, VALIDITY[func], {"Ra_c*": Ra_c, "Pr": Pr})
    ratio = 0.386 * (Pr / (0.861 + Pr)) ** 0.25 * Ra_c**0.25
    ratio = np.where(Ra_c < RAITHBY_HOLLANDS_RA_CONDUCTION, 1.0, np.maximum(ratio, 1.0))
    return result(ratio)


def conductance_cylindrical_gap(
    k: ArrayLike, D_i: ArrayLike, D_o: ArrayLike, length: ArrayLike, *, check: bool = True
) -> Any:
    r"""Conductance of a cylindrical shell in radial conduction, G = 2π k L / ln(D_o/D_i).

    Parameters
    ----------
    k : float or array_like
        Thermal conductivity of the layer [W/(m K)] (k_eff for a convecting
        gas gap), > 0.
    D_i, D_o : float or array_like
        Inner and outer diameters [m], 0 < D_i < D_o.
    length : float or array_like
        Axial length of the layer [m], >= 0 (an overlap length may vanish).
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        G = Q / (T_i - T_o) [W/K].

    Notes
    -----
    Exact for steady radial conduction with constant k; no range.

    References
    ----------
    Incropera et al., 6th ed., eq. 3.28 (R_t = ln(r_2/r_1) / (2π L k)).

    Examples
    --------
    A 1 m layer with ln(D_o/D_i) = 1 has G = 2π k; the reference damper's gas
    gap (N₂, k = 0.0298 W/m K, 35/46 mm) over 0.1 m conducts 0.0685 W/K:

    >>> round(float(conductance_cylindrical_gap(1.0, 1.0, np.e, 1.0) / (2 * np.pi)), 12)
    1.0
    >>> round(float(conductance_cylindrical_gap(0.0298, 0.035, 0.046, 0.1)), 4)
    0.0685
    """
    k, D_i, D_o, length = as_array(k), as_array(D_i), as_array(D_o), as_array(length)
    if check:
        func = "conductance_cylindrical_gap"
        require_positive(func, "k", k)
        _require_annulus(func, D_i, D_o)
        require_nonnegative(func, "length", length)
    return result(2.0 * np.pi * k * length / np.log(D_o / D_i))
