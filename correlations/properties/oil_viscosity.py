"""The viscosity laws of a damper oil: Walther (ASTM D341) and Vogel, and their fits.

:class:`OilViscosityLaws` is the base of
:class:`~correlations.properties.OilProperties`, which holds the
coefficients (``walther_A``, ``walther_B``, ``vogel_a``, ``vogel_b``,
``vogel_c``), the choice ``viscosity_model`` and the density the dynamic
viscosity needs. The laws work in cSt = mm²/s, as they are published, and
return m²/s; T in kelvin.

Sources (docs/data.md §2.2): Walther / ASTM D341 simple form [S], Vogel [T].
"""

from __future__ import annotations

import math
from typing import Any, Self

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, result
from .constants import _check_T

__all__ = ["OilViscosityLaws"]


def _loglog(nu_cSt: float) -> float:
    return math.log10(math.log10(nu_cSt + 0.7))


class OilViscosityLaws:
    """Viscosity of an oil from its Walther or Vogel coefficients (base of OilProperties)."""

    @classmethod
    def from_two_points(
        cls,
        nu1_cSt: float,
        T1_K: float,
        nu2_cSt: float,
        T2_K: float,
        **fields: Any,
    ) -> Self:
        r"""Walther (ASTM D341) fit through two viscosity points.

        B = [W(ν₁) − W(ν₂)] / [log10 T₂ − log10 T₁], A = W(ν₁) + B log10 T₁,
        with W(ν) = log10(log10(ν + 0.7)) (docs/data.md §2.2 [S]).

        Parameters
        ----------
        nu1_cSt, nu2_cSt : float
            Kinematic viscosities [cSt = mm²/s], > 0.3 (so that ν + 0.7 > 1).
        T1_K, T2_K : float
            Their temperatures [K], > 0 and distinct.
        **fields
            Any other field of :class:`OilProperties` (name, rho15, ...).

        Returns
        -------
        OilProperties
            With ``viscosity_model="walther"``.

        Raises
        ------
        ValueError
            For a non-positive or non-finite point, equal temperatures, or
            points that give B <= 0 (viscosity rising with temperature).

        Examples
        --------
        docs/data.md §2.2 [C]: the reference oil, 15.0 cSt at 40 °C and
        3.6 cSt at 100 °C, gives A = 9.1246, B = 3.6249:

        >>> from correlations.properties import OilProperties
        >>> oil = OilProperties.from_two_points(15.0, 313.15, 3.6, 373.15)
        >>> round(oil.walther_A, 4), round(oil.walther_B, 4)
        (9.1246, 3.6249)
        """
        for label, value, lo in (
            ("nu1_cSt", nu1_cSt, 0.3),
            ("T1_K", T1_K, 0.0),
            ("nu2_cSt", nu2_cSt, 0.3),
            ("T2_K", T2_K, 0.0),
        ):
            if not (math.isfinite(value) and value > lo):
                raise ValueError(
                    f"OilProperties.from_two_points: {label} = {value!r} is not allowed; "
                    f"{label} must be finite and > {lo:g}"
                )
        if T1_K == T2_K:
            raise ValueError(
                f"OilProperties.from_two_points: T2_K = {T2_K!r} is not allowed; "
                "the two temperatures must differ"
            )
        B = (_loglog(nu1_cSt) - _loglog(nu2_cSt)) / (math.log10(T2_K) - math.log10(T1_K))
        A = _loglog(nu1_cSt) + B * math.log10(T1_K)
        if not B > 0:
            raise ValueError(
                f"OilProperties.from_two_points: walther_B = {B!r} is not allowed; the "
                "points must give a viscosity that falls with temperature (B > 0)"
            )
        fields.setdefault("viscosity_model", "walther")
        return cls(walther_A=A, walther_B=B, **fields)

    @classmethod
    def from_vogel_three_points(
        cls,
        nu_cSt: tuple[float, float, float],
        T_K: tuple[float, float, float],
        **fields: Any,
    ) -> Self:
        r"""Vogel fit ν = exp(a + b/(T_C − c)) through three viscosity points (closed form).

        With y_i = ln ν_i and r = [(y₁ − y₂)/(y₂ − y₃)]·[(T₃ − T₂)/(T₂ − T₁)]
        (T in °C): c = (T₃ − r T₁)/(1 − r), b = (y₁ − y₂)/[1/(T₁ − c) − 1/(T₂ − c)],
        a = y₁ − b/(T₁ − c).

        Parameters
        ----------
        nu_cSt : tuple of 3 floats
            Kinematic viscosities [cSt], > 0, falling with temperature.
        T_K : tuple of 3 floats
            Their temperatures [K], strictly increasing.
        **fields
            Any other field of :class:`OilProperties`.

        Returns
        -------
        OilProperties
            With ``viscosity_model="vogel"``.

        Raises
        ------
        ValueError
            For bad points, or points that admit no Vogel curve with b > 0
            and T > c at every point.

        Examples
        --------
        docs/data.md §2.2 [C]: the reference oil through its Walther values
        at 0, 40 and 100 °C (91.06, 15.0, 3.6 cSt) gives a = −2.3265,
        b = 763.58, c = −111.67 °C:

        >>> from correlations.properties import OilProperties
        >>> oil = OilProperties.from_vogel_three_points((91.0554, 15.0, 3.6), (273.15, 313.15, 373.15))
        >>> round(oil.vogel_a, 4), round(oil.vogel_b, 2), round(oil.vogel_c, 2)
        (-2.3265, 763.58, -111.67)
        """
        nus = [float(v) for v in nu_cSt]
        Ts = [float(t) for t in T_K]
        if len(nus) != 3 or len(Ts) != 3:
            raise ValueError(
                "OilProperties.from_vogel_three_points: nu_cSt and T_K must have 3 values each, "
                f"got {len(nus)} and {len(Ts)}"
            )
        for i, (v, t) in enumerate(zip(nus, Ts)):
            if not (math.isfinite(v) and v > 0):
                raise ValueError(
                    f"OilProperties.from_vogel_three_points: nu_cSt[{i}] = {v!r} is not allowed; "
                    "it must be finite and > 0"
                )
            if not (math.isfinite(t) and t > 0):
                raise ValueError(
                    f"OilProperties.from_vogel_three_points: T_K[{i}] = {t!r} is not allowed; "
                    "it must be finite and > 0"
                )
        if not (Ts[0] < Ts[1] < Ts[2]):
            raise ValueError(
                f"OilProperties.from_vogel_three_points: T_K = {tuple(Ts)!r} is not allowed; "
                "the temperatures must be strictly increasing"
            )
        t1, t2, t3 = (t - 273.15 for t in Ts)
        y1, y2, y3 = (math.log(v) for v in nus)
        if not (y1 > y2 > y3):
            raise ValueError(
                f"OilProperties.from_vogel_three_points: nu_cSt = {tuple(nus)!r} is not allowed; "
                "the viscosities must fall with temperature"
            )
        r = (y1 - y2) / (y2 - y3) * (t3 - t2) / (t2 - t1)
        c = (t3 - r * t1) / (1.0 - r) if r != 1.0 else -math.inf
        b = (y1 - y2) / (1.0 / (t1 - c) - 1.0 / (t2 - c)) if math.isfinite(c) else math.nan
        if not (math.isfinite(c) and c < t1 and math.isfinite(b) and b > 0):
            raise ValueError(
                f"OilProperties.from_vogel_three_points: nu_cSt = {tuple(nus)!r} at "
                f"T_K = {tuple(Ts)!r} is not allowed; the points admit no Vogel curve "
                "with b > 0 and T > c"
            )
        a = y1 - b / (t1 - c)
        fields.setdefault("viscosity_model", "vogel")
        return cls(vogel_a=a, vogel_b=b, vogel_c=c, **fields)

    # ---------------------------------------------------------------- viscosity

    def kinematic_viscosity_cSt(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Kinematic viscosity in cSt (mm²/s), the unit of the published laws.

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0 (and above the Vogel pole c for "vogel").
        check : bool
            Raise ValueError for non-finite or non-positive T, or T <= c with
            the Vogel law.

        Returns
        -------
        float or ndarray
            ν [cSt].

        Examples
        --------
        docs/data.md §2.5: 91.1 cSt at 0 °C.

        >>> from correlations.properties import REFERENCE_OIL
        >>> round(float(REFERENCE_OIL.kinematic_viscosity_cSt(273.15)), 1)
        91.1
        """
        T = as_array(T)
        if check:
            _check_T("OilProperties.kinematic_viscosity", T)
        if self.viscosity_model == "walther":
            nu = 10.0 ** (10.0 ** (self.walther_A - self.walther_B * np.log10(T))) - 0.7
        else:
            T_C = T - 273.15
            if check and np.any(T_C <= self.vogel_c):
                bad = float(np.broadcast_to(T, T_C.shape)[T_C <= self.vogel_c].flat[0])
                raise ValueError(
                    f"OilProperties.kinematic_viscosity: T = {bad!r} is not allowed with the "
                    f"Vogel law; T must be > {self.vogel_c + 273.15:g} K (c = {self.vogel_c:g} °C)"
                )
            nu = np.exp(self.vogel_a + self.vogel_b / (T_C - self.vogel_c))
        return result(nu)

    def kinematic_viscosity(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Kinematic viscosity ν [m²/s] (Walther or Vogel, see the class docstring).

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            As :meth:`kinematic_viscosity_cSt`.

        Returns
        -------
        float or ndarray
            ν [m²/s].

        Examples
        --------
        docs/data.md §2.5: 5.2 mm²/s at 80 °C.

        >>> from correlations.properties import REFERENCE_OIL
        >>> round(float(REFERENCE_OIL.kinematic_viscosity(353.15)) * 1e6, 1)
        5.2
        """
        return result(as_array(self.kinematic_viscosity_cSt(T, check=check)) * 1.0e-6)

    def dynamic_viscosity(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Dynamic viscosity μ = ρ ν [Pa s].

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for bad T.

        Returns
        -------
        float or ndarray
            μ [Pa s].

        Examples
        --------
        docs/data.md §2.5: 28.1 mPa s at 20 °C.

        >>> from correlations.properties import REFERENCE_OIL
        >>> round(float(REFERENCE_OIL.dynamic_viscosity(293.15)) * 1e3, 1)
        28.1
        """
        return result(
            as_array(self.density(T, check=check))
            * as_array(self.kinematic_viscosity(T, check=False))
        )
