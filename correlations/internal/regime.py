"""Regime-aware internal flow: laminar (developing), transition, turbulent, with a free-convection floor.

The blend the damper model uses for its oil paths (docs/model.md §7): the
laminar branch of :mod:`~correlations.internal.laminar` (Baehr–Stephan),
Gnielinski's turbulent tube with the VDI entry factor and the
free-convection floor of :mod:`~correlations.free` (docs/data.md §1.1).

Equation and table numbers: Incropera et al., 6th ed., ch. 8, as quoted in
docs/data.md §1.1–1.2 [T] (full reference: :mod:`correlations.internal`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..free import nusselt_vertical_plate_churchill_chu
from .._checks import as_array, check_validity, require_nonnegative, require_positive, result
from .laminar import _check_entry, nusselt_laminar_entry_baehr_stephan

__all__ = [
    "VALIDITY",
    "nusselt_internal_regime",
    "RE_LAMINAR_LIMIT",
    "RE_TURBULENT_ONSET",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    # laminar branch: all Pr (Baehr-Stephan); turbulent branch: Gnielinski's Pr range and Re <= 5e6
    "nusselt_internal_regime": {"Re": (0.0, 5.0e6), "Pr": (0.5, 2000.0)},
}

#: Upper end of the laminar branch of :func:`nusselt_internal_regime` [-].
RE_LAMINAR_LIMIT = 2300.0
#: Lower end of the fully turbulent branch of :func:`nusselt_internal_regime` [-].
RE_TURBULENT_ONSET = 1.0e4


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
