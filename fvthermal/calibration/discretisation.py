"""The discretisation error of the mesh a run used, estimated from one refinement level finer.

Every refinable part of the layout (``fvthermal layouts``) gets twice its segments (a graded subdivision
``{n, ratio}`` twice its ``n``); the model is solved again with the periodic-steady solver (the stabilisation
temperatures, a fraction of a second to a few seconds) and each probe's change ``ΔT = T_fine − T_mesh`` gives the
error of the mesh the run used, with the order p = 1 of a finite-volume network whose moving overlaps (the oil
level, the rod's wetted length) converge at first order (observed 1-3 on the reference damper, docs/validation.md):

    e_mesh ≈ ΔT · r^p / (r^p − 1) = 2 ΔT   (r = 2, p = 1; Celik et al. 2008, J. Fluids Eng. 130, 078001)

The factor 2 makes the estimate conservative for p > 1. A run whose largest |e_mesh| exceeds the tolerance
(0.2 K, the criterion of the ``recommended`` preset's subdivision) says so; a fit would otherwise absorb it.
"""

from __future__ import annotations

import math

__all__ = ["TOLERANCE_K", "ORDER", "refined_config", "discretisation_error", "format_discretisation"]

#: The tolerance of the mesh [K]: every probe within this of the extrapolated value.
TOLERANCE_K = 0.2
#: The order assumed when one extra level is all there is (conservative for the observed 1-3).
ORDER = 1.0


def _counts(cfg) -> dict:
    """{part: count or graded table} of every refinable part, the configuration's or the layout's default."""
    from ..damper.layouts import load_layout

    spec = load_layout(cfg.get("layout"))
    user = cfg.get("subdivision") or {}
    out = {}
    for p in spec.tree.get("part", []):
        name = p.get("name")
        if name in spec.refinable_parts():
            out[name] = user.get(name, p.get("subdivision", 1))
    return out


def _double(v):
    if isinstance(v, dict):
        if "n" in v:
            return {**v, "n": 2 * int(v["n"])}
        return None  # explicit fractions: not refinable by a count
    return 2 * int(v)


def refined_config(cfg, factor: int = 2):
    """``cfg`` with every refinable part's segment count multiplied by 2 (None when a part has explicit fractions)."""
    over = {}
    for part, v in _counts(cfg).items():
        d = _double(v)
        if d is None:
            return None
        over[f"subdivision.{part}"] = d
    return cfg.with_overrides(**over)


def discretisation_error(cfg, probes_K: dict | None = None, *, solver: str = "periodic-steady",
                         tolerance_K: float = TOLERANCE_K) -> dict | None:
    """The estimated discretisation error of ``cfg``'s mesh per probe [K] (see the module docstring).

    ``probes_K``: the probes of ``cfg`` with ``solver`` when already computed (saves one run).
    Returns ``{"error_K": {probe: e}, "max_abs_K", "tolerance_K", "exceeds", "volumes", "volumes_fine",
    "subdivision_fine", "order", "text"}``, or None when the mesh cannot be refined by a count.
    """
    from ..damper.model import build_model
    from ..damper.run import run_model

    fine = refined_config(cfg)
    if fine is None:
        return None
    if probes_K is None:
        m = build_model(cfg)
        probes_K = dict(run_model(m, solver).probes_K)
        n0 = len(m.volume_names)
    else:
        n0 = len(build_model(cfg).volume_names)
    mf = build_model(fine)
    Tf = dict(run_model(mf, solver).probes_K)
    r = 2.0
    fac = r**ORDER / (r**ORDER - 1.0)
    err = {p: fac * (probes_K[p] - Tf[p]) for p in probes_K if p in Tf}  # T_mesh - T_exact, estimated
    mx = max((abs(v) for v in err.values() if math.isfinite(v)), default=0.0)
    out = {"error_K": err, "max_abs_K": mx, "tolerance_K": tolerance_K, "exceeds": mx > tolerance_K,
           "volumes": n0, "volumes_fine": len(mf.volume_names), "subdivision_fine": _counts(fine), "order": ORDER,
           "solver": solver}
    out["text"] = format_discretisation(out)
    return out


def format_discretisation(d: dict) -> str:
    """One line for people: the mesh's estimated error per probe, and whether it exceeds the tolerance."""
    cells = ", ".join(f"{p} {v:+.2f} K" for p, v in d["error_K"].items())
    if d["exceeds"]:
        return (f"the mesh ({d['volumes']} volumes) is not converged: estimated discretisation error of the "
                f"stabilisation temperatures (T_mesh − T_exact, "
                f"from one level finer, {d['volumes_fine']} volumes, order {d['order']:g}) {cells}; largest "
                f"{d['max_abs_K']:.2f} K > {d['tolerance_K']:g} K: refine (--rod/--pt/--tube/--guide; physics = "
                f"\"recommended\" comes converged) before fitting constants to these temperatures")
    return (f"the mesh ({d['volumes']} volumes) is converged to {d['max_abs_K']:.2f} K <= {d['tolerance_K']:g} K "
            f"(one level finer, {d['volumes_fine']} volumes)")
