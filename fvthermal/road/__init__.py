"""Road-driven heat load (docs/model.md §10): road profiles, the 7-DOF car, drives of damper models.

* :mod:`fvthermal.road.profile` — ISO 8608 road classes and the paper's polyharmonic micro-profile, streamed in
  blocks (:class:`~fvthermal.road.profile.RoadStream`), with an optional left/right coherence;
* :mod:`fvthermal.road.vehicle` — the car with cubic springs, tyres that stiffen in compression, elastic end
  stops, the on-off law or the paper's control chain, seal friction apart, degradation, load factor (knows
  nothing of dampers' insides);
* :mod:`fvthermal.road.drive` — the coupling to one damper thermal model per corner and the energy ledger.

Importing this package imports neither numba nor the damper composition; :func:`run_drive` does.
"""

from __future__ import annotations

__all__ = ["run_drive", "road_spectrum", "load_vehicle", "VehicleSim", "CornerForce", "degradation_factor", "CORNERS"]


def __getattr__(name):
    if name == "run_drive":
        from .drive import run_drive

        return run_drive
    if name in ("road_spectrum", "CORNERS"):
        from . import profile

        return getattr(profile, name)
    if name in ("load_vehicle", "VehicleSim", "CornerForce", "degradation_factor"):
        from . import vehicle

        return getattr(vehicle, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
