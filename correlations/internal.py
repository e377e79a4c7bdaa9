"""Internal forced convection: circular tubes and concentric annuli.

Used for the oil in the pressure-tube bore (bump chamber, D = D_pt,i), in the
rebound-chamber annulus around the rod and in the reserve annulus (D_h =
D_o - D_i), docs/model.md §7. The damper's oil flow is laminar or transitional
(Re ≲ 2000) with Pr = 50–1000 (docs/data.md §1.2), so the laminar-entry
forms matter most; the turbulent ones serve the cross-checks.

All Nusselt numbers are averages over the tube length L, based on the
(hydraulic) diameter, with properties at the bulk mean temperature (the
viscosity ratio of Sieder–Tate at the wall), docs/data.md §1.

References
----------
F. P. Incropera, D. P. DeWitt, T. L. Bergman, A. S. Lavine, *Fundamentals of
Heat and Mass Transfer*, 6th ed., Wiley 2007, ch. 8 (7th ed. 2011 for
Baehr–Stephan). Equation and table numbers are those of the 6th edition as
quoted in docs/data.md §1.1–1.2, tag [T]: verify them in your copy.
The ``ht`` library (C. Bell, 1.2.0) implements the same formulas and is the
test oracle (individual functions, never its ``Nu_conv_internal`` dispatcher,
whose laminar-entry names point at the wrong functions).
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .free import nusselt_vertical_plate_churchill_chu
from ._checks import (
    INF,
    as_array,
    check_validity,
    require_between,
    require_choice,
    require_nonnegative,
    require_positive,
    result,
)

__all__ = [
    "VALIDITY",
    "ANNULUS_TABLE_DIAMETER_RATIO",
    "ANNULUS_TABLE_NU_INNER",
    "ANNULUS_TABLE_NU_OUTER",
    "nusselt_laminar_tube_constant_wall_temperature",
    "nusselt_laminar_tube_constant_heat_flux",
    "nusselt_laminar_entry_hausen",
    "nusselt_laminar_entry_sieder_tate",
    "nusselt_laminar_entry_baehr_stephan",
    "nusselt_turbulent_colburn",
    "nusselt_turbulent_dittus_boelter",
    "nusselt_turbulent_gnielinski",
    "friction_factor_smooth_petukhov",
    "nusselt_laminar_annulus",
    "nusselt_internal_regime",
    "RE_LAMINAR_LIMIT",
    "RE_TURBULENT_ONSET",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals; a value
#: outside gives a CorrelationRangeWarning when check=True. Sources in the
#: docstring of each function.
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
    "nusselt_turbulent_colburn": {"Re": (1.0e4, 1.0e5), "Pr": (0.5, 3.0)},
    "nusselt_turbulent_dittus_boelter": {"Re": (1.0e4, INF), "Pr": (0.6, 160.0)},
    "nusselt_turbulent_gnielinski": {"Re": (3000.0, 5.0e6), "Pr": (0.5, 2000.0)},
    "friction_factor_smooth_petukhov": {"Re": (3000.0, 5.0e6)},
    # the outer-wall column is tabulated over the whole domain [0, 1]
    "nusselt_laminar_annulus": {"diameter_ratio (wall='inner')": (0.05, 1.0)},
    # laminar branch: all Pr (Baehr-Stephan); turbulent branch: Gnielinski's Pr range and Re <= 5e6
    "nusselt_internal_regime": {"Re": (0.0, 5.0e6), "Pr": (0.5, 2000.0)},
}

#: Upper end of the laminar branch of :func:`nusselt_internal_regime` [-].
RE_LAMINAR_LIMIT = 2300.0
#: Lower end of the fully turbulent branch of :func:`nusselt_internal_regime` [-].
RE_TURBULENT_ONSET = 1.0e4

#: Incropera et al., 6th ed., Table 8.2 (also docs/data.md §1.2 [S]):
#: fully developed laminar flow in a concentric annulus, one surface
#: insulated and the other at constant temperature; Nu based on D_h = D_o - D_i.
ANNULUS_TABLE_DIAMETER_RATIO = np.array([0.0, 0.05, 0.10, 0.25, 0.50, 1.00])
#: Nu_i (inner wall heated, outer insulated); undefined at D_i/D_o = 0.
ANNULUS_TABLE_NU_INNER = np.array([np.nan, 17.46, 11.56, 7.37, 5.74, 4.86])
#: Nu_o (outer wall heated, inner insulated); 3.66 at D_i/D_o = 0 (a tube).
ANNULUS_TABLE_NU_OUTER = np.array([3.66, 4.06, 4.11, 4.23, 4.43, 4.86])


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


def nusselt_turbulent_colburn(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Colburn, fully developed turbulent flow in a smooth tube: Nu_D = 0.023 Re^0.8 Pr^(1/3).

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], >= 0.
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
    Validity: 10^4 < Re < 10^5, 0.5 < Pr < 3 (Rohsenow et al., Handbook of
    Heat Transfer, 3rd ed., as quoted by ``ht``; docs/data.md §1.1 I6).
    The "C Re^m Pr^(1/3)" form of Ramos et al. (2005) with C = 0.023,
    m = 0.8. Tag [T] ✓ht (``turbulent_Colburn``).

    References
    ----------
    A. P. Colburn, Trans. AIChE 29 (1933) 174–210; Incropera et al., 6th ed.,
    eq. 8.59.

    Examples
    --------
    The ``ht`` documentation example, turbulent_Colburn(Re=1E5, Pr=1.2):

    >>> round(float(nusselt_turbulent_colburn(1e5, 1.2)), 2)
    244.41
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_turbulent_colburn"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    return result(0.023 * Re**0.8 * Pr ** (1.0 / 3.0))


def nusselt_turbulent_dittus_boelter(
    Re: ArrayLike, Pr: ArrayLike, heating: ArrayLike = True, *, check: bool = True
) -> Any:
    r"""Dittus–Boelter, fully developed turbulent flow: Nu_D = 0.023 Re^0.8 Pr^n.

    n = 0.4 when the fluid is heated (T_s > T_m), 0.3 when it is cooled.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    heating : bool or array_like of bool
        True where the fluid is heated (T_s > T_m).
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D [-].

    Notes
    -----
    Validity: 0.6 <= Pr <= 160, Re_D >= 10^4, L/D >= 10 (not checked: no L
    argument). Coefficient 0.023 (the "revised" form, as ``ht`` with
    revised=True). Tag [T] ✓ht (``turbulent_Dittus_Boelter``).

    References
    ----------
    F. W. Dittus, L. M. K. Boelter, Univ. Calif. Publ. Eng. 2 (1930) 443;
    Incropera et al., 6th ed., eq. 8.60.

    Examples
    --------
    The ``ht`` documentation examples, turbulent_Dittus_Boelter(Re=1E5,
    Pr=1.2) = 247.40 (heating) and 242.93 (cooling):

    >>> [round(float(x), 2) for x in nusselt_turbulent_dittus_boelter(1e5, 1.2, [True, False])]
    [247.4, 242.93]
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_turbulent_dittus_boelter"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    n = np.where(np.asarray(heating, dtype=bool), 0.4, 0.3)
    return result(0.023 * Re**0.8 * Pr**n)


