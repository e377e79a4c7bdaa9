"""Clamps of the damper in the test machine and their conductances.

In a thermal stability test the damper sits in a hydraulic test machine: the
rod top is clamped to the load-cell adapter under the crosshead and the body
(bottom eye / reserve-tube base, or a clamp around the reserve tube) to the
actuator. Ramos et al. (2005) neglected the heat conducted into these clamps
and named it as their model's main missing piece (docs/model.md §9).

A clamp only ever adds ordinary conduction paths. The composition layer turns
each :class:`Clamp` into

* one contact path from every damper segment lying under the contact to a
  fixture node, of conductance ``w_i * h_c * A`` where the weights
  ``w_i = clamp.distribute(edges)`` are the fractions of the contact length
  in each segment and ``A = clamp.contact_area(diameter)``;
* one fixture path from the fixture node to the machine side, of conductance
  ``clamp.fixture.conductance = k A / L``;
* the machine side itself: a fixed-temperature boundary
  (:class:`MachineBoundary`) or a lumped mass with its own convection to the
  room (:class:`MachineMass`).

With a massless fixture node the two paths in series conduct
``clamp.series_conductance(diameter)``.

Frames
------
``"rod"``
    ``position`` is measured along the rod from its lower (piston) end [m].
``"reserve_tube"``
    ``position`` is measured from the outer bottom of the reserve tube upward
    (the body frame) [m].
``"base"``
    The contact is the outer face of the reserve-tube base (bottom cap); it
    has no axial extent, ``position`` and ``contact_length`` are ``None``.

This module imports numpy only; it knows nothing of the damper.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping
from dataclasses import KW_ONLY, dataclass
from typing import Any, Literal, Self, get_args

import numpy as np

__all__ = [
    "ABS_TOL_M",
    "AXIAL_TARGETS",
    "FACE_TARGETS",
    "CONTACT_CONDUCTANCE_DEFAULT",
    "CONTACT_CONDUCTANCE_RANGE",
    "TARGETS",
    "Clamp",
    "ClampError",
    "FixturePath",
    "Machine",
    "MachineBoundary",
    "MachineMass",
    "Target",
    "validate_clamps",
]

Target = str
"""The damper part a clamp grips: the name of a part of the damper's layout (``rod``, ``reserve_tube``, ``base``,
``pressure_tube``...). The composition layer checks it against the layout's parts (:func:`validate_clamps`)."""

TARGETS: tuple[str, ...] = ("rod", "reserve_tube", "base")
"""The twin-tube's usual targets (any part of a layout is allowed)."""

FACE_TARGETS: tuple[str, ...] = ("base",)
"""Targets gripped by a face (the whole contact conductance goes to that part's volume; no position)."""

AXIAL_TARGETS: tuple[str, ...] = ("rod", "reserve_tube")
"""The twin-tube's axial targets; every target not in :data:`FACE_TARGETS` is gripped over an axial interval."""

CONTACT_CONDUCTANCE_DEFAULT: float = 3000.0
"""Default contact conductance h_c [W/m² K].

[A] Recommendation of docs/data.md §6 for a bolted or clamped steel–steel
joint in air, based on Incropera Table 3.1 (stainless steel, R'' = 0.7–25e-4
m² K/W), the Cooper–Mikic–Yovanovich plastic-contact estimate (≈ 3e3 W/m² K
at 1 MPa for turned steel) and Jungnickel (2010) (≈ 1.7e4 W/m² K). It is
uncertain by an order of magnitude: treat it as a calibration parameter.
"""

CONTACT_CONDUCTANCE_RANGE: tuple[float, float] = (500.0, 20_000.0)
"""Documented plausible range of h_c [W/m² K] (docs/data.md §6, [A]).

Values outside it are accepted (oily interfaces reach 1e4–1e5 W/m² K); the
range is documentation, not a limit.
"""

