"""Free convection on vertical surfaces: Churchill–Chu plates and vertical cylinders (Popiel–Churchill, McAdams).

docs/model.md §7: the rod outside (fixed in the test) and the still-air
reserve tube; Ra based on the height L. Package overview and references: :mod:`correlations.free`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "POPIEL_CHURCHILL_RA_FLOOR",
    "nusselt_vertical_plate_churchill_chu",
    "nusselt_vertical_plate_churchill_chu_laminar",
    "nusselt_vertical_cylinder_popiel_churchill",
    "nusselt_vertical_cylinder_mcadams",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_vertical_plate_churchill_chu": {"Ra": (0.1, 1.0e12)},
    "nusselt_vertical_plate_churchill_chu_laminar": {"Ra": (0.1, 1.0e9)},
    "nusselt_vertical_cylinder_popiel_churchill": {
        "Ra": (1.0e4, 1.0e9),
        "Pr": (0.01, 100.0),
        "L/D": (0.0, 60.0),
    },
    "nusselt_vertical_cylinder_mcadams": {"Ra": (1.0e4, 1.0e12)},
}

#: Below this Ra_L (the lower end of its validity range) the thin-cylinder
#: factor of Popiel–Churchill, which diverges as Gr^(-C/4) for Gr -> 0, is
#: held at its value at Ra_L = 1e4 so that dT = 0 gives a finite Nu.
POPIEL_CHURCHILL_RA_FLOOR = 1.0e4



def _churchill_chu_prandtl(Pr: np.ndarray, power: float) -> np.ndarray:
    return (1.0 + (0.492 / Pr) ** (9.0 / 16.0)) ** power


def nusselt_vertical_plate_churchill_chu(Ra: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Churchill–Chu, isothermal vertical plate, all Ra (average Nu).

    .. math::
        Nu_L = \left\{0.825 + \frac{0.387\,Ra_L^{1/6}}
        {\left[1 + (0.492/Pr)^{9/16}\right]^{8/27}}\right\}^2

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on the height L [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L = h L / k [-].

    Notes
    -----
    Validity: 10^-1 <= Ra_L <= 10^12, all Pr. Applies to a vertical cylinder
    only if D/L >= 35 / Gr_L^(1/4) (Incropera eq. 9.33); otherwise use
    :func:`nusselt_vertical_cylinder_popiel_churchill`. Tag [S ✓ht, ✓code]
    (``ht.conv_free_immersed.Nu_vertical_plate_Churchill``).

    References
    ----------
    S. W. Churchill, H. H. S. Chu, Int. J. Heat Mass Transfer 18 (1975)
    1323–1329; Incropera et al., 6th ed., eq. 9.26.

    Examples
    --------
    Incropera et al., 6th ed., Example 9.2 (a 0.71 m high glass-door
    firescreen at 232 °C in air at 23 °C, Ra_L = 1.813e9, Pr = 0.69,
    k = 0.0338 W/m K): Nu_L = 147, h = 7.0 W/m²K.

    >>> Nu = nusselt_vertical_plate_churchill_chu(1.813e9, 0.69)
    >>> round(float(Nu)), round(float(Nu * 0.0338 / 0.71), 1)
    (147, 7.0)
    """
    Ra, Pr = as_array(Ra), as_array(Pr)
    if check:
        func = "nusselt_vertical_plate_churchill_chu"
        require_nonnegative(func, "Ra", Ra)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Ra": Ra})
    term = 0.825 + 0.387 * Ra ** (1.0 / 6.0) / _churchill_chu_prandtl(Pr, 8.0 / 27.0)
    return result(term * term)


