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

This package imports numpy only; it knows nothing of the damper. Modules:
:mod:`~clamping.clamp.common` (targets, contact-conductance data, the
position tolerance, :class:`ClampError` and the field checks),
:mod:`~clamping.clamp.machine` (the fixture path and the machine side),
:mod:`~clamping.clamp.contact` (:class:`Clamp`) and
:mod:`~clamping.clamp.validate` (a set of clamps against a damper's parts).
"""

from .common import (
    ABS_TOL_M,
    AXIAL_TARGETS,
    CONTACT_CONDUCTANCE_DEFAULT,
    CONTACT_CONDUCTANCE_RANGE,
    FACE_TARGETS,
    TARGETS,
    ClampError,
    Target,
)
from .contact import Clamp
from .machine import FixturePath, Machine, MachineBoundary, MachineMass
from .validate import validate_clamps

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
