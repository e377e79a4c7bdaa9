"""Turbulent forced convection in smooth circular tubes: Colburn, Dittus–Boelter, Gnielinski.

The damper's oil flow is laminar or transitional (Re ≲ 2000, docs/data.md
§1.2); these forms serve the cross-checks and the turbulent branch of
:func:`~correlations.internal.nusselt_internal_regime` (docs/model.md §7).
Nusselt numbers based on the diameter D, properties at the mean bulk
temperature (docs/data.md §1).

Equation and table numbers: Incropera et al., 6th ed., ch. 8, as quoted in
docs/data.md §1.1–1.2 [T] (full reference: :mod:`correlations.internal`).
The ``ht`` library (C. Bell, 1.2.0) is the test oracle of these formulas.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._checks import INF, as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "nusselt_turbulent_colburn",
    "nusselt_turbulent_dittus_boelter",
    "nusselt_turbulent_gnielinski",
    "friction_factor_smooth_petukhov",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_turbulent_colburn": {"Re": (1.0e4, 1.0e5), "Pr": (0.5, 3.0)},
    "nusselt_turbulent_dittus_boelter": {"Re": (1.0e4, INF), "Pr": (0.6, 160.0)},
    "nusselt_turbulent_gnielinski": {"Re": (3000.0, 5.0e6), "Pr": (0.5, 2000.0)},
    "friction_factor_smooth_petukhov": {"Re": (3000.0, 5.0e6)},
}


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