def nusselt_vertical_plate_churchill_chu_laminar(
    Ra: ArrayLike, Pr: ArrayLike, *, check: bool = True
) -> Any:
    r"""Churchill–Chu, isothermal vertical plate, laminar form (average Nu).

    .. math::
        Nu_L = 0.68 + \frac{0.670\,Ra_L^{1/4}}{\left[1 + (0.492/Pr)^{9/16}\right]^{4/9}}

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on the height L [-], >= 0.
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
    Validity: 10^-1 <= Ra_L <= 10^9 (laminar), all Pr; slightly more
    accurate than the all-Ra form there. Tag [S ✓code].

    References
    ----------
    S. W. Churchill, H. H. S. Chu, Int. J. Heat Mass Transfer 18 (1975)
    1323–1329; Incropera et al., 6th ed., eq. 9.27.

    Examples
    --------
    Incropera et al., 6th ed., Example 9.3 (the 0.3 m high sides of the
    heating duct, Ra_L = 7.06e7, Pr = 0.71, k = 0.0265 W/m K):
    h_s = 4.2 W/m²K.

    >>> Ra = 9.8 * (1 / 303) * 30 * 0.3**3 / (16.2e-6 * 22.9e-6)
    >>> round(float(nusselt_vertical_plate_churchill_chu_laminar(Ra, 0.71) * 0.0265 / 0.3), 1)
    4.2
    """
    Ra, Pr = as_array(Ra), as_array(Pr)
    if check:
        func = "nusselt_vertical_plate_churchill_chu_laminar"
        require_nonnegative(func, "Ra", Ra)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Ra": Ra})
    return result(0.68 + 0.670 * Ra**0.25 / _churchill_chu_prandtl(Pr, 4.0 / 9.0))


def nusselt_vertical_cylinder_popiel_churchill(
    Ra: ArrayLike, Pr: ArrayLike, L: ArrayLike, D: ArrayLike, *, check: bool = True
) -> Any:
    r"""Popiel–Churchill, isothermal vertical (slender) cylinder, laminar (average Nu).

    .. math::
        \frac{Nu_L}{Nu_{L,fp}} = 1 + B\left[32^{0.5}\,Gr_L^{-1/4}\,\frac{L}{D}\right]^C

    .. math::
        B = 0.0571322 + 0.20305\,Pr^{-0.43}, \qquad
        C = 0.9165 - 0.0043\,Pr^{0.5} + 0.01333 \ln Pr + 0.0004809 / Pr

    with Gr_L = Ra_L / Pr and Nu_L,fp the Churchill–Chu vertical plate value
    (:func:`nusselt_vertical_plate_churchill_chu`).

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on the height L [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    L : float or array_like
        Cylinder height [m], > 0.
    D : float or array_like
        Cylinder diameter [m], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L = h L / k [-], based on the height.

    Notes
    -----
    Validity: 0.01 < Pr < 100 [S, ht docstring], laminar 10^4 <= Ra_L <= 10^9
    and L/D <= 60 [U: the ranges of the Popiel (2008) review, quoted from
    memory]. Use it where the thin-cylinder criterion D/L >= 35 Gr_L^(-1/4)
    fails (the reference damper: D/L = 0.134 < 0.272). Below Ra_L = 10^4 the
    thin-cylinder factor, which diverges as Gr -> 0, is evaluated at
    Ra_L = :data:`POPIEL_CHURCHILL_RA_FLOOR` (continuous, and finite at
    ΔT = 0). Tag [S ✓ht]
    (``ht.conv_free_immersed.Nu_vertical_cylinder_Popiel_Churchill``, whose
    docstring notes that two secondary sources print 32^2 for 32^0.5).

    References
    ----------
    C. O. Popiel, J. Wojtkowiak, K. Bober, Exp. Therm. Fluid Sci. 32 (2007)
    607–613; C. O. Popiel, Heat Transfer Eng. 29 (2008) 521–536.

    Examples
    --------
    The ``ht`` documentation example
    Nu_vertical_cylinder_Popiel_Churchill(Pr=0.7, Gr=1E10, L=2.5, D=1) = 228.898
    (check=False: Ra = 7e9 is beyond the laminar range):

    >>> Nu = nusselt_vertical_cylinder_popiel_churchill(0.7e10, 0.7, 2.5, 1.0, check=False)
    >>> round(float(Nu), 3)
    228.898

    docs/data.md §1.6 [C], the reference damper's reserve tube (T_s =
    80 °C, T_inf = 25 °C, L = 0.38 m, D = 0.051 m) in still air: h = 6.1 W/m²K.

    >>> from correlations.properties import air_kinematic_viscosity, air_prandtl, air_conductivity
    >>> Tf = (353.15 + 298.15) / 2
    >>> Pr = air_prandtl(Tf)
    >>> Ra = 9.80665 / Tf * 55.0 * 0.38**3 / air_kinematic_viscosity(Tf) ** 2 * Pr
    >>> Nu = nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, 0.38, 0.051)
    >>> round(float(Nu * air_conductivity(Tf) / 0.38), 1)
    6.1
    """
    Ra, Pr, L, D = as_array(Ra), as_array(Pr), as_array(L), as_array(D)
    func = "nusselt_vertical_cylinder_popiel_churchill"
    if check:
        require_nonnegative(func, "Ra", Ra)
        require_positive(func, "Pr", Pr)
        require_positive(func, "L", L)
        require_positive(func, "D", D)
        check_validity(func, VALIDITY[func], {"Ra": Ra, "Pr": Pr, "L/D": L / D})
    term = 0.825 + 0.387 * Ra ** (1.0 / 6.0) / _churchill_chu_prandtl(Pr, 8.0 / 27.0)
    nu_plate = term * term
    B = 0.0571322 + 0.20305 * Pr**-0.43
    C = 0.9165 - 0.0043 * np.sqrt(Pr) + 0.01333 * np.log(Pr) + 0.0004809 / Pr
    Gr = np.maximum(Ra, POPIEL_CHURCHILL_RA_FLOOR) / Pr
    return result(nu_plate * (1.0 + B * (np.sqrt(32.0) * Gr**-0.25 * L / D) ** C))


