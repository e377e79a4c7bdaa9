"""Oil thermal expansion on a compiled layout (docs/model.md §3, the option ``oil.thermal_expansion``).

The oil's mass is fixed and its volume follows rho(T): the excess dV_th = sum_i V_i(x) (rho_0 / rho(T_i) - 1) moves
the free surface that the layout's ``[expansion]`` table names, by delta = dV_th / A of the reservoir. Where the oil
lies below the gas (a twin-tube's reserve chamber) the surface rises; where it lies above a floating piston (a
monotube) the piston and the gas's upper bound move down. Overlap rows carry a shift multiplier of delta for each
bound that is that surface, and for the segments of the part it pushes; delta is refreshed whenever the coefficients
are evaluated (a slow, temperature-dependent offset of bounds that are otherwise affine in x).
"""

from __future__ import annotations

from ..errors import ConfigError

__all__ = ["expansion_setup", "zone_shift", "part_shift", "widen"]


def expansion_setup(R, cfg, liquids):
    """The expansion's description {reservoir, gas, area, dmax, sign, moves}, or None when the option is off."""
    if not cfg.get("oil.thermal_expansion"):
        return None
    ex = R.rules.get("expansion")
    if not ex or ex.get("reservoir") not in R.fluids:
        raise ConfigError(f"oil.thermal_expansion = true: layout {R.name!r} declares no [expansion] reservoir (a free "
                          f"oil surface); allowed: oil.thermal_expansion = false for this layout")
    res = R.fluids[ex["reservoir"]]
    gas = R.fluids.get(ex.get("gas"))
    if gas is None:
        raise ConfigError(f"layout {R.name!r}: [expansion] gas = {ex.get('gas')!r}: the gas space the free surface bounds")
    same = lambda a, b: all(abs(u - w) <= 1e-12 for u, w in zip(a, b))  # noqa: E731
    if same(res.hi, gas.lo):
        sign = 1.0  # the oil below the gas: its surface rises as it expands
    elif same(res.lo, gas.hi) or (ex.get("moves") and abs(res.lo[1] - gas.hi[1]) <= 1e-12 and res.lo[0] >= gas.hi[0]):
        sign = -1.0  # the oil above the gas (behind a floating piston that moves with it): the boundary moves down
    else:
        raise ConfigError(f"layout {R.name!r}: [expansion] {res.name!r} and {gas.name!r} share no bound (the free surface)")
    moves = ex.get("moves")
    if moves is not None and moves not in R.parts:
        raise ConfigError(f"layout {R.name!r}: [expansion] moves = {moves!r}: no such part")
    V = sum(float(f.volume(0.0)) for f in liquids)
    # the largest excursion that can occur (oil 300 K above its initial temperature): used only to decide which
    # segments can ever meet the moving surface
    dmax = V * float(cfg.get("oil.alpha_per_K")) * 300.0 / res.area
    return {"reservoir": res.name, "gas": gas.name, "area": res.area, "dmax": dmax, "sign": sign, "moves": moves}


def zone_shift(e, fluid) -> tuple:
    """(shift_lo, shift_hi) of a fluid's zone: its bound that is the free surface moves by shift * delta."""
    if e is None:
        return 0.0, 0.0
    sg = e["sign"]
    if fluid.name == e["reservoir"]:
        return (0.0, sg) if sg > 0 else (sg, 0.0)
    if fluid.name == e["gas"]:
        return (sg, 0.0) if sg > 0 else (0.0, sg)
    return 0.0, 0.0


def part_shift(e, part) -> float:
    """Shift of ``part``'s segments per unit delta (the floating piston the expanding oil pushes), else 0."""
    return e["sign"] if e is not None and e["moves"] == part.name else 0.0


def widen(e, lo_shift, hi_shift, s_shift=0.0) -> tuple:
    """The largest excursion applied to a row's bounds, for the exact overlap extrema over the stroke."""
    d = e["dmax"] if e else 0.0
    return d * abs(lo_shift), d * abs(hi_shift), d * abs(s_shift)
