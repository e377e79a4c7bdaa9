"""Thermal radiation between grey diffuse surfaces, linearised for a network.

The paper has no radiation, but at 80–100 °C a painted tube radiates
≈ 7 W/m²K, as much as still-air convection (docs/model.md §7, docs/data.md
§1.6): if it is added, the fitted C and m of the external correlation must
be refitted. The heat flow is Q = h_r A (T_s - T_inf) with
h_r = F σ (T_s² + T_inf²)(T_s + T_inf) and F from the exchange factors below
(per unit area of the surface A).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, require_between, require_positive, result

__all__ = [
    "VALIDITY",
    "STEFAN_BOLTZMANN",
    "exchange_factor_concentric_cylinders",
    "exchange_factor_to_large_enclosure",
    "radiation_coefficient_linearized",
]

#: Stefan–Boltzmann constant [W/(m² K⁴)], CODATA 2018 (exact in the 2019 SI).
STEFAN_BOLTZMANN = 5.670374419e-8

#: Validity ranges: the formulas are exact for their idealisations (grey,
#: diffuse, isothermal surfaces, long cylinders); no range is checked.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    "exchange_factor_concentric_cylinders": {},
    "exchange_factor_to_large_enclosure": {},
    "radiation_coefficient_linearized": {},
}


def exchange_factor_concentric_cylinders(
    eps_inner: ArrayLike,
    eps_outer: ArrayLike,
    D_inner: ArrayLike,
    D_outer: ArrayLike,
    *,
    check: bool = True,
) -> Any:
    r"""Grey-body exchange factor of two long concentric cylinders, per unit area of the inner one.

    .. math::
        F = \frac{1}{1/\varepsilon_i + (D_i/D_o)(1/\varepsilon_o - 1)}, \qquad
        q_{i \to o} = F\,\sigma A_i (T_i^4 - T_o^4)

    Parameters
    ----------
    eps_inner, eps_outer : float or array_like
        Emissivities of the inner cylinder's outer surface and of the outer
        cylinder's inner surface [-], in (0, 1].
    D_inner, D_outer : float or array_like
        Diameters [m], 0 < D_inner <= D_outer.
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        F [-], to be used with the inner area A_i = π D_i L.

    Notes
    -----
    Long (infinite) concentric cylinders, grey diffuse isothermal surfaces,
    non-participating gas (the damper's pressure tube and reserve tube across
    the gas gap). D_i = D_o gives parallel plates.

    References
    ----------
    Incropera et al., 6th ed., eq. 13.20 and Table 13.3.

    Examples
    --------
    Incropera et al., 6th ed., Example 13.5 (a cryogenic fluid in a 20 mm
    tube, ε = 0.02, inside a 50 mm tube, ε = 0.05, at 300 K; fluid at 77 K):
    q' = 0.50 W/m.

    >>> F = exchange_factor_concentric_cylinders(0.02, 0.05, 0.02, 0.05)
    >>> round(float(F * STEFAN_BOLTZMANN * np.pi * 0.02 * (77.0**4 - 300.0**4)), 2)
    -0.5
    """
    ei, eo = as_array(eps_inner), as_array(eps_outer)
    Di, Do = as_array(D_inner), as_array(D_outer)
    if check:
        func = "exchange_factor_concentric_cylinders"
        require_between(func, "eps_inner", ei, 0.0, 1.0)
        require_positive(func, "eps_inner", ei)
        require_between(func, "eps_outer", eo, 0.0, 1.0)
        require_positive(func, "eps_outer", eo)
        require_positive(func, "D_inner", Di)
        require_positive(func, "D_outer", Do)
        bad = Di > Do
        if np.any(bad):
            Di_b, Do_b, bad_b = np.broadcast_arrays(Di, Do, bad)
            raise ValueError(
                f"{func}: D_inner = {float(Di_b[bad_b].flat[0])!r} is not allowed with "
                f"D_outer = {float(Do_b[bad_b].flat[0])!r}; D_inner must be <= D_outer"
            )
    return result(1.0 / (1.0 / ei + Di / Do * (1.0 / eo - 1.0)))


def exchange_factor_to_large_enclosure(eps: ArrayLike, *, check: bool = True) -> Any:
    r"""Exchange factor of a small convex surface in a large isothermal enclosure: F = ε.

    Parameters
    ----------
    eps : float or array_like
        Emissivity of the surface [-], in [0, 1].
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        F = ε [-], with q = F σ A (T_s^4 - T_sur^4).

    Notes
    -----
    The outer surfaces of the damper seen by the test cell (the reserve tube,
    ε = 0.85–0.95 painted; the chrome rod, ε = 0.05–0.10; docs/data.md
    §4.3).

    References
    ----------
    Incropera et al., 6th ed., eq. 1.7 and Table 13.3 (small convex object in
    a large cavity).

    Examples
    --------
    >>> float(exchange_factor_to_large_enclosure(0.9))
    0.9
    """
    eps = as_array(eps)
    if check:
        require_between("exchange_factor_to_large_enclosure", "eps", eps, 0.0, 1.0)
    return result(eps.copy() if eps.ndim else eps)


def radiation_coefficient_linearized(
    T_s: ArrayLike, T_inf: ArrayLike, F: ArrayLike, *, check: bool = True
) -> Any:
    r"""Linearised radiation coefficient, h_r = F σ (T_s² + T_inf²)(T_s + T_inf).

    Exact rewriting of F σ (T_s⁴ - T_inf⁴) = h_r (T_s - T_inf), so the
    radiative exchange enters the network as a conductance h_r A evaluated
    at the current (or lagged) temperatures.

    Parameters
    ----------
    T_s, T_inf : float or array_like
        Surface and surroundings temperatures [K], > 0.
    F : float or array_like
        Exchange factor [-], in [0, 1] (ε for a small surface in a large
        enclosure; :func:`exchange_factor_concentric_cylinders` for the gas
        gap).
    check : bool
        Raise ValueError for bad inputs.

    Returns
    -------
    float or ndarray
        h_r [W/(m² K)].

    References
    ----------
    Incropera et al., 6th ed., eq. 1.9.

    Examples
    --------
    docs/data.md §1.6 [C]: the reference damper at T_s = 80 °C in a room
    at 25 °C radiates h_r = 7.1 W/m²K painted (ε = 0.9), 0.6 W/m²K for the
    chrome rod (ε = 0.08):

    >>> h = radiation_coefficient_linearized(353.15, 298.15, [0.9, 0.08])
    >>> [round(float(x), 1) for x in h]
    [7.1, 0.6]
    """
    T_s, T_inf, F = as_array(T_s), as_array(T_inf), as_array(F)
    if check:
        func = "radiation_coefficient_linearized"
        require_positive(func, "T_s", T_s)
        require_positive(func, "T_inf", T_inf)
        require_between(func, "F", F, 0.0, 1.0)
    return result(F * STEFAN_BOLTZMANN * (T_s * T_s + T_inf * T_inf) * (T_s + T_inf))