def nusselt_vertical_cylinder_mcadams(Ra: ArrayLike, *, check: bool = True) -> Any:
    r"""McAdams, vertical cylinder (or plate) in free convection, simple power laws.

    .. math::
        Nu_L = 0.59\,Ra_L^{1/4} \quad (10^4 \le Ra_L \le 10^9), \qquad
        Nu_L = 0.13\,Ra_L^{1/3} \quad (10^9 < Ra_L \le 10^{12})

    Parameters
    ----------
    Ra : float or array_like
        Rayleigh number based on the height L [-], >= 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_L [-].

    Notes
    -----
    Validity: 10^4 <= Ra_L <= 10^12; switch at Ra_L = 10^9 (laminar form up
    to and including it, as ``ht``). No thin-cylinder correction. Tag
    [S ✓ht] (``Nu_vertical_cylinder_McAdams_Weiss_Saunders``).

    References
    ----------
    W. H. McAdams, *Heat Transmission*, 3rd ed., McGraw-Hill 1954, as given in
    Incropera et al., 6th ed., Table 9.1 (docs/data.md §1.6).

    Examples
    --------
    docs/data.md §1.6 [C], the reference damper's reserve tube in still
    air (Ra_L = 1.94e8, k = 0.0282 W/m K, L = 0.38 m): h = 5.2 W/m²K.

    >>> round(float(nusselt_vertical_cylinder_mcadams(1.94e8) * 0.0282 / 0.38), 1)
    5.2
    """
    Ra = as_array(Ra)
    if check:
        func = "nusselt_vertical_cylinder_mcadams"
        require_nonnegative(func, "Ra", Ra)
        check_validity(func, VALIDITY[func], {"Ra": Ra})
    return result(np.where(Ra <= 1.0e9, 0.59 * Ra**0.25, 0.13 * np.cbrt(Ra)))
