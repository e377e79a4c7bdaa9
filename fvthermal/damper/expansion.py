"""Oil thermal expansion on a compiled layout (docs/model.md §3, the option ``oil.thermal_expansion``).

The oil's mass is fixed and its volume follows rho(T): the excess dV_th = sum_i V_i(x) (rho_0 / rho(T_i) - 1) moves
the free surface that the layout's ``[expansion]`` table names, by delta = dV_th / A of the reservoir. Where the oil
lies below the gas (a twin-tube's reserve chamber) the surface rises; where it lies above a floating piston (a
monotube) the piston and the gas's upper bound move down. Overlap rows carry a shift multiplier of delta for each
bound that is that surface, and for the segments of the part it pushes; delta is refreshed whenever the coefficients
are evaluated (a slow, temperature-dependent offset of bounds that are otherwise affine in x).
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError

__all__ = ["expansion_setup", "zone_shift", "part_shift", "widen", "reservoir_state", "reservoir_summary",
           "RESERVOIR_COLUMNS"]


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


#: The columns of ``reservoir.csv`` (fvthermal run's result folder) and of the summary's ``reservoir``: at the mean
#: extension of the test wave (period mean of x), and the extreme over the stroke at the same temperatures.
RESERVOIR_COLUMNS = ("oil_volume_m3", "oil_level_m", "oil_level_max_m", "gas_volume_m3", "gas_volume_min_m3",
                     "gas_pressure_Pa", "gas_pressure_max_Pa", "gas_force_N", "gas_force_max_N")


def _stroke_x(model) -> tuple:
    """(mean, min, max) of the extension x over one cycle of the test (or over the whole run)."""
    ex = model.excitation
    P = float(getattr(ex, "period", 0.0) or model.duration)
    t = np.linspace(0.0, P, 4097)[:-1]
    x = np.asarray(ex.x(t), dtype=float)
    return float(x.mean()), float(x.min()), float(x.max())


def reservoir_state(model, T) -> dict | None:
    """The oil's volume, the free surface, the gas volume, pressure and force over time (docs/model.md §3).

    ``T``: temperatures [K], (n_volumes,) or (n_times, n_volumes). The oil's mass is fixed; each chamber's volume
    follows m_i/rho(T_i) with m_i = rho(T_ini) V_i(x) (as the expansion itself, :func:`expansion_setup`), so the
    free surface lies at its kinematic height plus dV_th / A_res when ``oil.thermal_expansion`` is on (it stays at the
    kinematic height otherwise: the paper's fixed level). The gas (ideal, its fill mass) has the volume the surface
    leaves, V = V_geom(x) - A dV_th/A_res, and the pressure p = m R T_gas / V; the gas force is (p - p_atm) A_r on the
    rod (the layout's ``power.gas_force_area``). Arrays of shape (n_times,), or None when the layout has no gas.
    ``*_max``/``*_min``: at the extreme of the stroke where the gas is smallest (a twin-tube's rod in: the highest
    level, the least gas, the highest pressure). ``oil_level_m`` is the reservoir's bound that faces the gas: a
    twin-tube's free surface, a monotube's floating piston (body frame z [m]).
    """
    from .signal import P_ATM

    comp = getattr(model, "compiler", None)
    if comp is None or comp.gas is None:
        return None
    T = np.atleast_2d(np.asarray(T, dtype=float))
    idx = {n: i for i, n in enumerate(model.volume_names)}
    Tch = T[:, [idx[f.name] for f in comp.liquids]]
    Tg = T[:, idx[comp.gas.name]]
    oil = model.oil
    rho0 = float(oil.density(comp.T_ini, check=False))
    rho = oil.density(Tch, check=False)
    xm, xlo, xhi = _stroke_x(model)
    _, R, _, m_gas = comp.gas_props
    ex = comp.R.rules.get("expansion") or {}
    res = comp.R.fluids.get(ex.get("reservoir"))
    e = comp.expansion
    area_force = 0.0
    pw = comp.R.rules.get("power") or {}
    if pw.get("gas_force_area"):
        area_force = float(comp.ev(pw["gas_force_area"], "power.gas_force_area"))

    sign = 1.0
    if res is not None:  # which bound of the reservoir faces the gas (as expansion_setup, also with the option off)
        same = lambda a, b: all(abs(u - w) <= 1e-12 for u, w in zip(a, b))  # noqa: E731
        sign = 1.0 if same(res.hi, comp.gas.lo) else -1.0

    def at(x):
        V_i = np.array([float(f.volume(x)) for f in comp.liquids])
        vol = (V_i * rho0 / rho).sum(axis=1)  # m / rho(T), chamber by chamber
        delta = ((V_i * (rho0 / rho - 1.0)).sum(axis=1) / e["area"]) if e is not None else np.zeros(len(T))
        V_gas = float(comp.gas.volume(x)) - comp.gas.area * delta
        level = None
        if res is not None:
            up = res.hi if sign > 0 else res.lo  # the bound that faces the gas: the free surface or the floating piston
            level = up[0] + up[1] * x + (sign if e is not None else 0.0) * delta
        p = m_gas * R * Tg / V_gas
        return vol, level, V_gas, p, (p - P_ATM) * area_force

    vol, level, V, p, F = at(xm)
    # the least gas: the extreme of the stroke where the gas space is smallest
    x_small = xlo if comp.gas.dV_dx > 0 else xhi
    _, level_x, V_min, p_max, F_max = at(x_small)
    out = {"oil_volume_m3": vol, "gas_volume_m3": V, "gas_volume_min_m3": V_min, "gas_pressure_Pa": p,
           "gas_pressure_max_Pa": p_max, "gas_force_N": F, "gas_force_max_N": F_max}
    if level is not None:
        out["oil_level_m"] = level
        out["oil_level_max_m"] = level_x  # where the surface stands when the gas is smallest (twin-tube: the highest)
    return {k: out[k] for k in RESERVOIR_COLUMNS if k in out}


def reservoir_summary(state: dict) -> dict:
    """``{"final": {column: value}, "peak": {column: value}}`` of :func:`reservoir_state` (peak: the largest
    value over the run; for a volume the smallest gas volume)."""
    final = {k: float(v[-1]) for k, v in state.items()}
    peak = {k: float(np.min(v) if k.startswith("gas_volume") else np.max(v)) for k, v in state.items()}
    return {"final": final, "peak": peak}
