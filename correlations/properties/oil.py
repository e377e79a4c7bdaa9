"""The damper oil: :class:`OilProperties` and the two oils of the model.

Temperatures in kelvin, SI units throughout (the viscosity laws, in
:mod:`~correlations.properties.oil_viscosity`, work in cSt = mm²/s
internally, as they are published, and return m²/s).

Sources (docs/data.md §2; provenance tags as there: [S] sourced,
[T] textbook-standard, [C] computed, [A] assumed, [U] unverified):

* oil viscosity: Walther / ASTM D341 simple form [S], Vogel [T];
* oil density: linear expansion, α = 7·10⁻⁴ 1/K (Incropera Table A.5,
  engine oil, β = 0.70·10⁻³ 1/K) [S], ρ₁₅ = 870 kg/m³ [A];
* oil c_p: Watson–Nelson / Cragoe (API Technical Data Book) [S];
* oil k: 0.133 − 7·10⁻⁵ (T − 293.15) W/m K, ±10 % [A] (recommendation of
  docs/data.md §2.4; the §2.5 table uses Cragoe's 1/SG form instead, which
  differs by < 0.5 % over −30…120 °C).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .._checks import as_array, check_validity, result
from .constants import BTU_PER_LB_F, T_15C, T_20C, _check_T
from .oil_viscosity import OilViscosityLaws

__all__ = [
    "VALIDITY",
    "OilProperties",
    "REFERENCE_OIL",
    "MIL_H_5606",
]

#: Validity ranges {property: {variable: (lo, hi)}}, closed intervals, T in K.
VALIDITY: dict[str, dict[str, tuple[float, float]]] = {
    # Watson–Nelson: API 10–70, -18 to 260 °C (docs/data.md §2.4 [S]).
    "OilProperties.specific_heat": {"T": (255.15, 533.15)},
}


@dataclass(frozen=True)
class OilProperties(OilViscosityLaws):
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
