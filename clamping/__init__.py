"""clamping: clamps of a damper in the test machine and their conductances.

A plain library (numpy only): clamp descriptions (where on the damper, the
contact area and conductance, the fixture path, the machine side) and their
conductance formulas. A clamp only ever adds ordinary conduction paths; the
composition layer turns each clamp into a contact path from every damper
segment under the contact to a fixture node (weights from
:meth:`Clamp.distribute`) and a fixture path to the machine side.

>>> from clamping import reference_clamps
>>> [c.name for c in reference_clamps(rod_length=0.4)]
['rod_top', 'base']
"""

from .clamp import (
    ABS_TOL_M,
    AXIAL_TARGETS,
    FACE_TARGETS,
    CONTACT_CONDUCTANCE_DEFAULT,
    CONTACT_CONDUCTANCE_RANGE,
    TARGETS,
    Clamp,
    ClampError,
    FixturePath,
    Machine,
    MachineBoundary,
    MachineMass,
    Target,
    validate_clamps,
)
from .config import (
    CLAMP_KEYS,
    FIXTURE_KEYS,
    MACHINE_KEYS,
    clamp_from_dict,
    clamp_to_dict,
    clamps_from_dicts,
)
from .reference import (
    BASE_BRACKET,
    BASE_MACHINE_MASS,
    REFERENCE_PROVENANCE,
    ROD_TOP_ADAPTER,
    ROD_TOP_CONTACT_LENGTH,
    Provenance,
    reference_clamps,
)

__all__ = [
    "ABS_TOL_M",
    "AXIAL_TARGETS",
    "FACE_TARGETS",
    "BASE_BRACKET",
    "BASE_MACHINE_MASS",
    "CLAMP_KEYS",
    "CONTACT_CONDUCTANCE_DEFAULT",
    "CONTACT_CONDUCTANCE_RANGE",
    "FIXTURE_KEYS",
    "MACHINE_KEYS",
    "REFERENCE_PROVENANCE",
    "ROD_TOP_ADAPTER",
    "ROD_TOP_CONTACT_LENGTH",
    "TARGETS",
    "Clamp",
    "ClampError",
    "FixturePath",
    "Machine",
    "MachineBoundary",
    "MachineMass",
    "Provenance",
    "Target",
    "clamp_from_dict",
    "clamp_to_dict",
    "clamps_from_dicts",
    "reference_clamps",
    "validate_clamps",
]
