"""Generic forms: the fitted power law of Ramos et al. (2005) and the free-convection floor.

docs/model.md §7: every forced-convection pair of the paper uses
Nu = C Re^m Pr^(1/3) with C and m fitted to the measurements (internal oil
flow in the bores and annuli, external air flow along the moving reserve
tube), and at the stroke's turning points (|ẋ| -> 0) forced convection is
given a free-convection floor, max(Nu_forced, Nu_free).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, require_finite, require_nonnegative, require_positive, result

__all__ = ["VALIDITY", "nusselt_combined_churchill_usagi", "nusselt_fitted_power_law", "nusselt_with_floor"]

#: Validity ranges {function: {variable: (lo, hi)}}. The fitted law has no
#: intrinsic range: its range is that of the data C and m were fitted to.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_fitted_power_law": {},
    "nusselt_with_floor": {},
    "nusselt_combined_churchill_usagi": {},
}


def nusselt_fitted_power_law(
    Re: ArrayLike,
    Pr: ArrayLike,
    C: ArrayLike,
    m: ArrayLike,
    n: ArrayLike = 1.0 / 3.0,
    *,
    check: bool = True,
) -> Any:
    r"""Fitted power law :math:`Nu = C\,Re^m\,Pr^n`.

    The form Ramos et al. (2005) adjust to their measurements for the
    internal oil flows (rebound chamber, bump chamber, reserve annulus) and the
    external air flow along the moving reserve tube, with n = 1/3 and C, m
    fitted (docs/model.md §7). C and m are not published: they are data.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number [-], >= 0 (Re = 0 gives Nu = 0 for m > 0: combine with
        :func:`nusselt_with_floor`).
    Pr : float or array_like
        Prandtl number [-], > 0.
    C : float or array_like
        Fitted coefficient [-], >= 0.
    m : float or array_like
        Fitted Reynolds exponent [-], finite.
    n : float or array_like
        Prandtl exponent [-], default 1/3.
    check : bool
        Raise ValueError for negative Re or C, non-positive Pr, non-finite m, n.

    Returns
    -------
    float or ndarray
        Nu [-], based on the length used in Re.

    Notes
    -----
    Validity: that of the data C and m were fitted to; no range is checked.
    With C = 0.023, m = 0.8 this is the Colburn correlation
    (:func:`nusselt_turbulent_colburn`), the usual cross-check.

    References
    ----------
    J. C. Ramos, A. Rivas, J. Biera, G. Sacramento, J. A. Sala, "Development of
    a thermal model for automotive twin-tube shock absorbers", Applied Thermal
    Engineering 25 (2005) 1836–1853, §5, doi:10.1016/j.applthermaleng.2004.11.005.
    A. P. Colburn, Trans. AIChE 29 (1933) 174–210.

    Examples
    --------
    Colburn as a special case; the ``ht`` documentation example
    ``turbulent_Colburn(Re=1E5, Pr=1.2)`` is 244.41:

    >>> round(float(nusselt_fitted_power_law(1e5, 1.2, C=0.023, m=0.8)), 2)
    244.41
    """
    Re, Pr, C, m, n = as_array(Re), as_array(Pr), as_array(C), as_array(m), as_array(n)
    if check:
        require_nonnegative("nusselt_fitted_power_law", "Re", Re)
        require_positive("nusselt_fitted_power_law", "Pr", Pr)
        require_nonnegative("nusselt_fitted_power_law", "C", C)
        require_finite("nusselt_fitted_power_law", "m", m)
        require_finite("nusselt_fitted_power_law", "n", n)
    return result(C * Re**m * Pr**n)


def nusselt_with_floor(nu_forced: ArrayLike, nu_free: ArrayLike, *, check: bool = True) -> Any:
    r"""Forced convection with a free-convection floor, :math:`\max(Nu_{forced}, Nu_{free})`.

    docs/model.md §7: at the stroke's turning points |ẋ| -> 0 and a forced
    correlation gives Nu -> 0; the free-convection value is the floor.

    Parameters
    ----------
    nu_forced : float or array_like
        Forced-convection Nusselt number [-], >= 0.
    nu_free : float or array_like
        Free-convection Nusselt number [-], >= 0, based on the same length
        (rescale by L_forced / L_free first if the two are based on
        different lengths).
    check : bool
        Raise ValueError for negative or non-finite inputs.

    Returns
    -------
    float or ndarray
        Elementwise maximum [-].

    References
    ----------
    docs/model.md §7 (choice of the fvthermal model); a simple form of the
    combined-convection rule Nu^n = Nu_F^n + Nu_N^n of Incropera et al., 6th
    ed., eq. 9.64, in the limit n -> infinity.

    Examples
    --------
    >>> nusselt_with_floor([0.0, 5.0, 30.0], 10.0).tolist()
    [10.0, 10.0, 30.0]
    """
    nu_forced, nu_free = as_array(nu_forced), as_array(nu_free)
    if check:
        require_nonnegative("nusselt_with_floor", "nu_forced", nu_forced)
        require_nonnegative("nusselt_with_floor", "nu_free", nu_free)
    return result(np.maximum(nu_forced, nu_free))


def nusselt_combined_churchill_usagi(
    nu_forced: ArrayLike, nu_free: ArrayLike, n: ArrayLike = 3.0, *, check: bool = True
) -> Any:
    r"""Mixed forced and free convection, Churchill–Usagi: :math:`Nu^n = Nu_F^n + Nu_N^n`.

    The smooth combination of a forced- and a free-convection Nusselt number
    for *assisting* or *transverse* flows (Churchill 1977; Incropera et al.,
    6th ed., eq. 9.64 with the + sign), n = 3 the usual choice for vertical
    surfaces. Unlike :func:`nusselt_with_floor` (its n -> infinity limit) it
    has a non-zero derivative with respect to both terms everywhere, so a fit
    of the forced law's constants can start where free convection dominates.

    Parameters
    ----------
    nu_forced : float or array_like
        Forced-convection Nusselt number [-], >= 0.
    nu_free : float or array_like
        Free-convection Nusselt number [-], >= 0, based on the same length
        (rescale by L_forced / L_free first if the two are based on
        different lengths).
    n : float or array_like
        Blending exponent [-], >= 1 (3: assisting and transverse flows).
    check : bool
        Raise ValueError for negative inputs or n < 1.

    Returns
    -------
    float or ndarray
        Nu [-], based on the length of the inputs.

    Notes
    -----
    Validity: that of the two correlations combined. With equal terms the
    combination exceeds each by the factor 2^(1/n): 26 % for n = 3, the
    largest mixed-convection enhancement the rule allows (Churchill 1977).
    For *opposing* flows the rule has a minus sign, not provided here.

    References
    ----------
    S. W. Churchill, "A comprehensive correlating equation for laminar,
    assisting, forced and free convection", AIChE J. 23 (1977) 10–16,
    doi:10.1002/aic.690230103. S. W. Churchill, R. Usagi, AIChE J. 18 (1972)
    1121–1128. Incropera, DeWitt, Bergman, Lavine, Fundamentals of Heat and
    Mass Transfer, 6th ed. (2007), §9.9, eq. 9.64.

    Examples
    --------
    Equal forced and free terms: 2^(1/3) = 1.26 times each (Churchill 1977):

    >>> round(float(nusselt_combined_churchill_usagi(10.0, 10.0)), 3)
    12.599
    >>> nusselt_combined_churchill_usagi([0.0, 30.0], 10.0, n=3).round(3).tolist()
    [10.0, 30.366]
    """
    nu_forced, nu_free, n = as_array(nu_forced), as_array(nu_free), as_array(n)
    if check:
        require_nonnegative("nusselt_combined_churchill_usagi", "nu_forced", nu_forced)
        require_nonnegative("nusselt_combined_churchill_usagi", "nu_free", nu_free)
        require_finite("nusselt_combined_churchill_usagi", "n", n)
        if np.any(n < 1):
            raise ValueError(f"nusselt_combined_churchill_usagi: n = {float(np.min(n))!r} is not allowed; allowed: n >= 1")
    hi, lo = np.maximum(nu_forced, nu_free), np.minimum(nu_forced, nu_free)
    # hi (1 + (lo/hi)^n)^(1/n): the same sum, with no overflow of the powers for a large n
    ratio = np.divide(lo, hi, out=np.zeros(np.broadcast(lo, hi).shape), where=hi > 0)
    return result(hi * (1.0 + ratio**n) ** (1.0 / n))
