"""The nitrogen gas charge: Sutherland's laws with White's N₂ constants, ideal gas.

Temperatures in kelvin, SI units. Sources (docs/data.md §3–§4; tags as
there): Sutherland's laws with White's N₂ constants [T/U], c_p = 1040
J/kg K [C].
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, require_positive, result
from .constants import GAS_CONSTANT_NITROGEN, _check_T, _sutherland

__all__ = [
    "VALIDITY",
    "nitrogen_density",
    "nitrogen_dynamic_viscosity",
    "nitrogen_kinematic_viscosity",
    "nitrogen_conductivity",
    "nitrogen_specific_heat",
    "nitrogen_prandtl",
]

#: Validity ranges {property: {variable: (lo, hi)}}, closed intervals, T in K.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nitrogen_dynamic_viscosity": {"T": (100.0, 1500.0)},
    "nitrogen_conductivity": {"T": (100.0, 1500.0)},
    # constant c_p within 1 % over 250–450 K (Incropera Table A.4, N₂).
    "nitrogen_specific_heat": {"T": (250.0, 450.0)},
}


def nitrogen_density(T: ArrayLike, p: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen density, ideal gas ρ = p / (R T) with R = 296.8 J/(kg K) [kg/m³].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    p : float or array_like
        Absolute pressure [Pa], > 0 (the gas charge: 0.6–2 MPa).
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        ρ [kg/m³].

    Examples
    --------
    docs/data.md §3 [C] (CoolProp): 5.72 kg/m³ at 6 bar, 80 °C.

    >>> round(float(nitrogen_density(353.15, 6e5)), 2)
    5.72
    """
    T, p = as_array(T), as_array(p)
    if check:
        _check_T("nitrogen_density", T)
        require_positive("nitrogen_density", "p", p)
    return result(p / (GAS_CONSTANT_NITROGEN * T))


def nitrogen_dynamic_viscosity(T: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen viscosity, Sutherland: μ₀ = 1.663·10⁻⁵ Pa s, T₀ = 273.15 K, S = 107 K [Pa s].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad T, warn outside 100–1500 K [U].

    Returns
    -------
    float or ndarray
        μ [Pa s].

    References
    ----------
    F. M. White, *Viscous Fluid Flow*, 2nd ed., 1991, Table 1-2 (T₀ = 273 K
    there; the 0.15 K shift changes μ by < 0.1 %) [T/U]. Dilute-gas value:
    at 6 bar the pressure effect is < 1 %.

    Examples
    --------
    Incropera et al., 6th ed., Table A.4 (N₂): 178.2·10⁻⁷ Pa s at 300 K.

    >>> round(float(nitrogen_dynamic_viscosity(300.0)) * 1e7, 1)
    178.8
    """
    T = as_array(T)
    if check:
        _check_T("nitrogen_dynamic_viscosity", T)
        check_validity(
            "nitrogen_dynamic_viscosity", VALIDITY["nitrogen_dynamic_viscosity"], {"T": T}
        )
    return result(_sutherland(T, 1.663e-5, 273.15, 107.0))


def nitrogen_kinematic_viscosity(T: ArrayLike, p: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen kinematic viscosity ν = μ(T) / ρ(T, p) [m²/s].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    p : float or array_like
        Absolute pressure [Pa], > 0.
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        ν [m²/s].

    Examples
    --------
    >>> round(float(nitrogen_kinematic_viscosity(353.15, 6e5)) * 1e6, 2)
    3.53
    """
    return result(
        as_array(nitrogen_dynamic_viscosity(T, check=check))
        / as_array(nitrogen_density(T, p, check=check))
    )


def nitrogen_conductivity(T: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen conductivity, Sutherland form: k = 0.0242 (T/273.15)^1.5 (273.15 + 150)/(T + 150) [W/(m K)].

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad inputs, warn outside 100–1500 K.

    Returns
    -------
    float or ndarray
        k [W/(m K)] (dilute gas; at 6 bar the pressure effect is < 1 %).

    References
    ----------
    F. M. White, *Viscous Fluid Flow*, 2nd ed., 1991, Table 1-3 (N₂:
    k₀ = 0.0242 W/m K at 273 K, S = 150 K) [T/U]. Check: docs/data.md §3
    [C] (CoolProp) gives 0.0298 W/m K at 6 bar, 80 °C, this fit 0.0299;
    Incropera Table A.4 gives 0.0293 at 350 K and 1 atm, this fit 0.0297.

    Examples
    --------
    >>> round(float(nitrogen_conductivity(353.15)), 4)
    0.0299
    """
    T = as_array(T)
    if check:
        _check_T("nitrogen_conductivity", T)
        check_validity("nitrogen_conductivity", VALIDITY["nitrogen_conductivity"], {"T": T})
    return result(_sutherland(T, 0.0242, 273.15, 150.0))


def nitrogen_specific_heat(T: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen specific heat at constant pressure, 1040 J/(kg K) (constant).

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0 (sets the shape of the result).
    check : bool
        Raise ValueError for bad T, warn outside 250–450 K.

    Returns
    -------
    float or ndarray
        c_p [J/(kg K)]; c_v = c_p − 296.8 for the gas equation (docs/model.md §5).

    References
    ----------
    docs/data.md §4.3 [C] (CoolProp); Incropera et al., Table A.4 gives
    1041–1050 J/kg K over 300–450 K.

    Examples
    --------
    >>> float(nitrogen_specific_heat(353.15))
    1040.0
    """
    T = as_array(T)
    if check:
        _check_T("nitrogen_specific_heat", T)
        check_validity("nitrogen_specific_heat", VALIDITY["nitrogen_specific_heat"], {"T": T})
    return result(np.full(T.shape, 1040.0))


def nitrogen_prandtl(T: ArrayLike, *, check: bool = True) -> Any:
    """Nitrogen Prandtl number μ c_p / k [-] from the closed forms above.

    Parameters
    ----------
    T : float or array_like
        Temperature [K], > 0.
    check : bool
        Raise ValueError for bad T; warn where μ, c_p or k do.

    Returns
    -------
    float or ndarray
        Pr [-] (dilute gas; CoolProp gives 0.713 at 6 bar, 80 °C, this 0.702).

    Examples
    --------
    docs/data.md §3 [C] (CoolProp): 0.713 at 6 bar, 80 °C.

    >>> round(float(nitrogen_prandtl(353.15)), 3)
    0.702
    """
    mu = as_array(nitrogen_dynamic_viscosity(T, check=check))
    cp = as_array(nitrogen_specific_heat(T, check=check))
    return result(mu * cp / as_array(nitrogen_conductivity(T, check=check)))
