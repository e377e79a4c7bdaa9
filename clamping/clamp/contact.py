"""A clamp of the damper in the test machine: its contact, conductances and weights over segments.

Frames and the paths a clamp adds: :mod:`clamping.clamp` (docs/model.md §9).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from dataclasses import KW_ONLY, dataclass

import numpy as np

from .common import (
    ABS_TOL_M,
    CONTACT_CONDUCTANCE_DEFAULT,
    CONTACT_CONDUCTANCE_RANGE,
    FACE_TARGETS,
    TARGETS,
    ClampError,
    Target,
    _WithMixin,
    _fmt,
    _non_negative,
    _positive,
    _real,
    _set,
)
from .machine import FixturePath, Machine, MachineBoundary, MachineMass

__all__ = ["Clamp"]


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

