"""Laminar forced convection in circular tubes: fully developed and developing (entry) flow.

Used for the oil in the pressure-tube bore (bump chamber, D = D_pt,i),
docs/model.md §7. All Nusselt numbers are averages over the tube length L,
based on the diameter D, with properties at the mean bulk temperature
(docs/data.md §1).

Equation and table numbers: Incropera et al., 6th ed., ch. 8, as quoted in
docs/data.md §1.1–1.2 [T] (full reference: :mod:`correlations.internal`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import INF, as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "nusselt_laminar_tube_constant_wall_temperature",
    "nusselt_laminar_tube_constant_heat_flux",
    "nusselt_laminar_entry_hausen",
    "nusselt_laminar_entry_sieder_tate",
    "nusselt_laminar_entry_baehr_stephan",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_laminar_tube_constant_wall_temperature": {},
    "nusselt_laminar_tube_constant_heat_flux": {},
    "nusselt_laminar_entry_hausen": {"Re": (0.0, 2300.0)},
    "nusselt_laminar_entry_sieder_tate": {
        "Re": (0.0, 2300.0),
        "Pr": (0.48, 16700.0),
        "mu_ratio": (0.0044, 9.75),
        "Gz^(1/3) mu_ratio^0.14": (2.0, INF),
    },
    "nusselt_laminar_entry_baehr_stephan": {"Re": (0.0, 2300.0)},
}


def _graetz(Re: np.ndarray, Pr: np.ndarray, L: np.ndarray, D: np.ndarray) -> np.ndarray:
    return D / L * Re * Pr


def _check_entry(func: str, Re, Pr, L, D) -> None:
    require_nonnegative(func, "Re", Re)
    require_positive(func, "Pr", Pr)
    require_positive(func, "L", L)
    require_positive(func, "D", D)


def nusselt_laminar_tube_constant_wall_temperature(*, check: bool = True) -> float:
    r"""Fully developed laminar flow in a circular tube, uniform wall temperature: Nu_D = 3.66.

    Parameters
    ----------
    check : bool
        Accepted for a uniform signature; there is nothing to check.

    Returns
    -------
    float
        Nu_D = 3.66 [-], based on the diameter.

    Notes
    -----
    Validity: Re_D < 2300, hydrodynamically and thermally fully developed,
    uniform T_s. Tag [T] ✓ht (``ht.conv_internal.laminar_T_const``).

    References
    ----------
    Incropera et al., 6th ed., eq. 8.55.

    Examples
    --------
    >>> nusselt_laminar_tube_constant_wall_temperature()
    3.66
    """
    return 3.66


def nusselt_laminar_tube_constant_heat_flux(*, check: bool = True) -> float:
    r"""Fully developed laminar flow in a circular tube, uniform heat flux: Nu_D = 48/11 = 4.364.

    Parameters
    ----------
    check : bool
        Accepted for a uniform signature; there is nothing to check.

    Returns
    -------
    float
        Nu_D = 48/11 [-], based on the diameter.

    Notes
    -----
    Validity: Re_D < 2300, fully developed, uniform q''. Tag [T] ✓ht
    (``ht.conv_internal.laminar_Q_const``).

    References
    ----------
    Incropera et al., 6th ed., eq. 8.53.

    Examples
    --------
    >>> round(nusselt_laminar_tube_constant_heat_flux(), 3)
    4.364
    """
    return 48.0 / 11.0


def nusselt_laminar_entry_hausen(
    Re: ArrayLike, Pr: ArrayLike, L: ArrayLike, D: ArrayLike, *, check: bool = True
) -> Any:
    r"""Hausen, laminar thermal entry length, uniform wall temperature (average Nu).

    .. math::
        Nu_D = 3.66 + \frac{0.0668\,Gz_D}{1 + 0.04\,Gz_D^{2/3}}, \qquad
        Gz_D = \frac{D}{L} Re_D Pr

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    L : float or array_like
        Tube length [m], > 0.
    D : float or array_like
        (Hydraulic) diameter [m], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Average Nu_D [-].

    Notes
    -----
    Validity: laminar, Re_D <= 2300; thermally developing, hydrodynamically
    developed flow; also valid for a developing velocity profile when
    Pr ≳ 5 (the damper oil: Pr = 50–1000). Tends to 3.66 as L/D -> infinity
    (and at Re = 0). Tag [T] ✓ht (``laminar_entry_thermal_Hausen``).

    References
    ----------
    H. Hausen, Z. VDI Beih. Verfahrenstech. 4 (1943) 91–98; Incropera et al.,
    6th ed., §8.4.2, eq. 8.57.

    Examples
    --------
    The ``ht`` documentation example, laminar_entry_thermal_Hausen(Re=100000,
    Pr=1.1, L=5, Di=.5) = 39.0135 (Re is outside the laminar range, hence
    check=False):

    >>> round(float(nusselt_laminar_entry_hausen(1e5, 1.1, 5.0, 0.5, check=False)), 4)
    39.0135

    A long tube recovers the fully developed value:

    >>> round(float(nusselt_laminar_entry_hausen(100.0, 0.7, 1e4, 0.01)), 2)
    3.66
    """
    Re, Pr, L, D = as_array(Re), as_array(Pr), as_array(L), as_array(D)
    if check:
        _check_entry("nusselt_laminar_entry_hausen", Re, Pr, L, D)
        check_validity(
            "nusselt_laminar_entry_hausen", VALIDITY["nusselt_laminar_entry_hausen"], {"Re": Re}
        )
    Gz = _graetz(Re, Pr, L, D)
    return result(3.66 + 0.0668 * Gz / (1.0 + 0.04 * Gz ** (2.0 / 3.0)))


def nusselt_laminar_entry_sieder_tate(
    Re: ArrayLike,
    Pr: ArrayLike,
    L: ArrayLike,
    D: ArrayLike,
    mu_ratio: ArrayLike = 1.0,
    *,
    check: bool = True,
) -> Any:
    r"""Sieder–Tate, laminar combined (thermal and hydrodynamic) entry, uniform wall temperature.

    .. math::
        Nu_D = 1.86\,Gz_D^{1/3} \left(\frac{\mu}{\mu_s}\right)^{0.14}, \qquad
        Gz_D = \frac{D}{L} Re_D Pr

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    L : float or array_like
        Tube length [m], > 0.
    D : float or array_like
        (Hydraulic) diameter [m], > 0.
    mu_ratio : float or array_like
        mu(T_m) / mu(T_s), bulk over wall viscosity [-], > 0; default 1.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Average Nu_D [-].

    Notes
    -----
    Validity (docs/data.md §1.1, Incropera 6th ed.): Re_D <= 2300,
    0.48 < Pr < 16 700, 0.0044 < mu/mu_s < 9.75, and (Whitaker, as quoted by
    Incropera) Gz_D^(1/3) (mu/mu_s)^0.14 >= 2; below that the correlation
    falls under the fully developed value and Nu_D = 3.66 should be used.
    Tag [T] ✓ht (``laminar_entry_Seider_Tate``). Incropera's 7th edition
    replaces it by :func:`nusselt_laminar_entry_baehr_stephan`.

    References
    ----------
    E. N. Sieder, G. E. Tate, Ind. Eng. Chem. 28 (1936) 1429–1435;
    Incropera et al., 6th ed., §8.4.3.

    Examples
    --------
    The ``ht`` documentation example, laminar_entry_Seider_Tate(Re=100000,
    Pr=1.1, L=5, Di=.5) = 41.3660 (Re outside the laminar range, hence
    check=False):

    >>> round(float(nusselt_laminar_entry_sieder_tate(1e5, 1.1, 5.0, 0.5, check=False)), 4)
    41.366
    """
    Re, Pr, L, D, mu_ratio = as_array(Re), as_array(Pr), as_array(L), as_array(D), as_array(mu_ratio)
    func = "nusselt_laminar_entry_sieder_tate"
    if check:
        _check_entry(func, Re, Pr, L, D)
        require_positive(func, "mu_ratio", mu_ratio)
    nu = 1.86 * _graetz(Re, Pr, L, D) ** (1.0 / 3.0) * mu_ratio**0.14
    if check:
        check_validity(
            func,
            VALIDITY[func],
            {"Re": Re, "Pr": Pr, "mu_ratio": mu_ratio, "Gz^(1/3) mu_ratio^0.14": nu / 1.86},
        )
    return result(nu)


def nusselt_laminar_entry_baehr_stephan(
    Re: ArrayLike, Pr: ArrayLike, L: ArrayLike, D: ArrayLike, *, check: bool = True
) -> Any:
    r"""Baehr–Stephan, laminar combined entry, uniform wall temperature (average Nu).

    .. math::
        Nu_D = \frac{\dfrac{3.657}{\tanh\left(2.264\,Gz_D^{-1/3} + 1.7\,Gz_D^{-2/3}\right)}
        + 0.0499\,Gz_D \tanh\left(Gz_D^{-1}\right)}
        {\tanh\left(2.432\,Pr^{1/6} Gz_D^{-1/6}\right)}

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    L : float or array_like
        Tube length [m], > 0.
    D : float or array_like
        (Hydraulic) diameter [m], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Average Nu_D [-].

    Notes
    -----
    Validity: laminar (Re_D <= 2300), uniform T_s, all Pr; Incropera's 7th
    edition replacement of Sieder–Tate. Tends to 3.657 as Gz -> 0 (long tube,
    or Re = 0, evaluated as that limit). Tag [T] ✓ht
    (``laminar_entry_Baehr_Stephan``).

    References
    ----------
    H. D. Baehr, K. Stephan, *Heat and Mass Transfer*, Springer; Incropera et
    al., 7th ed. (2011), eq. 8.58.

    Examples
    --------
    The ``ht`` documentation example, laminar_entry_Baehr_Stephan(Re=100000,
    Pr=1.1, L=5, Di=.5) = 72.6540 (check=False: Re outside the laminar range):

    >>> round(float(nusselt_laminar_entry_baehr_stephan(1e5, 1.1, 5.0, 0.5, check=False)), 4)
    72.654

    The long-tube limit:

    >>> round(float(nusselt_laminar_entry_baehr_stephan(0.0, 100.0, 1.0, 0.01)), 3)
    3.657
    """
    Re, Pr, L, D = as_array(Re), as_array(Pr), as_array(L), as_array(D)
    if check:
        func = "nusselt_laminar_entry_baehr_stephan"
        _check_entry(func, Re, Pr, L, D)
        check_validity(func, VALIDITY[func], {"Re": Re})
    # Gz = 0 is the long-tube limit; the smallest normal float keeps every
    # power finite (tiny**(-2/3) ~ 1e205) and gives that limit exactly.
    Gz = np.maximum(_graetz(Re, Pr, L, D), np.finfo(np.float64).tiny)
    num = 3.657 / np.tanh(2.264 * Gz ** (-1.0 / 3.0) + 1.7 * Gz ** (-2.0 / 3.0))
    num = num + 0.0499 * Gz * np.tanh(1.0 / Gz)
    return result(num / np.tanh(2.432 * Pr ** (1.0 / 6.0) * Gz ** (-1.0 / 6.0)))
