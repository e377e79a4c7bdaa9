"""geometry: damper dimensions -> parts, segments, moving lengths and zone overlaps.

A plain library (numpy only; trimesh for solids): it never imports fvthermal.
"""

from .materials import MATERIALS, Material, material_from_dict
from .subdivision import Edges, GeometryError, Graded, Segments, Subdivision, Uniform, parse_subdivision

__all__ = [
    "MATERIALS",
    "Edges",
    "GeometryError",
    "Graded",
    "Material",
    "Segments",
    "Subdivision",
    "Uniform",
    "material_from_dict",
    "parse_subdivision",
]
