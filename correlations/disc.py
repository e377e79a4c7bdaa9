"""Flow perpendicular to a disc: impinging jets and a disc facing a stream.

The paper's "flow perpendicular to a disc" (docs/model.md §7) serves the pairs
oil–piston, oil–base valve, rebound oil–guide (g1) and reserve oil–base of
the reserve tube (rt1): orifice jets on the valve discs and the chamber oil
pushed against the end faces.

Both correlations were calibrated with gases: with the damper oil (Pr =
50–1000) they are extrapolations, ±30–50 % (docs/data.md §9 item 4).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, check_validity, require_nonnegative, require_positive, result

__all__ = [
    "VALIDITY",
    "nusselt_impinging_jet_martin",
    "nusselt_disc_in_uniform_stream",
    "nusselt_disc_stagnation_laminar",
    "nusselt_disc_regime",
    "SIBULKIN_DISC_CONSTANT",
]

#: Validity ranges {function: {variable: (lo, hi)}}, closed intervals.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "nusselt_impinging_jet_martin": {
        "Re": (2.0e3, 4.0e5),
        "H/D": (2.0, 12.0),
        "A_r": (0.004, 0.04),
    },
    "nusselt_disc_in_uniform_stream": {"Re": (5.0e3, 5.0e4)},
    # thin laminar boundary layer (Re >~ 10) up to the top of the Sparrow-Geiger range
    "nusselt_disc_stagnation_laminar": {"Re": (10.0, 5.0e4)},
    "nusselt_disc_regime": {"Re": (10.0, 5.0e4)},
}

#: 0.763 (4/pi)^(1/2): Sibulkin's stagnation-point constant with the disc's
#: potential-flow velocity gradient a = 4 V / (pi D) (docs/data.md §1.3).
SIBULKIN_DISC_CONSTANT = 0.763 * (4.0 / np.pi) ** 0.5


def nusselt_impinging_jet_martin(
    Re: ArrayLike,
    Pr: ArrayLike,
    D: ArrayLike,
    r: ArrayLike,
    H: ArrayLike,
    *,
    check: bool = True,
) -> Any:
    r"""Martin, single round nozzle impinging on a plate: average Nu over a disc of radius r.

    .. math::
        \frac{\overline{Nu}}{Pr^{0.42}} = G\left(A_r, \frac{H}{D}\right)
        \,2\,Re^{1/2}\left(1 + 0.005\,Re^{0.55}\right)^{1/2}

    .. math::
        G = \frac{2 A_r^{1/2}\left(1 - 2.2 A_r^{1/2}\right)}
        {1 + 0.2\left(H/D - 6\right) A_r^{1/2}}, \qquad A_r = \frac{D^2}{4 r^2}

    Parameters
    ----------
    Re : float or array_like
        Jet Reynolds number V_e D / nu at the nozzle exit [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    D : float or array_like
        Nozzle (orifice) diameter [m], > 0.
    r : float or array_like
        Radius of the disc over which h is averaged [m], > 0.
    H : float or array_like
        Nozzle-to-plate distance [m], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Average Nu = h D / k [-], **based on the nozzle diameter D**.

    Notes
    -----
    Validity: 2·10^3 <= Re <= 4·10^5, 2 <= H/D <= 12, 0.004 <= A_r <= 0.04
    [S]. Calibrated with gases: for oil (Pr ≫ 1) an extrapolation, not
    checked because no Pr range was sourced. Tag [S]; ``ht`` has no Martin
    function.

    References
    ----------
    H. Martin, "Heat and mass transfer between impinging gas jets and solid
    surfaces", Adv. Heat Transfer 13 (1977) 1–60; Incropera et al., 6th ed.,
    §7.7 (impinging jets; as reproduced in docs/data.md §1.3, which gives
    no equation number).

    Examples
    --------
    docs/data.md §1.3 [C]: a 2 mm port, a 20 m/s oil jet, r = 8 mm,
    H/D = 4 gives h ≈ 1.2–1.7·10^4 W/m²K. With the reference oil at 80 °C
    (nu = 5.2e-6 m²/s, Pr = 71, k = 0.129 W/m K):

    >>> Nu = nusselt_impinging_jet_martin(20 * 0.002 / 5.2e-6, 71.0, 0.002, 0.008, 0.008)
    >>> round(float(Nu * 0.129 / 0.002), -2)
    16800.0
    """
    Re, Pr, D, r, H = as_array(Re), as_array(Pr), as_array(D), as_array(r), as_array(H)
    func = "nusselt_impinging_jet_martin"
    if check:
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        require_positive(func, "D", D)
        require_positive(func, "r", r)
        require_positive(func, "H", H)
    sqrt_Ar = D / (2.0 * r)
    H_D = H / D
    if check:
        check_validity(func, VALIDITY[func], {"Re": Re, "H/D": H_D, "A_r": sqrt_Ar**2})
    G = 2.0 * sqrt_Ar * (1.0 - 2.2 * sqrt_Ar) / (1.0 + 0.2 * (H_D - 6.0) * sqrt_Ar)
    return result(Pr**0.42 * G * 2.0 * np.sqrt(Re) * np.sqrt(1.0 + 0.005 * Re**0.55))


def nusselt_disc_in_uniform_stream(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Sparrow & Geiger, disc facing a uniform stream (front face): Nu_D = 1.05 Re_D^(1/2) Pr^0.36.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the disc diameter and the approach velocity
        [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D = h D / k [-], based on the disc diameter.

    Notes
    -----
    Validity: 5·10^3 <= Re_D <= 5·10^4 (docs/data.md §1.3).
    **Tag [U], unverified recollection**: the coefficient, the exponents and
    the range were not retrieved from the paper; check them against Sparrow
    & Geiger (1985) before relying on them.

    References
    ----------
    E. M. Sparrow, G. T. Geiger, "Local and average heat transfer
    characteristics for a disk situated perpendicular to a uniform flow",
    J. Heat Transfer 107 (1985) 321–326 [U].

    Examples
    --------
    >>> round(float(nusselt_disc_in_uniform_stream(1e4, 0.7)), 1)
    92.3
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_disc_in_uniform_stream"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re})
    return result(1.05 * np.sqrt(Re) * Pr**0.36)


def nusselt_disc_stagnation_laminar(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Laminar axisymmetric stagnation flow on a disc facing a stream (the low-Re branch).

    .. math::
        Nu_D = 0.763 \left(\frac{4}{\pi}\right)^{1/2} Re_D^{1/2} Pr^{0.4}
        \approx 0.861\,Re_D^{1/2} Pr^{0.4}

    Sibulkin's stagnation-point solution, Nu_x = 0.763 (a x²/ν)^(1/2) Pr^0.4,
    gives a uniform h; with the potential-flow velocity gradient of a disc,
    a = 4V/(πD), its Nu based on D is the expression above.

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the disc diameter and the approach velocity [-], >= 0.
    Pr : float or array_like
        Prandtl number [-], > 0.
    check : bool
        Raise ValueError for bad inputs and warn outside the validity range.

    Returns
    -------
    float or ndarray
        Nu_D = h D / k [-].

    Notes
    -----
    Validity: a laminar boundary layer thin compared with D, Re_D >~ 10,
    up to the end of the Sparrow–Geiger range (5·10^4); checked: 10 <= Re
    <= 5·10^4. The Pr exponent 0.4 was fitted near Pr ~ 1: for oil (Pr 50–400)
    an extrapolation. The edge enhancement of a real disc is not included, so
    it lies at or below Sparrow & Geiger where both apply (at Pr = 0.7 by 19 %,
    at Pr = 100 within 2 %). Tag [T] (stagnation solution), [U] (its disc
    average), docs/data.md §1.3.

    References
    ----------
    M. Sibulkin, "Heat transfer near the forward stagnation point of a body
    of revolution", J. Aeronaut. Sci. 19 (1952) 570–571; F. M. White,
    *Viscous Fluid Flow*, 3rd ed., §3-8 (Homann flow); the disc's
    potential-flow surface velocity u = (2V/π) r/√(R² − r²) (Lamb, *Hydrodynamics*, §108).

    Examples
    --------
    >>> round(float(nusselt_disc_stagnation_laminar(100.0, 100.0)), 2)
    54.32
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_disc_stagnation_laminar"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re})
    return result(SIBULKIN_DISC_CONSTANT * np.sqrt(Re) * Pr**0.4)


def nusselt_disc_regime(Re: ArrayLike, Pr: ArrayLike, *, check: bool = True) -> Any:
    r"""Disc facing a stream over the damper's whole Re range: max(laminar stagnation flow, Sparrow–Geiger).

    .. math::
        Nu_D = \max\left(0.861\,Re_D^{1/2} Pr^{0.4},\ 1.05\,Re_D^{1/2} Pr^{0.36}\right)

    Below the Sparrow–Geiger range (5·10^3) the laminar stagnation-flow
    branch (:func:`nusselt_disc_stagnation_laminar`) has a theoretical basis;
    the maximum keeps Sparrow–Geiger's edge enhancement where it is larger.
    Combine with a free-convection floor for |ẋ| -> 0
    (:func:`~correlations.generic.nusselt_with_floor`).

    Parameters
    ----------
    Re : float or array_like
        Reynolds number based on the disc diameter and the approach velocity [-], >= 0.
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
    Validity: 10 <= Re_D <= 5·10^4 (the laminar branch's lower end, the
    Sparrow–Geiger upper end); docs/data.md §1.3, tags as the two branches.

    References
    ----------
    See :func:`nusselt_disc_stagnation_laminar` and
    :func:`nusselt_disc_in_uniform_stream`.

    Examples
    --------
    The reference damper's piston face at Re ≈ 80 and Pr = 100:

    >>> round(float(nusselt_disc_regime(80.0, 100.0)), 2)
    49.29
    """
    Re, Pr = as_array(Re), as_array(Pr)
    if check:
        func = "nusselt_disc_regime"
        require_nonnegative(func, "Re", Re)
        require_positive(func, "Pr", Pr)
        check_validity(func, VALIDITY[func], {"Re": Re})
    sq = np.sqrt(Re)
    return result(np.maximum(SIBULKIN_DISC_CONSTANT * sq * Pr**0.4, 1.05 * sq * Pr**0.36))
