"""Air at 1 atm: Sutherland's laws, ideal gas, linear c_p.

Temperatures in kelvin, SI units. Sources (docs/data.md §3; tags as there):
Sutherland's laws [T] (F. M. White, *Viscous Fluid Flow*, 2nd ed.,
McGraw-Hill 1991, Tables 1-2 and 1-3), ideal gas, linear c_p [T]; within
2 % of CoolProp 250–450 K (docs/data.md §3, tested).
"""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, require_positive, result
from .constants import GAS_CONSTANT_AIR_DRY, STANDARD_ATMOSPHERE, _check_T, _sutherland

__all__ = [
    "VALIDITY",
    "air_density",
    "air_dynamic_viscosity",
    "air_kinematic_viscosity",
    "air_conductivity",
    "air_specific_heat",
    "air_prandtl",
    "air_expansion_coefficient",
]

#: Validity ranges {property: {variable: (lo, hi)}}, closed intervals, T in K.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    # Sutherland's laws, White (1991) Tables 1-2/1-3: about ±2 % over these
    # ranges [U: ranges recalled, not retrieved]; checked against CoolProp
    # 250–450 K in the tests.
    "air_dynamic_viscosity": {"T": (170.0, 1900.0)},
    "air_conductivity": {"T": (170.0, 1700.0)},
    # c_p = 1005 + 0.1 (T - 300): ±0.5 % over 250–450 K (docs/data.md §3).
    "air_specific_heat": {"T": (250.0, 450.0)},
}


def air_density(T: ArrayLike, p: ArrayLike = STANDARD_ATMOSPHERE, *, check: bool = True) -> Any:
    """Air density, ideal gas ρ = p / (R T) with R = 287.05 J/(kg K) [kg/m³].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    p : float or array_like
        Pressure [Pa], > 0; default 101325.
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        ρ [kg/m³].

    References
    ----------
    docs/data.md §3 [T]; within 0.1 % of CoolProp at 1 atm, 250–450 K.

    Examples
    --------
    docs/data.md §3 (CoolProp): 1.1770 kg/m³ at 300 K.

    >>> round(float(air_density(300.0)), 3)
    1.177
    """
    T, p = as_array(T), as_array(p)
    if check:
        _check_T("air_density", T)
        require_positive("air_density", "p", p)
    return result(p / (GAS_CONSTANT_AIR_DRY * T))


def air_dynamic_viscosity(T: ArrayLike, *, check: bool = True) -> Any:
    """Air viscosity, Sutherland: μ = μ₀ (T/T₀)^1.5 (T₀ + S)/(T + S) [Pa s].

    μ₀ = 1.716·10⁻⁵ Pa s, T₀ = 273.15 K, S = 110.4 K.

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad inputs, warn outside 170–1900 K.

    Returns
    -------
    float or ndarray
        μ [Pa s].

    References
    ----------
    W. Sutherland, Phil. Mag. 36 (1893) 507; F. M. White, *Viscous Fluid
    Flow*, 2nd ed., 1991, Table 1-2 [T]; docs/data.md §3 (within 0.5 % of
    CoolProp 250–450 K).

    Examples
    --------
    docs/data.md §3 [C]: 1.846·10⁻⁵ Pa s at 300 K.

    >>> round(float(air_dynamic_viscosity(300.0)) * 1e5, 3)
    1.846
    """
    T = as_array(T)
    if check:
        _check_T("air_dynamic_viscosity", T)
        check_validity("air_dynamic_viscosity", VALIDITY["air_dynamic_viscosity"], {"T": T})
    return result(_sutherland(T, 1.716e-5, 273.15, 110.4))


def air_kinematic_viscosity(
    T: ArrayLike, p: ArrayLike = STANDARD_ATMOSPHERE, *, check: bool = True
) -> Any:
    """Air kinematic viscosity ν = μ(T) / ρ(T, p) [m²/s].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    p : float or array_like
        Pressure [Pa], > 0; default 101325.
    check : bool
        Raise ValueError for bad inputs; warn as :func:`air_dynamic_viscosity`.

    Returns
    -------
    float or ndarray
        ν [m²/s].

    Examples
    --------
    docs/data.md §3 (CoolProp): 15.75·10⁻⁶ m²/s at 300 K.

    >>> round(float(air_kinematic_viscosity(300.0)) * 1e6, 2)
    15.69
    """
    return result(
        as_array(air_dynamic_viscosity(T, check=check)) / as_array(air_density(T, p, check=check))
    )


def air_conductivity(T: ArrayLike, *, check: bool = True) -> Any:
    """Air conductivity, Sutherland form: k = 0.0241 (T/273.15)^1.5 (273.15 + 194)/(T + 194) [W/(m K)].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad inputs, warn outside 170–1700 K.

    Returns
    -------
    float or ndarray
        k [W/(m K)].

    References
    ----------
    F. M. White, *Viscous Fluid Flow*, 2nd ed., 1991, Table 1-3 (k₀ = 0.0241,
    S = 194 K) [T]; docs/data.md §3 (within 1.6 % of CoolProp 250–450 K).

    Examples
    --------
    docs/data.md §3 (CoolProp): 26.38·10⁻³ W/m K at 300 K.

    >>> round(float(air_conductivity(300.0)) * 1e3, 2)
    26.23
    """
    T = as_array(T)
    if check:
        _check_T("air_conductivity", T)
        check_validity("air_conductivity", VALIDITY["air_conductivity"], {"T": T})
    return result(_sutherland(T, 0.0241, 273.15, 194.0))


def air_specific_heat(T: ArrayLike, *, check: bool = True) -> Any:
    """Air specific heat at constant pressure, c_p = 1005 + 0.1 (T − 300) [J/(kg K)].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad inputs, warn outside 250–450 K.

    Returns
    -------
    float or ndarray
        c_p [J/(kg K)]; c_v = c_p − R for the gas equation (docs/model.md §5).

    References
    ----------
    docs/data.md §3 [T] (±0.5 % of CoolProp over 250–450 K).

    Examples
    --------
    docs/data.md §3 (CoolProp): 1014.1 J/kg K at 400 K.

    >>> float(air_specific_heat(400.0))
    1015.0
    """
    T = as_array(T)
    if check:
        _check_T("air_specific_heat", T)
        check_validity("air_specific_heat", VALIDITY["air_specific_heat"], {"T": T})
    return result(1005.0 + 0.1 * (T - 300.0))


def air_prandtl(T: ArrayLike, *, check: bool = True) -> Any:
    """Air Prandtl number μ c_p / k [-] from the closed forms above.

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad T; warn where μ, c_p or k do.

    Returns
    -------
    float or ndarray
        Pr [-]; within 2 % of CoolProp over 250–450 K (−1.8 % at 450 K).

    Examples
    --------
    docs/data.md §3 (CoolProp): 0.707 at 300 K.

    >>> round(float(air_prandtl(300.0)), 3)
    0.707
    """
    mu = as_array(air_dynamic_viscosity(T, check=check))
    cp = as_array(air_specific_heat(T, check=check))
    return result(mu * cp / as_array(air_conductivity(T, check=check)))


def air_expansion_coefficient(T: ArrayLike, *, check: bool = True) -> Any:
    """Volumetric expansion coefficient of an ideal gas, β = 1/T [1/K].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0 (the film temperature in free convection).
    check : bool
        Raise ValueError for bad T.

    Returns
    -------
    float or ndarray
        β [1/K].

    Examples
    --------
    >>> round(float(air_expansion_coefficient(325.65)), 6)
    0.003071
    """
    T = as_array(T)
    if check:
        _check_T("air_expansion_coefficient", T)
    return result(1.0 / T)
