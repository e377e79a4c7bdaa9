"""External forced convection: a cylinder in cross flow and flow along a flat plate.

Cooling-fan or vehicle air flow across the reserve tube and the rod
(cylinder in cross flow), and air flow along the tube axis as the tube
moves in the test (flat plate, the paper's "external flow on an isothermal
surface", docs/model.md §7). Properties at the film temperature T_f = (T_s +
T_inf)/2 (docs/data.md §1).

References
----------
F. P. Incropera, D. P. DeWitt, T. L. Bergman, A. S. Lavine, *Fundamentals of
Heat and Mass Transfer*, 6th ed., Wiley 2007, ch. 7 (equation and table
numbers as quoted in docs/data.md §1.5, tag [S]/[T]: verify in your copy).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import INF, as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "HILPERT_TABLE",
    "nusselt_cylinder_churchill_bernstein",
    "nusselt_cylinder_hilpert",
    "nusselt_flat_plate_laminar",
    "nusselt_flat_plate_churchill_ozoe",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_cylinder_churchill_bernstein": {"Re*Pr": (0.2, INF)},
    "nusselt_cylinder_hilpert": {"Re": (0.4, 4.0e5), "Pr": (0.7, INF)},
    "nusselt_flat_plate_laminar": {"Re": (0.0, 5.0e5), "Pr": (0.6, INF)},
    "nusselt_flat_plate_churchill_ozoe": {"Re": (0.0, 5.0e5), "Re*Pr": (100.0, INF)},
}

#: Hilpert's constants, Incropera et al., 6th ed., Table 7.2 (docs/data.md
#: §1.5 [S], "agree across 8 independent code files"):
#: rows (Re_lo, Re_hi, C, m) of Nu_D = C Re_D^m Pr^(1/3).
HILPERT_TABLE = np.array(
    [
        [0.4, 4.0, 0.989, 0.330],
        [4.0, 40.0, 0.911, 0.385],
        [40.0, 4000.0, 0.683, 0.466],
        [4000.0, 40000.0, 0.193, 0.618],
        [40000.0, 400000.0, 0.027, 0.805],
    ]
)
_HILPERT_INNER_EDGES = HILPERT_TABLE[1:, 0]


def nusselt_cylinder_churchill_bernstein(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Churchill–Bernstein, circular cylinder in cross flow (average Nu, all Re).

    .. math::
        Nu_D = 0.3 + \frac{0.62\,Re_D^{1/2}\,Pr^{1/3}}{\left[1 + (0.4/Pr)^{2/3}\right]^{1/4}}
        \left[1 + \left(\frac{Re_D}{282\,000}\right)^{5/8}\right]^{4/5}

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the diameter [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D [-].

    Notes
    -----
    Validity: Re_D Pr >= 0.2, properties at T_f. Tag [S ✓ht]
    (``ht.conv_external.Nu_cylinder_Churchill_Bernstein``).

    References
    ----------
    S. W. Churchill, M. Bernstein, J. Heat Transfer 99 (1977) 300–306;
    Incropera et al., 6th ed., eq. 7.57.

    Examples
    --------
    Incropera et al., 6th ed., Example 7.4 (12.7 mm cylinder in air at
    10 m/s, Re_D = 6071, Pr = 0.70): Nu_D = 40.6, h = 96.0 W/m²K with
    k = 0.030 W/m K.

    >>> Nu = nusselt_cylinder_churchill_bernstein(6071.0, 0.70)
    >>> round(float(Nu), 1), round(float(Nu * 0.030 / 0.0127), 1)
    (40.6, 96.0)
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_cylinder_churchill_bernstein"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re*Pr": Re * Pr})
    lam = 0.62 * np.sqrt(Re) * Pr ** (1.0 / 3.0) / (1.0 + (0.4 / Pr) ** (2.0 / 3.0)) ** 0.25
    return result(0.3 + lam * (1.0 + (Re / 282000.0) ** 0.625) ** 0.8)


def nusselt_cylinder_hilpert(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Hilpert, circular cylinder in cross flow: Nu_D = C Re_D^m Pr^(1/3), C and m by Re band.

    ============== ===== =====
    Re_D            C     m
    ============== ===== =====
    0.4–4          0.989 0.330
    4–40           0.911 0.385
    40–4000        0.683 0.466
    4000–40 000    0.193 0.618
    40 000–400 000 0.027 0.805
    ============== ===== =====

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the diameter [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D [-]. Discontinuous at the band edges, as tabulated; a band edge
        belongs to the upper band. Below 0.4 and above 4·10^5 the end bands
        are extrapolated.

    Notes
    -----
    Validity: 0.4 <= Re_D <= 4·10^5, Pr >= 0.7, properties at T_f. Tag [S];
    ``ht`` has no Hilpert function.

    References
    ----------
    R. Hilpert, Forsch. Geb. Ingenieurwes. 4 (1933) 215; Incropera et al.,
    6th ed., eq. 7.52 and Table 7.2 (Knudsen & Katz, Fluid Dynamics and Heat
    Transfer, McGraw-Hill 1958).

    Examples
    --------
    Incropera et al., 6th ed., Example 7.4 (Re_D = 6071, Pr = 0.70):
    Nu_D = 37.3, h = 88 W/m²K with k = 0.030 W/m K, D = 12.7 mm.

    >>> Nu = nusselt_cylinder_hilpert(6071.0, 0.70)
    >>> round(float(Nu), 1), round(float(Nu * 0.030 / 0.0127))
    (37.3, 88)
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_cylinder_hilpert"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    band = np.searchsorted(_HILPERT_INNER_EDGES, Re, side="right")
    C = HILPERT_TABLE[band, 2]
    m = HILPERT_TABLE[band, 3]
    return result(C * Re**m * Pr ** (1.0 / 3.0))


def nusselt_flat_plate_laminar(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Laminar boundary layer on an isothermal flat plate (average): Nu_L = 0.664 Re_L^(1/2) Pr^(1/3).

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the plate length L in the flow direction
        [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L [-].

    Notes
    -----
    Validity: laminar, Re_L <= 5·10^5; Pr >= 0.6 (Incropera). ``ht``'s
    ``Nu_horizontal_plate_laminar_Baehr`` uses the same 0.664 for
    0.05 <= Pr < 10 and 0.678 above Pr = 10 (Baehr); this function keeps
    0.664 (Pohlhausen). Tag [S ✓ht]. Properties at T_f.

    References
    ----------
    E. Pohlhausen, Z. Angew. Math. Mech. 1 (1921) 115; Incropera et al., 6th
    ed., eq. 7.30.

    Examples
    --------
    The ``ht`` documentation example Nu_horizontal_plate_laminar_Baehr(1e5,
    0.7) = 186.438:

    >>> round(float(nusselt_flat_plate_laminar(1e5, 0.7)), 3)
    186.438
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_flat_plate_laminar"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    return result(0.664 * np.sqrt(Re) * Pr ** (1.0 / 3.0))


def nusselt_flat_plate_churchill_ozoe(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Churchill–Ozoe, laminar isothermal flat plate, all Pr (average Nu).

    .. math::
        Nu_L = \frac{0.6774\,Re_L^{1/2}\,Pr^{1/3}}{\left[1 + (0.0468/Pr)^{2/3}\right]^{1/4}}

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the plate length [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L [-].

    Notes
    -----
    Validity: laminar, Re_L <= 5·10^5, Pe_L = Re_L Pr >= 100 (Incropera
    eq. 7.32 for the local value, twice the local coefficient for the
    average), all Pr. Tag [S ✓ht]
    (``ht.conv_external.Nu_horizontal_plate_laminar_Churchill_Ozoe``).

    References
    ----------
    S. W. Churchill, H. Ozoe, J. Heat Transfer 95 (1973) 416–419; Incropera
    et al., 6th ed., eq. 7.32.

    Examples
    --------
    The ``ht`` documentation example
    Nu_horizontal_plate_laminar_Churchill_Ozoe(1e5, 0.7) = 183.086:

    >>> round(float(nusselt_flat_plate_churchill_ozoe(1e5, 0.7)), 3)
    183.086
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_flat_plate_churchill_ozoe"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Re*Pr": Re * Pr})
    return result(
        0.6774 * np.sqrt(Re) * Pr ** (1.0 / 3.0) / (1.0 + (0.0468 / Pr) ** (2.0 / 3.0)) ** 0.25
    )
