"""Dimensionless groups of convective heat transfer.

Definitions (Incropera, DeWitt, Bergman & Lavine, *Fundamentals of Heat and
Mass Transfer*, 6th ed., Wiley 2007, ch. 6 and 9; docs/data.md §1):

    Re = V L / nu,   Pr = c_p mu / k,   Gr = g beta |dT| L^3 / nu^2,
    Ra = Gr Pr,      Nu = h L / k.

All functions accept floats or numpy arrays (broadcasting) and return float64.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, require_finite, require_nonnegative, require_positive, result

__all__ = [
    "STANDARD_GRAVITY",
    "reynolds",
    "prandtl",
    "grashof",
    "rayleigh",
    "nusselt_to_h",
]

#: Standard acceleration of gravity [m/s^2] (CGPM 1901, exact).
STANDARD_GRAVITY = 9.80665


def reynolds(v: ArrayLike, L: ArrayLike, nu: ArrayLike, *, check: bool = True) -> Any:
    r"""Reynolds number :math:`Re = |V| L / \nu`.

    Parameters
    ----------
    v : float or array_like
        Velocity [m/s]. Its sign is dropped (the stroke velocity ẋ may be
        passed directly).
    L : float or array_like
        Characteristic length [m], > 0.
    nu : float or array_like
        Kinematic viscosity [m²/s], > 0.
    check : bool
        Raise ValueError for non-finite or non-positive L, nu, non-finite v.

    Returns
    -------
    float or ndarray
        Re [-].

    References
    ----------
    Incropera et al., 6th ed., eq. 6.41.

    Examples
    --------
    Incropera et al., 6th ed., Example 7.4: air at 10 m/s across a 12.7 mm
    cylinder, nu = 20.92e-6 m²/s, gives Re_D = 6071.

    >>> round(float(reynolds(10.0, 0.0127, 20.92e-6)))
    6071
    """
    v, L, nu = as_array(v), as_array(L), as_array(nu)
    if check:
        require_finite("reynolds", "v", v)
        require_positive("reynolds", "L", L)
        require_positive("reynolds", "nu", nu)
    return result(np.abs(v) * L / nu)


def prandtl(cp: ArrayLike, mu: ArrayLike, k: ArrayLike, *, check: bool = True) -> Any:
    r"""Prandtl number :math:`Pr = c_p \mu / k`.

    Parameters
    ----------
    cp : float or array_like
        Specific heat at constant pressure [J/(kg K)], > 0.
    mu : float or array_like
        Dynamic viscosity [Pa s], > 0.
    k : float or array_like
        Thermal conductivity [W/(m K)], > 0.
    check : bool
        Raise ValueError for non-finite or non-positive inputs.

    Returns
    -------
    float or ndarray
        Pr [-].

    References
    ----------
    Incropera et al., 6th ed., eq. 6.42.

    Examples
    --------
    Air at 300 K (docs/data.md §3, CoolProp): c_p = 1006.4, mu = 185.4e-7,
    k = 26.38e-3 gives Pr = 0.707.

    >>> round(float(prandtl(1006.4, 185.4e-7, 26.38e-3)), 3)
    0.707
    """
    cp, mu, k = as_array(cp), as_array(mu), as_array(k)
    if check:
        require_positive("prandtl", "cp", cp)
        require_positive("prandtl", "mu", mu)
        require_positive("prandtl", "k", k)
    return result(cp * mu / k)


def grashof(
    beta: ArrayLike,
    dT: ArrayLike,
    L: ArrayLike,
    nu: ArrayLike,
    g: ArrayLike = STANDARD_GRAVITY,
    *,
    check: bool = True,
) -> Any:
    r"""Grashof number :math:`Gr = g \beta |\Delta T| L^3 / \nu^2`.

    Parameters
    ----------
    beta : float or array_like
        Volumetric expansion coefficient [1/K], >= 0 (1/T_f for an ideal gas).
    dT : float or array_like
        Temperature difference T_s - T_inf [K]. Its sign is dropped: the
        direction of the buoyant flow enters through the choice of
        correlation (e.g. :func:`nusselt_horizontal_plate`).
    L : float or array_like
        Characteristic length [m], > 0.
    nu : float or array_like
        Kinematic viscosity [m²/s], > 0.
    g : float or array_like
        Acceleration of gravity [m/s²], default 9.80665.
    check : bool
        Raise ValueError for non-finite inputs, negative beta, non-positive
        L, nu or g.

    Returns
    -------
    float or ndarray
        Gr [-].

    References
    ----------
    Incropera et al., 6th ed., eq. 9.12.

    Examples
    --------
    The reference damper's reserve tube (docs/data.md §1.6 [C]):
    T_s = 80 °C, T_inf = 25 °C, L = 0.38 m, air at T_f = 325.65 K with
    nu = 18.13e-6 m²/s gives Gr = 2.7e8 (2.76e8 before rounding down).

    >>> float(f"{grashof(1 / 325.65, 55.0, 0.38, 18.13e-6):.3g}")
    276000000.0
    """
    beta, dT, L, nu, g = as_array(beta), as_array(dT), as_array(L), as_array(nu), as_array(g)
    if check:
        require_nonnegative("grashof", "beta", beta)
        require_finite("grashof", "dT", dT)
        require_positive("grashof", "L", L)
        require_positive("grashof", "nu", nu)
        require_positive("grashof", "g", g)
    return result(g * beta * np.abs(dT) * L**3 / nu**2)


def rayleigh(Gr: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Rayleigh number :math:`Ra = Gr\,Pr`.

    Parameters
    ----------
    Gr : float or array_like
        Grashof number [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for negative Gr or non-positive Pr.

    Returns
    -------
    float or ndarray
        Ra [-].

    References
    ----------
    Incropera et al., 6th ed., eq. 9.25.

    Examples
    --------
    Incropera et al., 6th ed., Example 9.2: Gr = 2.63e9, Pr = 0.69 gives
    Ra = 1.81e9.

    >>> float(f"{rayleigh(2.63e9, 0.69):.3g}")
    1810000000.0
    """
    Gr, Pr = as_array(Gr), as_array(Pr)
    if check:
        require_nonnegative("rayleigh", "Gr", Gr)
        require_positive("rayleigh", "Pr", Pr)
    return result(Gr * Pr)


def nusselt_to_h(Nu: ArrayLike, k: ArrayLike, L: ArrayLike, *, check: bool = True) -> Any:
    r"""Heat transfer coefficient from a Nusselt number, :math:`h = Nu\,k / L`.

    Parameters
    ----------
    Nu : float or array_like
        Nusselt number [-], >= 0.
    k : float or array_like
        Fluid thermal conductivity [W/(m K)], > 0.
    L : float or array_like
        The characteristic length the Nusselt number is based on [m], > 0.
    check : bool
        Raise ValueError for negative Nu or non-positive k, L.

    Returns
    -------
    float or ndarray
        h [W/(m² K)].

    References
    ----------
    Incropera et al., 6th ed., eq. 6.50.

    Examples
    --------
    Incropera et al., 6th ed., Example 7.4: Nu_D = 40.6, k = 0.030 W/m K,
    D = 12.7 mm gives h = 96.0 W/m²K (95.9 from the rounded Nu).

    >>> round(float(nusselt_to_h(40.6, 0.030, 0.0127)), 1)
    95.9
    """
    Nu, k, L = as_array(Nu), as_array(k), as_array(L)
    if check:
        require_nonnegative("nusselt_to_h", "Nu", Nu)
        require_positive("nusselt_to_h", "k", k)
        require_positive("nusselt_to_h", "L", L)
    return result(Nu * k / L)
