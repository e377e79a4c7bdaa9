"""Solid materials of a damper: density, specific heat, conductivity, emissivity.

Values from ``docs/data.md`` §4.3 of the project's data survey, each with its
provenance: [S] sourced, [T] textbook, [A] assumed (copied here so that the
package stands alone).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Material", "MATERIALS", "material_from_dict"]


@dataclass(frozen=True)
class Material:
    """A solid of density ``rho`` [kg/m³], specific heat ``cp`` [J/kg K], conductivity ``k`` [W/m K].

    ``emissivity`` [-] of its outer surface (used only when radiation is on).
    """

    name: str
    rho: float
    cp: float
    k: float
    emissivity: float = 0.9
    source: str = ""

    def __post_init__(self):
        from .subdivision import GeometryError

        for f in ("rho", "cp", "k"):
            v = getattr(self, f)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise GeometryError(f"material {self.name!r}: {f} = {v!r}, allowed: a finite number > 0")
        if not (0 <= self.emissivity <= 1):
            raise GeometryError(f"material {self.name!r}: emissivity = {self.emissivity!r}, allowed: 0..1")


MATERIALS = {
    # Incropera Table A.1 (300 K) [S]; painted emissivity 0.85-0.95 [T]
    "AISI1010": Material("AISI1010", 7832.0, 434.0, 63.9, 0.9, "Incropera Table A.1, 300 K [S]; painted eps [T]"),
    # C45 / AISI 1045 rod, hard chrome 20 um (thermally negligible) [T/A]
    "C45": Material("C45", 7850.0, 480.0, 48.0, 0.08, "AISI 1045 [T/A]; chrome eps 0.05-0.10 [T]"),
    # sintered iron 6.6-7.0 g/cm3, porosity lowers k [A]
    "sintered_Fe": Material("sintered_Fe", 6800.0, 450.0, 30.0, 0.5, "sintered Fe [A] (Causton 1995: porosity lowers k)"),
    # PTFE band: DynTherM PTFECable (rho, k) [S], cp [T]
    "PTFE": Material("PTFE", 2170.0, 1050.0, 0.25, 0.9, "DynTherM PTFECable (rho, k) [S], cp [T]"),
}


def material_from_dict(name: str, d: dict) -> Material:
    """A material from ``{rho_kg_m3, cp_J_kgK, k_W_mK[, emissivity]}`` (a TOML table)."""
    from .subdivision import GeometryError

    allowed = {"rho_kg_m3", "cp_J_kgK", "k_W_mK", "emissivity", "source"}
    unknown = set(d) - allowed
    if unknown:
        raise GeometryError(f"materials.{name}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
    for k in ("rho_kg_m3", "cp_J_kgK", "k_W_mK"):
        if k not in d:
            raise GeometryError(f"materials.{name}.{k} is required")
    return Material(name, d["rho_kg_m3"], d["cp_J_kgK"], d["k_W_mK"], d.get("emissivity", 0.9), d.get("source", "user"))
