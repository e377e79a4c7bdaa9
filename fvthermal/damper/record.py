"""The frozen record of a compiled layout: what the damper signal, the averager and the validity report read.

:func:`layout_record` takes it from the :class:`~fvthermal.damper.compiler.LayoutCompiler` once the layout's rules are
compiled (and the convection classes frozen); the signal (:class:`~fvthermal.damper.signal.DamperSignal`) is then
built from the record alone, never from the live compiler: arrays, names, the convection paths of each method
(``method_paths``), the chambers, streams and gas space, the evaluated power rule (docs/model.md §5) and the
constants of the configuration the coefficients need.
"""

from __future__ import annotations

from dataclasses import dataclass
from operator import itemgetter
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import ConfigError
from .methods import methods, scale_groups

__all__ = ["LayoutRecord", "PowerRule", "layout_record", "method_context_constants", "scale_table"]


@dataclass(frozen=True)
class PowerRule:
    """The layout's ``power`` rule, evaluated (docs/model.md §5): the deposition of P per chamber (rows: rebound,
    bump), the piston's stream ends, the kinetic-energy stream (index, K, r_o) and the gas force."""

    has_power: bool
    coef: np.ndarray
    p_up: int = -1
    p_down: int = -1
    kin: tuple | None = None
    includes_gas: bool = False
    gas_force_area: float = 0.0


@dataclass(frozen=True)
class LayoutRecord:
    """A compiled layout, frozen (see the module text)."""

    name: str
    conv_names: tuple
    conv_methods: tuple
    method_paths: Any  # {method: indices of its convection paths}, read-only
    n_slide: int
    n_rad: int
    rows: tuple  # the 11 overlap-row columns (docs/model.md §3), in the order convection, sliding, radiation
    stroke: tuple
    classes: Any  # the frozen ConvectionClasses
    liquids: tuple  # the oil spaces (geometry fluids: volume(x), length(x))
    idx_ch: np.ndarray
    gas: Any
    idx_gas: int | None
    gas_props: tuple | None
    streams: tuple  # (name, upstream chamber, downstream chamber, rate [m²])
    friction_targets: tuple
    expansion: Any
    oil: Any
    force: Any
    ex: Any
    T_amb: float
    T_ini: float
    x0: float
    power: PowerRule
    consts: Any  # the methods' constants (context attribute -> value)
    scale: Any  # heat_transfer.scale group -> factor
    stream_density: str

    @property
    def n_conv(self) -> int:
        return len(self.conv_names)


def method_context_constants(ht) -> dict:
    """{context attribute: value} of the constants every registered convection method declares
    (``ConvectionMethod.constants``), read from the ``heat_transfer`` table ``ht`` (numbers as float)."""
    out = {}
    for m in methods():
        for attr, (key, default) in m.constants.items():
            v = ht.get(key, default)
            out[attr] = float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v
    return out


