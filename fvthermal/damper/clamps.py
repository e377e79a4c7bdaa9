"""Clamps of the test machine on a compiled layout (docs/model.md §9; the ``clamping`` package describes them).

A clamp only adds ordinary conduction paths: from the gripped segments of a part (weighted by the contact length
in each) through the contact conductance in series with the fixture (``clamping.Clamp.series_conductance``) to the
machine, a boundary at a fixed temperature or a heat capacity with its own loss to the room.
"""

from __future__ import annotations

import numpy as np

import clamping

from ..errors import ConfigError
from ..network import Boundary, Conduction, Solid

__all__ = ["add_clamps"]


def add_clamps(net, R, raw: list, amb: str, T_amb: float) -> tuple:
    """Add the clamps of ``raw`` (``[[clamp]]`` tables) to network ``net`` of resolved layout ``R``; returns them."""
    extents = {n: (float(p.edges[0]), float(p.edges[-1])) for n, p in R.parts.items()}
    try:
        clamps = clamping.validate_clamps(clamping.clamps_from_dicts(raw), extents)
    except ValueError as exc:
        raise ConfigError("; ".join(line.strip() for line in str(exc).splitlines() if line.strip())) from None
    for c in clamps:
        part = R.parts[c.target]
        Gs = c.series_conductance(2 * float(part.r_out[0]))
        if isinstance(c.machine, clamping.MachineMass):
            mname = f"clamp.{c.name}.machine"
            net.add(Solid(mname, c.machine.heat_capacity))
            net.add(Conduction(f"clamp.{c.name}.room", mname, amb, c.machine.hA_room))
        else:
            mname = f"clamp.{c.name}"
            net.add(Boundary(mname, c.machine.temperature(T_amb)))
        w = c.distribute(part.edges) if c.is_axial else np.eye(1, part.segments.n)[0]
        for nm, wi in zip(part.names, w):
            if wi > 0:
                net.add(Conduction(f"clamp.{c.name}:{nm}", nm, mname, Gs * wi))
    return tuple(clamps)
