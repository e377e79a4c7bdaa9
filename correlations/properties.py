"""Fluid properties: damper oil, air at 1 atm, and the nitrogen gas charge.

Temperatures in kelvin, SI units throughout (the oil viscosity laws work in
cSt = mm²/s internally, as they are published, and return m²/s).

Sources (docs/data.md §2–§3; provenance tags as there: [S] sourced,
[T] textbook-standard, [C] computed, [A] assumed, [U] unverified):

* oil viscosity: Walther / ASTM D341 simple form [S], Vogel [T];
* oil density: linear expansion, α = 7·10⁻⁴ 1/K (Incropera Table A.5,
  engine oil, β = 0.70·10⁻³ 1/K) [S], ρ₁₅ = 870 kg/m³ [A];
* oil c_p: Watson–Nelson / Cragoe (API Technical Data Book) [S];
* oil k: 0.133 − 7·10⁻⁵ (T − 293.15) W/m K, ±10 % [A] (recommendation of
  docs/data.md §2.4; the §2.5 table uses Cragoe's 1/SG form instead, which
  differs by < 0.5 % over −30…120 °C);
* air: Sutherland's laws [T] (F. M. White, *Viscous Fluid Flow*, 2nd ed.,
  McGraw-Hill 1991, Tables 1-2 and 1-3), ideal gas, linear c_p [T];
  within 2 % of CoolProp 250–450 K (docs/data.md §3, tested);
* nitrogen: Sutherland's laws with White's N₂ constants [T/U], c_p = 1040
  J/kg K [C].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from ._checks import as_array, check_validity, require_positive, result

__all__ = [
    "VALIDITY",
    "T_15C",
    "T_20C",
    "BTU_PER_LB_F",
    "STANDARD_ATMOSPHERE",
    "GAS_CONSTANT_AIR",
    "GAS_CONSTANT_AIR_DRY",
    "GAS_CONSTANT_NITROGEN",
    "CV_AIR",
    "CV_NITROGEN",
    "OilProperties",
    "REFERENCE_OIL",
    "MIL_H_5606",
    "air_density",
    "air_dynamic_viscosity",
    "air_kinematic_viscosity",
    "air_conductivity",
    "air_specific_heat",
    "air_prandtl",
    "air_expansion_coefficient",
    "nitrogen_density",
    "nitrogen_dynamic_viscosity",
    "nitrogen_kinematic_viscosity",
    "nitrogen_conductivity",
    "nitrogen_specific_heat",
    "nitrogen_prandtl",
]

#: 15 °C and 20 °C in kelvin.
T_15C = 288.15
T_20C = 293.15
#: 1 BTU/(lb °F) in J/(kg K) (International Table BTU, exact).
BTU_PER_LB_F = 4186.8
#: Standard atmosphere [Pa].
STANDARD_ATMOSPHERE = 101325.0
#: Specific gas constant of air [J/(kg K)], as used by Ramos et al. (2005),
#: nomenclature "R air constant, = 287 J/kg K" (docs/model.md §5).
GAS_CONSTANT_AIR = 287.0
#: Specific gas constant of dry air [J/(kg K)], 8.314462618 / 0.0289647,
#: used by :func:`air_density` (docs/data.md §3).
GAS_CONSTANT_AIR_DRY = 287.05
#: Specific gas constant of N₂ [J/(kg K)], 8.314462618 / 0.0280134 (docs/model.md §5).
GAS_CONSTANT_NITROGEN = 296.8
#: Specific heat at constant volume of N₂ [J/(kg K)] (docs/data.md §3; the gas energy equation, docs/model.md §5).
CV_NITROGEN = 743.0
#: Specific heat at constant volume of air [J/(kg K)], c_p 1005 less R 287 near 300 K (docs/data.md §3).
CV_AIR = 718.0

#: Validity ranges {property: {variable: (lo, hi)}}, closed intervals, T in K.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    # Watson–Nelson: API 10–70, -18 to 260 °C (docs/data.md §2.4 [S]).
    "OilProperties.specific_heat": {"T": (255.15, 533.15)},
    # Sutherland's laws, White (1991) Tables 1-2/1-3: about ±2 % over these
    # ranges [U: ranges recalled, not retrieved]; checked against CoolProp
    # 250–450 K in the tests.
    "air_dynamic_viscosity": {"T": (170.0, 1900.0)},
    "air_conductivity": {"T": (170.0, 1700.0)},
    # c_p = 1005 + 0.1 (T - 300): ±0.5 % over 250–450 K (docs/data.md §3).
    "air_specific_heat": {"T": (250.0, 450.0)},
    "nitrogen_dynamic_viscosity": {"T": (100.0, 1500.0)},
    "nitrogen_conductivity": {"T": (100.0, 1500.0)},
    # constant c_p within 1 % over 250–450 K (Incropera Table A.4, N₂).
    "nitrogen_specific_heat": {"T": (250.0, 450.0)},
}


def _check_T(func: str, T: np.ndarray) -> None:
    require_positive(func, "T", T)


# --------------------------------------------------------------------------- oil


def _loglog(nu_cSt: float) -> float:
    return math.log10(math.log10(nu_cSt + 0.7))


@dataclass(frozen=True)
class OilProperties:
    r"""Temperature-dependent properties of a damper oil.

    Viscosity, either

    * ``"walther"`` (ASTM D341, simple form):
      log10(log10(ν + 0.7)) = A − B log10(T), ν in cSt (mm²/s), T in K; or
    * ``"vogel"``: ν = exp(a + b / (T_C − c)), ν in cSt, T_C and c in °C;

    density ρ(T) = ρ₁₅ [1 − α (T − 288.15)];
    specific heat (Watson–Nelson) c_p = (0.388 + 0.00045 T_F)/√SG BTU/lb°F
    (×4186.8 J/kg K), T_F in °F, which is linear in T
    (:meth:`specific_heat_linear`);
    conductivity k = k₂₀ − k' (T − 293.15).

    Parameters
    ----------
    name : str
        A label.
    walther_A, walther_B : float or None
        Walther coefficients [-] (T in K, ν in cSt); B > 0. Required when
        ``viscosity_model == "walther"``.
    rho15 : float
        Density at 15 °C [kg/m³], > 0.
    alpha : float
        Linear density coefficient α [1/K], > 0.
    specific_gravity : float
        Specific gravity (60 °F/60 °F) used by Watson–Nelson [-], > 0.
    viscosity_model : {"walther", "vogel"}
        Which viscosity law :meth:`kinematic_viscosity` uses.
    vogel_a, vogel_b, vogel_c : float or None
        Vogel coefficients (a [-], b [°C], c [°C]); b > 0. Required when
        ``viscosity_model == "vogel"``.
    conductivity_20C : float
        k at 20 °C [W/(m K)], > 0.
    conductivity_slope : float
        k' = −dk/dT [W/(m K²)], >= 0.

    Raises
    ------
    ValueError
        On construction, naming the field and the value, when a number is not
        finite or not positive, when the viscosity model is unknown, or when
        the coefficients of the selected model are missing.

    Notes
    -----
    A two-point Walther fit of a polymer-thickened high-VI oil is poor at low
    temperature (docs/data.md §2.2: the 5606 fit gives 201 cSt at −40 °C,
    the datasheet 495); fit Vogel to three points
    (:meth:`from_vogel_three_points`). The simple Walther form loses accuracy
    below ν ≈ 2 cSt (ASTM D341 full form).

    References
    ----------
    ASTM D341 (Walther); H. Vogel, Phys. Z. 22 (1921) 645; K. M. Watson,
    E. F. Nelson, Ind. Eng. Chem. 25 (1933) 880 and API Technical Data Book
    (c_p); docs/data.md §2.

    Examples
    --------
    The reference oil at 40 °C (docs/data.md §2.5: ν = 15.0 mm²/s,
    ρ = 855 kg/m³, c_p = 1952 J/kg K, Pr = 190):

    >>> T = 313.15
    >>> round(float(REFERENCE_OIL.kinematic_viscosity(T)) * 1e6, 1)
    15.0
    >>> round(float(REFERENCE_OIL.density(T))), round(float(REFERENCE_OIL.specific_heat(T)))
    (855, 1952)
    >>> round(float(REFERENCE_OIL.prandtl(T)))
    190
    """

    name: str = "oil"
    walther_A: float | None = None
    walther_B: float | None = None
    rho15: float = 870.0
    alpha: float = 7.0e-4
    specific_gravity: float = 0.87
    viscosity_model: Literal["walther", "vogel"] = "walther"
    vogel_a: float | None = None
    vogel_b: float | None = None
    vogel_c: float | None = None
    conductivity_20C: float = 0.133
    conductivity_slope: float = 7.0e-5

    def __post_init__(self) -> None:
        if self.viscosity_model not in ("walther", "vogel"):
            raise ValueError(
                f"OilProperties: viscosity_model = {self.viscosity_model!r} is not allowed; "
                "viscosity_model must be one of ['walther', 'vogel']"
            )

        def number(field: str, *, positive: bool = True, nonnegative: bool = False) -> None:
            value = getattr(self, field)
            ok = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(
                value, bool
            )
            ok = ok and math.isfinite(value)
            if ok and positive:
                ok = value > 0
            if ok and nonnegative:
                ok = value >= 0
            if not ok:
                need = "> 0" if positive else (">= 0" if nonnegative else "finite")
                raise ValueError(
                    f"OilProperties: {field} = {value!r} is not allowed; "
                    f"{field} must be a finite number {need}"
                )

        for field in ("rho15", "alpha", "specific_gravity", "conductivity_20C"):
            number(field)
        number("conductivity_slope", positive=False, nonnegative=True)
        for field, positive in (
            ("walther_A", False),
            ("walther_B", True),
            ("vogel_a", False),
            ("vogel_b", True),
            ("vogel_c", False),
        ):
            if getattr(self, field) is not None:
                number(field, positive=positive)
        needed = ("walther_A", "walther_B") if self.viscosity_model == "walther" else (
            "vogel_a",
            "vogel_b",
            "vogel_c",
        )
        for field in needed:
            if getattr(self, field) is None:
                raise ValueError(
                    f"OilProperties: {field} = None is not allowed with "
                    f"viscosity_model = {self.viscosity_model!r}; give the {field} coefficient"
                )
        if not isinstance(self.name, str):
            raise ValueError(f"OilProperties: name = {self.name!r} is not allowed; name must be a str")

    # ---------------------------------------------------------------- builders

    @classmethod
    def from_two_points(
        cls,
        nu1_cSt: float,
        T1_K: float,
        nu2_cSt: float,
        T2_K: float,
        **fields: Any,
    ) -> OilProperties:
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
    ) -> OilProperties:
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

    # ---------------------------------------------------------------- properties

    def density(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Density ρ = ρ₁₅ [1 − α (T − 288.15)] [kg/m³].

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for non-finite or non-positive T.

        Returns
        -------
        float or ndarray
            ρ [kg/m³].

        Examples
        --------
        docs/data.md §2.5: 830 kg/m³ at 80 °C.

        >>> round(float(REFERENCE_OIL.density(353.15)))
        830
        """
        T = as_array(T)
        if check:
            _check_T("OilProperties.density", T)
        return result(self.rho15 * (1.0 - self.alpha * (T - T_15C)))

    def expansion_coefficient(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Volumetric expansion coefficient β = −(1/ρ) dρ/dT = α / [1 − α (T − 288.15)] [1/K].

        Exact for the linear density law (free convection in oil uses it);
        equal to α at 15 °C.

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for non-finite or non-positive T.

        Returns
        -------
        float or ndarray
            β [1/K].

        Examples
        --------
        >>> float(REFERENCE_OIL.expansion_coefficient(288.15))
        0.0007
        """
        T = as_array(T)
        if check:
            _check_T("OilProperties.expansion_coefficient", T)
        return result(self.alpha / (1.0 - self.alpha * (T - T_15C)))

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

        >>> round(float(REFERENCE_OIL.dynamic_viscosity(293.15)) * 1e3, 1)
        28.1
        """
        return result(
            as_array(self.density(T, check=check))
            * as_array(self.kinematic_viscosity(T, check=False))
        )

    def specific_heat_linear(self) -> tuple[float, float, float]:
        """Coefficients (c0, c1, T0) with c_p(T) = c0 + c1 (T − T0) exactly, T0 = 293.15 K.

        Watson–Nelson is linear in T_F = 1.8 (T − 273.15) + 32:
        c0 = (0.388 + 0.00045·68)·4186.8/√SG, c1 = 0.00045·1.8·4186.8/√SG.
        Use it for the internal energy u(T) = ∫ c dT (never c(T)·T with T in
        kelvin: docs/model.md §5).

        Examples
        --------
        >>> c0, c1, T0 = REFERENCE_OIL.specific_heat_linear()
        >>> round(c0, 1), round(c1, 4), T0
        (1879.0, 3.6359, 293.15)
        """
        root = math.sqrt(self.specific_gravity)
        c0 = (0.388 + 0.00045 * 68.0) * BTU_PER_LB_F / root
        c1 = 0.00045 * 1.8 * BTU_PER_LB_F / root
        return c0, c1, T_20C

    def specific_heat(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Specific heat c_p = (0.388 + 0.00045 T_F)/√SG × 4186.8 [J/(kg K)] (Watson–Nelson).

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for bad T; warn outside −18 to 260 °C
            (255.15–533.15 K), the range of the correlation (API 10–70) [S].

        Returns
        -------
        float or ndarray
            c_p [J/(kg K)].

        References
        ----------
        K. M. Watson, E. F. Nelson, Ind. Eng. Chem. 25 (1933) 880; API
        Technical Data Book; docs/data.md §2.4 [S].

        Examples
        --------
        docs/data.md §2.4: 1879 J/kg K at 20 °C, 2170 at 100 °C (SG 0.87).

        >>> [round(float(c)) for c in REFERENCE_OIL.specific_heat([293.15, 373.15])]
        [1879, 2170]
        """
        T = as_array(T)
        if check:
            func = "OilProperties.specific_heat"
            _check_T(func, T)
            check_validity(func, VALIDITY[func], {"T": T})
        T_F = 1.8 * (T - 273.15) + 32.0
        return result((0.388 + 0.00045 * T_F) * BTU_PER_LB_F / math.sqrt(self.specific_gravity))

    def specific_internal_energy(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Specific internal energy u(T) − u(293.15 K) = ∫ c_p dT [J/kg] (exact for the linear c_p).

        For a liquid c_v ≈ c_p; differences u(T_up) − u(T_i) are what the
        oil-chamber energy balance advects (docs/model.md §5).

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            As :meth:`specific_heat`.

        Returns
        -------
        float or ndarray
            u(T) − u(T0) [J/kg], T0 = 293.15 K.

        Examples
        --------
        From 20 to 100 °C: c_p at 60 °C times 80 K.

        >>> round(float(REFERENCE_OIL.specific_internal_energy(373.15)))
        161953
        """
        T = as_array(T)
        if check:
            func = "OilProperties.specific_heat"
            _check_T("OilProperties.specific_internal_energy", T)
            check_validity(func, VALIDITY[func], {"T": T})
        c0, c1, T0 = self.specific_heat_linear()
        d = T - T0
        return result(d * (c0 + 0.5 * c1 * d))

    def conductivity(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Thermal conductivity k = k₂₀ − k' (T − 293.15) [W/(m K)].

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for bad T.

        Returns
        -------
        float or ndarray
            k [W/(m K)]; ±10 % [A] (docs/data.md §2.4).

        Examples
        --------
        >>> round(float(REFERENCE_OIL.conductivity(373.15)), 4)
        0.1274
        """
        T = as_array(T)
        if check:
            _check_T("OilProperties.conductivity", T)
        return result(self.conductivity_20C - self.conductivity_slope * (T - T_20C))

    def prandtl(self, T: ArrayLike, *, check: bool = True) -> Any:
        """Prandtl number μ c_p / k [-].

        Parameters
        ----------
        T : float or array_like
            Temperature [K], > 0.
        check : bool
            Raise ValueError for bad T; warn where c_p does.

        Returns
        -------
        float or ndarray
            Pr [-].

        Examples
        --------
        docs/data.md §2.5: 71 at 80 °C.

        >>> round(float(REFERENCE_OIL.prandtl(353.15)))
        71
        """
        mu = as_array(self.dynamic_viscosity(T, check=check))
        cp = as_array(self.specific_heat(T, check=check))
        return result(mu * cp / as_array(self.conductivity(T, check=False)))


#: The reference damper oil, mineral ISO VG 15 class [A] (docs/data.md §2.2,
#: §2.5, §8): ν40 = 15.0, ν100 = 3.6 cSt, Walther A = 9.1246, B = 3.6249 (the
#: rounded coefficients the §2.5 table was computed with; the exact two-point
#: fit differs by < 0.1 %), ρ₁₅ = 870 kg/m³ [A], α = 7·10⁻⁴ 1/K [S], SG = 0.87;
#: Vogel alternative through 0/40/100 °C: a = −2.3265, b = 763.58,
#: c = −111.67 °C [C] (select with dataclasses.replace(REFERENCE_OIL,
#: viscosity_model="vogel")).
REFERENCE_OIL = OilProperties(
    name="reference damper oil (VG 15 class, 15.0/3.6 cSt) [A]",
    walther_A=9.1246,
    walther_B=3.6249,
    rho15=870.0,
    alpha=7.0e-4,
    specific_gravity=0.87,
    vogel_a=-2.3265,
    vogel_b=763.58,
    vogel_c=-111.67,
)

#: MIL-H-5606 type hydraulic / damper fluid, Phillips 66 X/C 5606J datasheet
#: [S] (docs/data.md §2.1): ν40 = 13.5, ν100 = 5.1 cSt (two-point Walther
#: fit, A = 5.9228, B = 2.3485 [C]), SG(60 °F) = 0.871, so ρ₁₅ = 0.871 × 999.0
#: = 870.1 kg/m³ [C]; α = 7·10⁻⁴ 1/K [A]. The Walther fit underestimates the
#: cold viscosity of this polymer-thickened oil (201 cSt at −40 °C against the
#: datasheet's 495); the Vogel coefficients, fitted here through 495 cSt at
#: −40 °C, 13.5 at 40 °C and 5.1 at 100 °C [C], give 2320 cSt at −54 °C
#: against the datasheet's 2450: prefer viscosity_model="vogel" below 0 °C.
MIL_H_5606 = OilProperties(
    name="MIL-H-5606 type (Phillips 66 X/C 5606J, 13.5/5.1 cSt) [S]",
    walther_A=5.922814883184920,
    walther_B=2.348491651890655,
    rho15=870.1,
    alpha=7.0e-4,
    specific_gravity=0.871,
    vogel_a=-0.9482841070379289,
    vogel_b=564.1417947993704,
    vogel_c=-118.86960247177898,
)


# --------------------------------------------------------------------------- air


def _sutherland(T: np.ndarray, x0: float, T0: float, S: float) -> np.ndarray:
    return x0 * (T / T0) ** 1.5 * (T0 + S) / (T + S)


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


# --------------------------------------------------------------------------- nitrogen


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