def scale_table(ht) -> dict:
    """{group: factor} from ``heat_transfer.scale`` (every group of :func:`~fvthermal.damper.methods.scale_groups`,
    default 1); an unknown group or a factor outside 0..100 is refused by name."""
    scale = dict.fromkeys(scale_groups(), 1.0)
    for k, v in (ht.get("scale") or {}).items():
        if k not in scale:
            raise ConfigError(f"heat_transfer.scale.{k}: unknown group; allowed: {', '.join(scale)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0 <= v <= 100):
            raise ConfigError(f"heat_transfer.scale.{k} = {v!r}: allowed 0..100")
        scale[k] = float(v)
    return scale


def _power_rule(c, cfg) -> PowerRule:
    """The layout's power rule with its expressions evaluated (the shares at ``alpha_bv``; docs/model.md §5)."""
    pw = c.R.rules.get("power", {})
    names = [s[0] for s in c.streams]
    up = [s[1] for s in c.streams]
    down = [s[2] for s in c.streams]
    d = cfg.get("dissipation")
    beta = float(d["beta"])
    nl = len(c.liquids)
    coef = np.zeros((2, nl))  # rows: rebound, bump; deposition of P per chamber
    if not (bool(pw.get("stream")) and nl > 0):
        return PowerRule(False, coef)
    if pw["stream"] not in names:
        raise ConfigError(f"layout {c.R.name!r}: power.stream = {pw['stream']!r}: no such stream; streams: {', '.join(names)}")
    ip = names.index(pw["stream"])
    p_up, p_down = int(up[ip]), int(down[ip])
    alpha_bv = d.get("alpha_bv")  # dissipation.alpha_bv, else the layout's alpha_bv_default
    if alpha_bv is None:
        alpha_bv = float(c.R.ns["alpha_bv_default"]) if "alpha_bv_default" in c.R.ns else 0.0
    shares_raw = pw.get("shares", {})
    for row, sgn in ((0, 1), (1, -1)):
        u = p_up if sgn > 0 else p_down
        coef[row, u] += 1.0 - beta
        leaving = [i for i in range(len(names)) if (up[i] if sgn > 0 else down[i]) == u]
        rest = 1.0
        for i in leaving:
            if names[i] in shares_raw and i != ip:
                sh = c.ev(shares_raw[names[i]], f"power.shares.{names[i]}", alpha_bv=alpha_bv)
                dest = down[i] if sgn > 0 else up[i]
                coef[row, dest] += beta * sh
                rest -= sh
        coef[row, p_down if sgn > 0 else p_up] += beta * rest
    kin = None
    if pw.get("kinetic"):
        kin = (names.index(pw["kinetic"]), float(d["kinetic_K"]), float(d["orifice_velocity_ratio"]))
    f = cfg.get("force")
    includes_gas = bool(f["includes_gas_force"])
    gas_force_area = c.ev(pw["gas_force_area"], "power.gas_force_area") if includes_gas else 0.0
    if includes_gas and c.gas is None:
        raise ConfigError(f"force.includes_gas_force = true: layout {c.R.name!r} has no gas space")
    return PowerRule(True, coef, p_up, p_down, kin, includes_gas, gas_force_area)


def layout_record(c) -> LayoutRecord:
    """The frozen record of compiler ``c`` (after its rules are compiled and ``c.classes`` frozen)."""
    cfg = c.cfg
    ht = cfg.get("heat_transfer")
    last = itemgetter(-1)  # C loops over the paths (a refined damper has ~10^5 of each)
    order = [*map(last, c.conv), *map(last, c.slide), *map(last, c.rad)]
    methods = tuple(map(itemgetter(3), c.conv))
    code = {m: k for k, m in enumerate(dict.fromkeys(methods))}
    of = np.fromiter(map(code.__getitem__, methods), dtype=np.int64, count=len(methods))
    paths = {m: np.flatnonzero(of == k) for m, k in code.items()}
    net = c.net
    return LayoutRecord(
        name=c.R.name, conv_names=tuple(map(itemgetter(0), c.conv)), conv_methods=methods,
        method_paths=MappingProxyType(paths), n_slide=len(c.slide), n_rad=len(c.rad), rows=tuple(c.rows.arrays(order)),
        stroke=tuple(c.R.stroke), classes=c.classes, liquids=tuple(c.liquids),
        idx_ch=np.array([net.index_of(f.name) for f in c.liquids], dtype=int), gas=c.gas,
        idx_gas=net.index_of(c.gas.name) if c.gas is not None else None,
        gas_props=getattr(c, "gas_props", None) if c.gas is not None else None, streams=tuple(c.streams),
        friction_targets=tuple(c.friction_targets), expansion=c.expansion, oil=c.oil, force=c.force, ex=c.ex,
        T_amb=c.T_amb, T_ini=c.T_ini, x0=c.x0, power=_power_rule(c, cfg),
        consts=MappingProxyType(method_context_constants(ht)), scale=MappingProxyType(scale_table(ht)),
        stream_density=cfg.get("dissipation")["stream_density"])
