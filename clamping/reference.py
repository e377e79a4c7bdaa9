"""Reference clamps of the damper in a thermal-stability test machine.

Two clamps (docs/data.md §6, "Typical test-machine arrangement", [A]: no
public test procedure was retrieved that states them):

* ``rod_top``: the rod end threaded (M12–M14) or collet-clamped into the
  load-cell adapter under the crosshead;
* ``base``: the body's bottom eye / reserve-tube base clamped or pinned to
  the servo-hydraulic actuator, modelled as a contact over the outer face of
  the reserve-tube base.

Both go to the machine through a steel fixture and, by default, end in a
large isothermal sink at the ambient temperature of the test
(docs/data.md §6: "both fixtures as large isothermal sinks at T_amb + δ",
δ = 0 here).

Provenance tags (those of docs/data.md): **[S]** sourced, **[T]**
textbook-standard, **[C]** computed, **[A]** assumed (engineering judgement,
not measured). Every number is listed in :data:`REFERENCE_PROVENANCE`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .clamp import (
    CONTACT_CONDUCTANCE_DEFAULT,
    Clamp,
    ClampError,
    FixturePath,
    MachineBoundary,
    MachineMass,
)
from .clamp.common import _positive

__all__ = [
    "BASE_BRACKET",
    "BASE_MACHINE_MASS",
    "Provenance",
    "REFERENCE_PROVENANCE",
    "ROD_TOP_ADAPTER",
    "ROD_TOP_CONTACT_LENGTH",
    "reference_clamps",
]


@dataclass(frozen=True)
class Provenance:
    """Where a reference number comes from.

    Parameters
    ----------
    quantity : str
    value : float or None
        None when the value depends on the damper (see ``source``).
    unit : str
    tag : str
        ``"S"``, ``"T"``, ``"C"``, ``"A"`` or a combination (``"T/A"``).
    source : str
    """

    quantity: str
    value: float | None
    unit: str
    tag: str
    source: str


STEEL_CONDUCTIVITY: float = 45.0
"""k of the steel fixtures [W/m K]. [T/A] C45 / AISI 1045, 45–51 W/m K
(docs/data.md §4.3); the low end is taken."""

STEEL_CP: float = 434.0
"""c_p of plain carbon steel at 300 K [J/kg K]. [T] Incropera Table A.1
(docs/data.md §4.3)."""

ROD_TOP_CONTACT_LENGTH: float = 0.025
"""Length of the rod-top contact [m]. [A] thread / collet engagement of an
M12–M14 rod end in the load-cell adapter (docs/data.md §6)."""

ROD_TOP_ADAPTER: FixturePath = FixturePath(
    length=0.1, area=1.0e-3, conductivity=STEEL_CONDUCTIVITY, name="load_cell_adapter"
)
"""Steel load-cell adapter: L = 0.1 m [A], A = 1e-3 m² [A] (≈ Ø36 mm),
k = 45 W/m K [T/A]; G = 0.45 W/K."""

BASE_BRACKET: FixturePath = FixturePath(
    length=0.08, area=1.5e-3, conductivity=STEEL_CONDUCTIVITY, name="actuator_bracket"
)
"""Steel bracket from the bottom eye to the actuator rod: L = 0.08 m [A],
A = 1.5e-3 m² [A] (≈ 30 × 50 mm), k = 45 W/m K [T/A]; G = 0.84 W/K."""

BASE_MACHINE_MASS: MachineMass = MachineMass(heat_capacity=5.0 * STEEL_CP, hA_room=0.52)
"""The alternative machine side of the base clamp: 5 kg [A] of steel
(c_p 434 J/kg K [T]) → C = 2170 J/K, with hA_room = 0.04 m² [A] × 13 W/m² K
[C] (still air ≈ 6 + radiation ≈ 7, docs/data.md §8) = 0.52 W/K;
time constant ≈ 70 min, comparable to the 5000–6000 s test."""

_HC_SOURCE = (
    "docs/data.md §6 recommendation for a clamped steel-steel joint in air, "
    "range 500-20000, a calibration parameter; based on Incropera Table 3.1 [T], "
    "Cooper-Mikic-Yovanovich [T/U], Jungnickel 2010 via thermca contact.py [S]"
)

REFERENCE_PROVENANCE: tuple[Provenance, ...] = (
    Provenance("rod_top.contact_length", ROD_TOP_CONTACT_LENGTH, "m", "A",
               "thread/collet engagement of an M12-M14 rod end, docs/data.md §6"),
    Provenance("rod_top.position", None, "m", "A",
               "rod_length - contact_length/2: the contact ends flush with the rod top"),
    Provenance("rod_top.contact_conductance", CONTACT_CONDUCTANCE_DEFAULT, "W/m2K", "A", _HC_SOURCE),
    Provenance("rod_top.fixture.length", ROD_TOP_ADAPTER.length, "m", "A", "load-cell adapter"),
    Provenance("rod_top.fixture.area", ROD_TOP_ADAPTER.area, "m2", "A", "load-cell adapter, ~Ø36 mm"),
    Provenance("rod_top.fixture.conductivity", STEEL_CONDUCTIVITY, "W/mK", "T/A",
               "C45 / AISI 1045 45-51 W/mK, docs/data.md §4.3"),
    Provenance("rod_top.machine.T", None, "K", "A",
               "None = ambient: isothermal sink at T_amb, docs/data.md §6"),
    Provenance("base.contact_area", None, "m2", "A",
               "None = the whole base face, pi d^2/4 of the gripped (reserve-tube outer) "
               "diameter; 2.04e-3 m2 for the reference OD 51 mm (docs/data.md §4.2 [A])"),
    Provenance("base.contact_conductance", CONTACT_CONDUCTANCE_DEFAULT, "W/m2K", "A", _HC_SOURCE),
    Provenance("base.fixture.length", BASE_BRACKET.length, "m", "A", "bottom eye to actuator rod"),
    Provenance("base.fixture.area", BASE_BRACKET.area, "m2", "A", "bracket section ~30 x 50 mm"),
    Provenance("base.fixture.conductivity", STEEL_CONDUCTIVITY, "W/mK", "T/A",
               "C45 / AISI 1045 45-51 W/mK, docs/data.md §4.3"),
    Provenance("base.machine.T", None, "K", "A",
               "None = ambient (default base_machine='boundary'), docs/data.md §6"),
    Provenance("base.machine(mass).heat_capacity", BASE_MACHINE_MASS.heat_capacity, "J/K", "A/T",
               "5 kg [A] of steel, c_p 434 J/kgK Incropera Table A.1 [T]"),
    Provenance("base.machine(mass).hA_room", BASE_MACHINE_MASS.hA_room, "W/K", "A/C",
               "0.04 m2 [A] x 13 W/m2K [C] (still air 6 + radiation 7, docs/data.md §8)"),
)
"""Every reference number with its tag and source (value None: computed from
the damper or left to the composition layer, see the source)."""


def reference_clamps(
    rod_length: float,
    *,
    base_machine: Literal["boundary", "mass"] = "boundary",
) -> tuple[Clamp, Clamp]:
    """The reference rod-top and base clamps.

    Parameters
    ----------
    rod_length : float
        Length of the rod [m], >= 0.025 (the rod-top contact length); the
        rod-top contact is ``[rod_length − 0.025, rod_length]`` in the rod
        frame (measured from the rod's lower end).
    base_machine : {"boundary", "mass"}, optional
        The machine side of the base clamp: ``"boundary"`` (default), an
        isothermal sink at ambient as docs/data.md §6 recommends, or
        ``"mass"``, :data:`BASE_MACHINE_MASS` (5 kg of steel convecting to
        the room), to study a warming actuator.

    Returns
    -------
    (Clamp, Clamp)
        ``rod_top`` (target ``"rod"``) and ``base`` (target ``"base"``).

    Examples
    --------
    >>> rod_top, base = reference_clamps(0.4)
    >>> rod_top.interval()
    (0.375, 0.4)
    >>> round(rod_top.series_conductance(0.022), 3)   # rod Ø22 mm [W/K]
    0.414
    >>> round(base.contact_area(0.051), 6)            # base face, reserve tube OD 51 mm [m²]
    0.002043
    >>> round(base.series_conductance(0.051), 3)      # [W/K]
    0.742
    """
    L = _positive("reference_clamps", "rod_length", rod_length, "m")
    if L < ROD_TOP_CONTACT_LENGTH:
        raise ClampError(
            f"reference_clamps: rod_length = {rod_length!r} m is not allowed; "
            f"allowed: >= {ROD_TOP_CONTACT_LENGTH} m (the rod-top contact length)"
        )
    if base_machine == "boundary":
        machine = MachineBoundary()
    elif base_machine == "mass":
        machine = BASE_MACHINE_MASS
    else:
        raise ClampError(
            f"reference_clamps: base_machine = {base_machine!r} is unknown; allowed: 'boundary', 'mass'"
        )
    rod_top = Clamp(
        "rod_top",
        "rod",
        position=L - 0.5 * ROD_TOP_CONTACT_LENGTH,
        contact_length=ROD_TOP_CONTACT_LENGTH,
        contact_conductance=CONTACT_CONDUCTANCE_DEFAULT,
        fixture=ROD_TOP_ADAPTER,
        machine=MachineBoundary(),
    )
    base = Clamp(
        "base",
        "base",
        contact_conductance=CONTACT_CONDUCTANCE_DEFAULT,
        fixture=BASE_BRACKET,
        machine=machine,
    )
    return rod_top, base