def friction_factor_smooth_petukhov(Re: ArrayLike, *, check: bool = True) -> Any:
    r"""Darcy friction factor of a smooth tube, Petukhov: f = (0.790 ln Re - 1.64)^-2.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Darcy friction factor f [-].

    Notes
    -----
    Validity: 3000 <= Re <= 5·10^6 (Incropera 6th ed.). Tag [T]
    (docs/data.md §1.1 I8).

    References
    ----------
    B. S. Petukhov, Adv. Heat Transfer 6 (1970) 503; Incropera et al., 6th
    ed., eq. 8.21.

    Examples
    --------
    >>> round(float(friction_factor_smooth_petukhov(1e5)), 5)
    0.01799
    """
    Re = as_array(Re)
    if check:
        require_positive("friction_factor_smooth_petukhov", "Re", Re)
        check_validity(
            "friction_factor_smooth_petukhov",
            VALIDITY["friction_factor_smooth_petukhov"],
            {"Re": Re},
        )
    return result((0.790 * np.log(Re) - 1.64) ** -2)


def nusselt_turbulent_gnielinski(
    Re: ArrayLike,
    Pr: ArrayLike,
    friction_factor: ArrayLike | None = None,
    *,
    check: bool = True,
) -> Any:
    r"""Gnielinski, turbulent and transitional flow in a tube.

    .. math::
        Nu_D = \frac{(f/8)(Re_D - 1000)\,Pr}{1 + 12.7\,(f/8)^{1/2}\,(Pr^{2/3} - 1)}

    with, for a smooth tube, f = (0.790 ln Re_D - 1.64)^-2 (Petukhov).

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on D [-], > 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    friction_factor : float or array_like, optional
        Darcy friction factor [-], > 0. Default: the smooth-tube value
        :func:`friction_factor_smooth_petukhov`.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D [-]. Negative below Re = 1000 (outside validity).

    Notes
    -----
    Validity: 3000 <= Re_D <= 5·10^6, 0.5 <= Pr <= 2000 (Incropera; ``ht``
    quotes 2300 <= Re). Tag [T] ✓ht (``turbulent_Gnielinski``).

    References
    ----------
    V. Gnielinski, Int. Chem. Eng. 16 (1976) 359–368; Incropera et al., 6th
    ed., eq. 8.62.

    Examples
    --------
    The ``ht`` documentation example, turbulent_Gnielinski(Re=1E5, Pr=1.2,
    fd=0.0185) = 254.627:

    >>> round(float(nusselt_turbulent_gnielinski(1e5, 1.2, friction_factor=0.0185)), 3)
    254.627

    With the smooth-tube friction factor (f = 0.01799):

    >>> round(float(nusselt_turbulent_gnielinski(1e5, 1.2)), 1)
    247.9
    """
    Re, Pr = as_array(Re), as_array(Pr)
    func = "nusselt_turbulent_gnielinski"
    if check:
        require_positive(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    if friction_factor is None:
        f = (0.790 * np.log(Re) - 1.64) ** -2
    else:
        f = as_array(friction_factor)
        if check:
            require_positive(func, "friction_factor", f)
    f8 = f / 8.0
    return result(f8 * (Re - 1000.0) * Pr / (1.0 + 12.7 * np.sqrt(f8) * (Pr ** (2.0 / 3.0) - 1.0)))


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


def _gnielinski_developing(Re: np.ndarray, Pr: np.ndarray, D_L: np.ndarray) -> np.ndarray:
    f8 = (0.790 * np.log(Re) - 1.64) ** -2 / 8.0
    nu = f8 * (Re - 1000.0) * Pr / (1.0 + 12.7 * np.sqrt(f8) * (Pr ** (2.0 / 3.0) - 1.0))
    return nu * (1.0 + D_L ** (2.0 / 3.0))


def nusselt_internal_regime(
    Re: ArrayLike,
    Pr: ArrayLike,
    L: ArrayLike,
    D: ArrayLike,
    Nu_fd: ArrayLike = 3.66,
    Ra_L: ArrayLike | None = None,
    *,
    check: bool = True,
) -> Any:
    r"""Regime-aware internal flow: laminar (developing), transition, turbulent, with a free-convection floor.

    .. math::
        Nu_{lam} = \max\left(Nu_{fd},\ Nu_{Baehr-Stephan}(Re, Pr, L, D)\right), \qquad Re \le 2300

        Nu_{turb} = Nu_{Gnielinski}(Re, Pr)\,\left[1 + (D/L)^{2/3}\right], \qquad Re \ge 10^4

        Nu = (1 - \gamma)\,Nu_{lam}(2300) + \gamma\,Nu_{turb}(10^4), \quad
        \gamma = \frac{Re - 2300}{10^4 - 2300}, \qquad 2300 < Re < 10^4

    and finally :math:`Nu = \max(Nu_{forced}, Nu_{free})` with the
    free-convection floor of a vertical wall of height L (Churchill–Chu,
    all Ra), :math:`Nu_{free} = Nu_{L}(Ra_L, Pr)\,D/L`, when ``Ra_L`` is given.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the (hydraulic) diameter D [-], >= 0 (0 at
        the stroke's turning points).
    Pr : float or array_like
        Prandtl number [-], > 0.
    L : float or array_like
        Heated (wetted) length of the wall [m], > 0: the entry length of the
        developing branches and the height of the free-convection floor.
    D : float or array_like
        (Hydraulic) diameter [m], > 0; D_h = D_o - D_i for an annulus.
    Nu_fd : float or array_like
        Fully developed laminar Nu of the geometry, based on D [-], > 0:
        3.66 for a tube at uniform wall temperature (default);
        :func:`nusselt_laminar_annulus` for an annulus wall.
    Ra_L : float or array_like, optional
        Rayleigh number g β |T_s - T_m| L³ Pr / ν² of the wall [-], >= 0.
        None: no free-convection floor.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Average Nu based on D [-]; continuous in Re (the blend meets both
        branches at its ends).

    Notes
    -----
    Validity: the laminar branch (Baehr–Stephan, Incropera 7th ed. eq.
    8.58) holds for all Pr at uniform wall temperature; the turbulent one
    (Gnielinski, smooth tube, with the VDI entry factor [1 + (D/L)^(2/3)])
    for 0.5 <= Pr <= 2000 and Re <= 5·10^6, so the function checks
    0 <= Re <= 5·10^6 and 0.5 <= Pr <= 2000 (docs/data.md §1.1, I10). The
    linear blend of the transition range is Gnielinski's (1995), adopted by
    the VDI Heat Atlas (2010) G1 §4.2. For an annulus the tube correlations
    are used with D_h (docs/data.md §1.2). The damper's oil flow oscillates;
    the quasi-steady use of steady-flow correlations is the model's
    assumption (docs/model.md §7). Tag [T].

    References
    ----------
    V. Gnielinski, Forsch. Ingenieurwes. 61 (1995) 240–248; VDI Heat Atlas,
    2nd ed., Springer 2010, G1; H. D. Baehr, K. Stephan, *Heat and Mass
    Transfer*; Incropera et al., 7th ed., eqs. 8.58 and 8.62; S. W.
    Churchill, H. H. S. Chu, Int. J. Heat Mass Transfer 18 (1975) 1323.

    Examples
    --------
    VDI G1's worked pattern: at Re = 2300 the laminar value, at 10^4 the
    turbulent one, and the blend in between (water-like Pr = 5, L/D = 50):

    >>> Nu = nusselt_internal_regime([1000.0, 2300.0, 6150.0, 1e4], 5.0, 0.5, 0.01)
    >>> [round(float(x), 2) for x in Nu]
    [7.97, 10.92, 42.99, 75.06]

    The reference damper's rebound annulus at a turning point (Re = 0)
    keeps the annulus value, or the free-convection floor when that is
    larger:

    >>> float(nusselt_internal_regime(0.0, 100.0, 0.2, 0.01, Nu_fd=5.4))
    5.4
    >>> round(float(nusselt_internal_regime(0.0, 100.0, 0.2, 0.01, Nu_fd=5.4, Ra_L=1e9)), 2)
    8.3
    """
    Re, Pr, L, D, Nu_fd = as_array(Re), as_array(Pr), as_array(L), as_array(D), as_array(Nu_fd)
    func = "nusselt_internal_regime"
    if check:
        _check_entry(func, Re, Pr, L, D)
        require_positive(func, "Nu_fd", Nu_fd)
        if Ra_L is not None:
            require_nonnegative(func, "Ra_L", Ra_L)
        check_validity(func, VALIDITY[func], {"Re": Re, "Pr": Pr})
    D_L = D / L
    lam_lim, turb_on = RE_LAMINAR_LIMIT, RE_TURBULENT_ONSET

    def laminar(re):
        return np.maximum(Nu_fd, nusselt_laminar_entry_baehr_stephan(re, Pr, L, D, check=False))

    Re_t = np.maximum(Re, turb_on)  # keeps the turbulent branch finite where it is not used
    nu_lam = laminar(np.minimum(Re, lam_lim))
    nu_turb = _gnielinski_developing(Re_t, Pr, D_L)
    gamma = np.clip((Re - lam_lim) / (turb_on - lam_lim), 0.0, 1.0)
    nu_blend = (1.0 - gamma) * laminar(lam_lim) + gamma * _gnielinski_developing(turb_on, Pr, D_L)
    nu = np.where(Re <= lam_lim, nu_lam, np.where(Re >= turb_on, nu_turb, nu_blend))
    if Ra_L is not None:
        nu_free = nusselt_vertical_plate_churchill_chu(as_array(Ra_L), Pr, check=False) * D_L
        nu = np.maximum(nu, nu_free)
    return result(nu)
