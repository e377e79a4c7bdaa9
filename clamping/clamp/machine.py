"""The fixture path from a clamp's contact to the machine, and the machine side (a sink or a lumped mass).

See :mod:`clamping.clamp` for how the composition layer turns them into
conduction paths (docs/model.md §9, docs/data.md §6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .common import ClampError, _WithMixin, _fmt, _non_negative, _positive, _set, _temperature

__all__ = [
    "FixturePath",
    "Machine",
    "MachineBoundary",
    "MachineMass",
]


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