ABS_TOL_M: float = 1e-9
"""Absolute tolerance on axial positions [m] (1 nm).

Used when checking that a contact lies inside its part and whether two
contacts overlap, so that a contact placed flush with a part's end (computed
as ``L - l/2 + l/2``) or two contacts that touch are not refused for a
rounding error.
"""


class ClampError(ValueError):
    """An invalid clamp description or an inconsistent set of clamps."""


# --------------------------------------------------------------------------
# validation helpers
# --------------------------------------------------------------------------


def _fmt(value: Any) -> str:
    return repr(value)


def _real(owner: str, field: str, value: Any, unit: str) -> float:
    """Coerce ``value`` to a finite float, refusing bools, strings, NaN, inf."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} is not a number; "
            f"allowed: a finite number [{unit}]"
        )
    out = float(value)
    if not math.isfinite(out):
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} is not finite; allowed: a finite number [{unit}]"
        )
    return out


def _positive(owner: str, field: str, value: Any, unit: str) -> float:
    out = _real(owner, field, value, unit)
    if out <= 0.0:
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} {unit}; allowed: finite and > 0 {unit}"
        )
    return out


def _non_negative(owner: str, field: str, value: Any, unit: str, hint: str = "") -> float:
    out = _real(owner, field, value, unit)
    if out < 0.0:
        raise ClampError(
            f"{owner}: {field} = {_fmt(value)} {unit}; "
            f"allowed: finite and >= 0 {unit}{hint}"
        )
    return out


def _temperature(owner: str, field: str, value: Any) -> float | None:
    if value is None:
        return None
    return _positive(owner, field, value, "K")


def _set(obj: object, name: str, value: Any) -> None:
    object.__setattr__(obj, name, value)


class _WithMixin:
    """``with_(**changes)``: a validated copy (``dataclasses.replace``)."""

    def with_(self, **changes: Any) -> Self:
        """Return a copy with ``changes`` applied, validated again.

        Equivalent to ``dataclasses.replace(self, **changes)``.
        """
        return dataclasses.replace(self, **changes)  # type: ignore[type-var, no-any-return]


# --------------------------------------------------------------------------
# fixture and machine side
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class FixturePath(_WithMixin):
    """Conduction path through the fixture, from the clamp contact to the machine.

    A steel adapter or bracket modelled as a straight bar.

    Parameters
    ----------
    length : float
        Conduction length L from the contact to the machine side [m], > 0.
    area : float
        Cross-section A of the conducting path [m²], > 0.
    conductivity : float
        Thermal conductivity k of the fixture material [W/m K], >= 0.
    name : str, optional
        Label for printing.

    Notes
    -----
    The conductance of a bar of uniform section with isothermal ends and
    adiabatic sides (Incropera, *Fundamentals of Heat and Mass Transfer*,
    eq. 3.6, R = L/(kA)):

    .. math:: G = k A / L \\quad [\\mathrm{W/K}]

    Convection from the fixture's sides is neglected (it is attached to a
    machine that is much larger than the damper).

    Examples
    --------
    >>> round(FixturePath(length=0.1, area=1e-3, conductivity=45.0).conductance, 12)
    0.45
    """

    length: float
    area: float
    conductivity: float
    name: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise ClampError(f"FixturePath: name = {_fmt(self.name)} is not a string")
        owner = f"fixture {self.name!r}" if self.name else "fixture"
        _set(self, "length", _positive(owner, "length", self.length, "m"))
        _set(self, "area", _positive(owner, "area", self.area, "m²"))
        _set(self, "conductivity", _non_negative(owner, "conductivity", self.conductivity, "W/m K"))

    @property
    def conductance(self) -> float:
        """Conductance G = k A / L [W/K]."""
        return self.conductivity * self.area / self.length


@dataclass(frozen=True)
class MachineBoundary(_WithMixin):
    """The machine side as a large isothermal sink.

    Parameters
    ----------
    T : float or None, optional
        The sink temperature [K], > 0. ``None`` (the default) means "the
        ambient temperature of the test", resolved by the composition layer
        (see :meth:`temperature`).

    Notes
    -----
    docs/data.md §6 [A]: "both fixtures as large isothermal sinks at
    T_amb + δ". A load-cell adapter or actuator of several kg of steel bolted
    to a machine frame of hundreds of kg barely warms in a test.

    Examples
    --------
    >>> MachineBoundary().temperature(298.15)
    298.15
    >>> MachineBoundary(T=300.0).temperature(298.15)
    300.0
    """

    T: float | None = None

    def __post_init__(self) -> None:
        _set(self, "T", _temperature("MachineBoundary", "T", self.T))

    def temperature(self, T_ambient: float) -> float:
        """The sink temperature [K]: ``T``, or ``T_ambient`` if ``T`` is None."""
        return float(T_ambient) if self.T is None else self.T


@dataclass(frozen=True)
class MachineMass(_WithMixin):
    """The machine side as a lumped thermal mass with convection to the room.

    Parameters
    ----------
    heat_capacity : float
        Heat capacity C = m c_p of the fixture/machine part that warms [J/K],
        > 0 (5 kg of steel: 5 × 434 ≈ 2.2e3 J/K).
    hA_room : float
        Conductance from the mass to the room air, h × A [W/K], >= 0.
    T_initial : float or None, optional
        Initial temperature [K], > 0; ``None`` means the ambient temperature
        of the test (see :meth:`initial_temperature`).

    Notes
    -----
    The mass obeys C dT/dt = Q_in − hA_room (T − T_room), the room being the
    ambient of the test. With ``hA_room = 0`` it only stores heat.

    Examples
    --------
    >>> m = MachineMass(heat_capacity=2170.0, hA_room=0.5)
    >>> m.time_constant
    4340.0
    >>> m.initial_temperature(298.15)
    298.15
    """

    heat_capacity: float
    hA_room: float
    T_initial: float | None = None

    def __post_init__(self) -> None:
        _set(self, "heat_capacity", _positive("MachineMass", "heat_capacity", self.heat_capacity, "J/K"))
        _set(self, "hA_room", _non_negative("MachineMass", "hA_room", self.hA_room, "W/K"))
        _set(self, "T_initial", _temperature("MachineMass", "T_initial", self.T_initial))

    @property
    def time_constant(self) -> float:
        """C / hA_room [s]; ``inf`` when ``hA_room`` is 0."""
        return math.inf if self.hA_room == 0.0 else self.heat_capacity / self.hA_room

    def initial_temperature(self, T_ambient: float) -> float:
        """The initial temperature [K]: ``T_initial``, or ``T_ambient`` if None."""
        return float(T_ambient) if self.T_initial is None else self.T_initial


Machine = MachineBoundary | MachineMass
"""The machine side of a clamp."""


# --------------------------------------------------------------------------
# the clamp
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Clamp(_WithMixin):
    """A clamp of the damper in the test machine.

    Parameters
    ----------
    name : str
        Unique, readable name (``"rod_top"``), used in heat-path names.
    target : {"rod", "reserve_tube", "base"}
        The damper part gripped.
    position : float or None
        Axial position of the contact's centre [m]: along the rod from its
        lower end for ``"rod"``; from the outer bottom of the reserve tube
        upward for ``"reserve_tube"``; must be None (or 0, stored as None)
        for ``"base"``. The contact's lower end must be >= 0.
    contact_length : float or None
        Axial length l of the contact [m], > 0, for ``"rod"`` and
        ``"reserve_tube"``; must be None for ``"base"``.
    contact_conductance : float, keyword-only
        Thermal contact conductance h_c [W/m² K], >= 0; default 3000, plausible
        range 500–20 000 (docs/data.md §6: Incropera Table 3.1, Yovanovich,
        Jungnickel). A calibration parameter.
    contact_perimeter : float or None, keyword-only
        Gripped perimeter [m], > 0, for a clamp that does not grip the whole
        circumference (a V-block). None: π × the gripped diameter.
    contact_area_override : float or None, keyword-only
        Contact area [m²], > 0, overriding perimeter × length (a threaded
        joint: thread-flank area × 0.3–0.5) or, for ``"base"``, the area of
        the gripped face. None: computed from the gripped diameter (π d l, or
        π d²/4 for ``"base"``). At most one of ``contact_perimeter`` and
        ``contact_area_override`` may be given. (The method
        :meth:`contact_area` returns the area in use.)
    fixture : FixturePath, keyword-only
        The conduction path from the contact to the machine side.
    machine : MachineBoundary or MachineMass, keyword-only
        The machine side; default ``MachineBoundary()`` (a sink at the ambient
        temperature of the test).

    Notes
    -----
    Contact conductance over the contact area A (Incropera §3.1.4,
    R''_tc = 1/h_c):

    .. math:: G_c = h_c A, \\qquad A = P\\,l = \\pi d\\,l

    and, in series with the fixture (G_f = k A_f / L_f), the conductance from
    the damper surface to the machine side:

    .. math:: G_s = \\left(\\frac{1}{G_c} + \\frac{1}{G_f}\\right)^{-1}
              = \\frac{G_c G_f}{G_c + G_f}

    which is 0 when either is 0.

    Examples
    --------
    >>> c = Clamp("rod_top", "rod", position=0.3875, contact_length=0.025,
    ...           fixture=FixturePath(0.1, 1e-3, 45.0))
    >>> c.interval()
    (0.375, 0.4)
    >>> round(c.contact_area(0.022), 9)      # π × 22 mm × 25 mm [m²]
    0.001727876
    >>> round(c.contact_conductance_total(0.022), 4)   # h_c A [W/K]
    5.1836
    >>> round(c.series_conductance(0.022), 4)          # with k A / L = 0.45 W/K
    0.4141
    >>> c.distribute([0.0, 0.2, 0.38, 0.4]).tolist()
    [0.0, 0.2, 0.8]
    """

    name: str
    target: Target
    position: float | None = None
    contact_length: float | None = None
    _: KW_ONLY
    fixture: FixturePath
    machine: Machine = dataclasses.field(default_factory=MachineBoundary)
    contact_conductance: float = CONTACT_CONDUCTANCE_DEFAULT
    contact_perimeter: float | None = None
    contact_area_override: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ClampError(f"Clamp: name = {_fmt(self.name)} is not allowed; allowed: a non-empty string")
        owner = f"clamp {self.name!r}"
        if not isinstance(self.target, str) or not self.target.isidentifier():
            raise ClampError(f"{owner}: target = {_fmt(self.target)} is not allowed; allowed: the name of a part "
                             f"(e.g. {', '.join(repr(t) for t in TARGETS)})")
        if not isinstance(self.fixture, FixturePath):
            raise ClampError(
                f"{owner}: fixture = {_fmt(self.fixture)} is not allowed; allowed: a FixturePath"
            )
        if not isinstance(self.machine, (MachineBoundary, MachineMass)):
            raise ClampError(
                f"{owner}: machine = {_fmt(self.machine)} is not allowed; "
                "allowed: a MachineBoundary or a MachineMass"
            )
        lo, hi = CONTACT_CONDUCTANCE_RANGE
        _set(
            self,
            "contact_conductance",
            _non_negative(
                owner,
                "contact_conductance",
                self.contact_conductance,
                "W/m²K",
                hint=f" (typical {lo:g}–{hi:g} W/m²K)",
            ),
        )
        if self.contact_perimeter is not None and self.contact_area_override is not None:
            raise ClampError(
                f"{owner}: contact_perimeter = {_fmt(self.contact_perimeter)} and contact_area_override = "
                f"{_fmt(self.contact_area_override)} are both given; allowed: at most one of them"
            )
        if self.contact_area_override is not None:
            _set(
                self,
                "contact_area_override",
                _positive(owner, "contact_area_override", self.contact_area_override, "m²"),
            )

        if self.target == "base":
            if self.position is not None:
                pos = _real(owner, "position", self.position, "m")
                if pos != 0.0:
                    raise ClampError(
                        f"{owner}: position = {_fmt(self.position)} m is not allowed on target 'base' "
                        "(the contact is the base's outer face); allowed: None or 0"
                    )
                _set(self, "position", None)
            if self.contact_length is not None:
                raise ClampError(
                    f"{owner}: contact_length = {_fmt(self.contact_length)} m is not allowed on "
                    "target 'base' (a face has no axial length); allowed: None; give contact_area_override "
                    "or let it be computed from the base diameter"
                )
            if self.contact_perimeter is not None:
                raise ClampError(
                    f"{owner}: contact_perimeter = {_fmt(self.contact_perimeter)} m is not allowed on "
                    "target 'base'; allowed: None (give contact_area_override instead)"
                )
            return

        if self.position is None:
            raise ClampError(
                f"{owner}: position is missing; allowed: the contact centre [m] along the "
                f"{self.target!r} frame, a finite number"
            )
        if self.contact_length is None:
            raise ClampError(f"{owner}: contact_length is missing; allowed: finite and > 0 [m]")
        _set(self, "position", _real(owner, "position", self.position, "m"))
        _set(self, "contact_length", _positive(owner, "contact_length", self.contact_length, "m"))
        if self.contact_perimeter is not None:
            _set(
                self,
                "contact_perimeter",
                _positive(owner, "contact_perimeter", self.contact_perimeter, "m"),
            )
        z_lo = self.position - 0.5 * self.contact_length
        if z_lo < -ABS_TOL_M:
            raise ClampError(
                f"{owner}: position = {self.position!r} m with contact_length = "
                f"{self.contact_length!r} m puts the contact's lower end at {z_lo!r} m; allowed: "
                f"position >= contact_length/2 (the {self.target!r} frame starts at 0)"
            )

    # -- geometry of the contact -------------------------------------------

    @property
    def owner(self) -> str:
        """``"clamp '<name>'"``, the prefix of every message about this clamp."""
        return f"clamp {self.name!r}"

    @property
    def is_axial(self) -> bool:
        """True for ``"rod"`` and ``"reserve_tube"``: the contact is an axial interval."""
        return self.target not in FACE_TARGETS

    def interval(self) -> tuple[float, float]:
        """The contact's (z_lo, z_hi) along its target's axis [m].

        ``(position − l/2, position + l/2)``; ``(0.0, 0.0)`` for ``"base"``
        (the outer face of the base is the origin of the body frame).
        """
        if not self.is_axial:
            return (0.0, 0.0)
        assert self.position is not None and self.contact_length is not None
        half = 0.5 * self.contact_length
        return (self.position - half, self.position + half)

    def contact_area(self, diameter: float | None = None) -> float:
        """Contact area A [m²].

        ``contact_area_override`` if given; else P l on the rod or the reserve
        tube, with P = ``contact_perimeter`` or π d; else π d²/4 on the base.

        Parameters
        ----------
        diameter : float, optional
            Diameter d of the gripped surface [m] (the rod diameter, the
            reserve tube's outer diameter, or the base's outer diameter),
            supplied by the composition layer; not needed when
            ``contact_area_override`` is given.
        """
        if self.contact_area_override is not None:
            return self.contact_area_override
        if diameter is None:
            raise ClampError(
                f"{self.owner}: the gripped diameter is needed to compute the contact area "
                "(no contact_area_override given)"
            )
        d = _positive(self.owner, "diameter", diameter, "m")
        if self.target == "base":
            return math.pi * d * d / 4.0
        assert self.contact_length is not None
        perimeter = self.contact_perimeter if self.contact_perimeter is not None else math.pi * d
        return perimeter * self.contact_length

    def contact_conductance_total(self, diameter: float | None = None) -> float:
        """Conductance of the whole contact, G_c = h_c A [W/K].

        Parameters
        ----------
        diameter : float, optional
            Diameter of the gripped surface [m] (the rod diameter, the reserve
            tube's outer diameter, or the base's outer diameter); not needed
            when ``contact_area_override`` is given.
        """
        return self.contact_conductance * self.contact_area(diameter)

    def series_conductance(self, diameter: float | None = None) -> float:
        """Conductance from the damper surface to the machine side [W/K].

        G_s = 1 / (1/(h_c A) + 1/G_fixture), 0 if either conductance is 0
        (resistances in series, Incropera §3.1.3).

        Parameters
        ----------
        diameter : float, optional
            Diameter of the gripped surface [m]; see
            :meth:`contact_conductance_total`.
        """
        g_c = self.contact_conductance_total(diameter)
        g_f = self.fixture.conductance
        if g_c == 0.0 or g_f == 0.0:
            return 0.0
        return g_c * g_f / (g_c + g_f)

    def distribute(self, edges: Iterable[float]) -> np.ndarray:
        """Fraction of the contact length lying in each segment of the target.

        Parameters
        ----------
        edges : array_like of float
            Axial segment edges of the target part [m], strictly increasing,
            at least two, in the same frame as ``position``.

        Returns
        -------
        numpy.ndarray
            ``len(edges) − 1`` weights w_i = |[z_lo, z_hi] ∩ [e_i, e_i+1]| / l,
            non-negative, summing to 1. Segment i receives the contact
            conductance ``w_i h_c A``.

        Raises
        ------
        ClampError
            If the edges are invalid, if the contact is not entirely within
            ``[edges[0], edges[-1]]`` (to within :data:`ABS_TOL_M`), or if the
            target is ``"base"`` (a face: its whole conductance goes to the
            base volume).
        """
        if not self.is_axial:
            raise ClampError(
                f"{self.owner} on target 'base' grips a face, not an axial interval: its whole "
                "contact conductance goes to the base volume; distribute() applies to 'rod' "
                "and 'reserve_tube' only"
            )
        e = _check_edges(self.owner, edges)
        z_lo, z_hi = self.interval()
        if z_lo < e[0] - ABS_TOL_M or z_hi > e[-1] + ABS_TOL_M:
            raise ClampError(
                f"{self.owner}: contact [{z_lo!r}, {z_hi!r}] m is not entirely within the "
                f"{self.target!r} part's extent [{float(e[0])!r}, {float(e[-1])!r}] m"
            )
        overlap = np.clip(np.minimum(z_hi, e[1:]) - np.maximum(z_lo, e[:-1]), 0.0, None)
        total = float(overlap.sum())
        if total <= 0.0:  # a contact shorter than the tolerance, just outside the part
            raise ClampError(
                f"{self.owner}: contact [{z_lo!r}, {z_hi!r}] m does not overlap the "
                f"{self.target!r} part's extent [{float(e[0])!r}, {float(e[-1])!r}] m"
            )
        # total equals contact_length to within the tolerance (the contact is
        # inside the part); dividing by it makes the weights sum to 1.
        return overlap / total


def _check_edges(owner: str, edges: Iterable[float]) -> np.ndarray:
    try:
        e = np.asarray(edges, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ClampError(f"{owner}: edges are not an array of numbers ({exc})") from None
    if e.ndim != 1 or e.size < 2:
        raise ClampError(
            f"{owner}: edges of shape {e.shape} are not allowed; allowed: a 1-D array of at least 2 edges"
        )
    if not np.all(np.isfinite(e)):
        raise ClampError(f"{owner}: edges {e.tolist()} are not all finite")
    if not np.all(np.diff(e) > 0.0):
        raise ClampError(f"{owner}: edges {e.tolist()} are not strictly increasing")
    return e


# --------------------------------------------------------------------------
# a set of clamps
# --------------------------------------------------------------------------


def validate_clamps(
    clamps: Iterable[Clamp],
    part_extents: Mapping[str, tuple[float, float] | None],
) -> tuple[Clamp, ...]:
    """Check a set of clamps against the parts of a damper.

    Parameters
    ----------
    clamps : iterable of Clamp
    part_extents : mapping
        target → (z_min, z_max) [m] of the part available on the damper, in
        the target's frame. For ``"base"`` only the presence of the key
        matters (its value may be None).

    Returns
    -------
    tuple of Clamp
        The clamps, unchanged, if all checks pass.

    Raises
    ------
    ClampError
        Listing every problem (one line, joined by "; "), each naming the clamps concerned: duplicate
        names; a clamp on a part that is not there (target missing from
        ``part_extents``); a contact outside its part; two contacts that
        overlap on the same target by more than :data:`ABS_TOL_M` (touching
        is allowed); two clamps on the base (they would claim the same face).

    Examples
    --------
    >>> f = FixturePath(0.1, 1e-3, 45.0)
    >>> a = Clamp("a", "rod", 0.39, 0.02, fixture=f)
    >>> b = Clamp("b", "rod", 0.37, 0.02, fixture=f)   # [0.36, 0.38]: touches a
    >>> len(validate_clamps([a, b], {"rod": (0.0, 0.4)}))
    2
    """
    clamps = tuple(clamps)
    problems: list[str] = []
    for c in clamps:
        if not isinstance(c, Clamp):
            raise ClampError(f"validate_clamps: {_fmt(c)} is not a Clamp")

    seen: dict[str, int] = {}
    for c in clamps:
        seen[c.name] = seen.get(c.name, 0) + 1
    for name, n in seen.items():
        if n > 1:
            problems.append(f"clamp name {name!r} is used {n} times; names must be unique")

    for c in clamps:
        if c.target not in part_extents:
            problems.append(
                f"{c.owner}: target {c.target!r} is not a part of this damper "
                f"(available: {', '.join(repr(k) for k in part_extents) or 'none'})"
            )
            continue
        if not c.is_axial:
            continue
        ext = part_extents[c.target]
        try:
            z_min, z_max = (float(v) for v in ext)  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise ClampError(
                f"validate_clamps: part_extents[{c.target!r}] = {_fmt(ext)} is not a (z_min, z_max) pair"
            ) from None
        if not (math.isfinite(z_min) and math.isfinite(z_max) and z_min < z_max):
            raise ClampError(
                f"validate_clamps: part_extents[{c.target!r}] = {_fmt(ext)} is not allowed; "
                "allowed: finite z_min < z_max [m]"
            )
        z_lo, z_hi = c.interval()
        if z_lo < z_min - ABS_TOL_M or z_hi > z_max + ABS_TOL_M:
            half = 0.5 * float(c.contact_length or 0.0)
            lo_ok, hi_ok = z_min + half, z_max - half
            allowed = (f"{_g(lo_ok)} <= position_m <= {_g(hi_ok)} m" if lo_ok <= hi_ok
                       else f"contact_length_m <= {_g(z_max - z_min)} m")
            problems.append(
                f"{c.owner}: position_m = {_g(c.position)} m with contact_length_m = {_g(c.contact_length)} m puts "
                f"the contact at [{_g(z_lo)}, {_g(z_hi)}] m, outside the {c.target!r} part's extent "
                f"[{_g(z_min)}, {_g(z_max)}] m; allowed: {allowed}"
            )

    for i, a in enumerate(clamps):
        for b in clamps[i + 1 :]:
            if a.target != b.target:
                continue
            if not a.is_axial:
                problems.append(
                    f"{a.owner} and {b.owner} both grip the 'base' face: "
                    "two clamps claiming the same surface twice"
                )
                continue
            (a_lo, a_hi), (b_lo, b_hi) = a.interval(), b.interval()
            overlap = min(a_hi, b_hi) - max(a_lo, b_lo)
            if overlap > ABS_TOL_M:
                problems.append(
                    f"{a.owner} [{a_lo!r}, {a_hi!r}] m and {b.owner} [{b_lo!r}, {b_hi!r}] m overlap "
                    f"by {overlap!r} m on {a.target!r}: two clamps claiming the same surface twice"
                )
    if problems:
        raise ClampError("; ".join(problems))
    return clamps


def _g(x) -> str:
    """A length for a message: 6 significant digits, no float noise (``0.3875``, not ``0.38749999999999996``)."""
    return f"{float(x):.6g}"
