"""The paper's sensitivity study and local derivatives of the probe temperatures.

**Group study** (Ramos et al. 2005 §5; docs/model.md §7). Each correlation
group's coefficient is multiplied by ``factor`` in turn, through
``heat_transfer.scale.<group>`` (``internal``, ``disc``, ``external``,
``free``, ``gas_gap``), and the relative change of each probe's temperature
rise is recorded:

    s_g,p = (ΔT_p(scaled g) − ΔT_p) / ΔT_p,    ΔT_p = T_p − T_ini.

The groups are ranked by the largest |s| over the probes. The paper found
≈ 10 % for the internal oil flow, ≈ 20 % for the external air flow and < 3 %
for the rest (doubling, factor 2).

**Local derivatives.** For any numeric configuration key p (the keys of
:func:`fvthermal.studies.params.key_kind`), central differences

    dT_p/dp ≈ (T_p(p + h) − T_p(p − h)) / (2h),   h = rel_step · |p|  (rel_step if p = 0),

falling back to a one-sided difference when p − h or p + h is outside the
key's allowed range. Also reported: the elasticity (p/ΔT_p) dT_p/dp, the
relative change of the rise per relative change of p. A parameter the model
does not use gives exactly zero (the runs are deterministic).

The default solver is ``periodic-steady`` (the stabilisation temperatures,
≈ 0.05–0.2 s a run); ``periodic`` gives the value at the end of the test.

>>> from fvthermal.damper.config import load_config
>>> study = group_study(load_config(), factor=2.0, groups=("disc", "external"))
>>> study["ranking"]
['external', 'disc']
"""

from __future__ import annotations

import math

from ..errors import ConfigError
from ._common import SCALE_GROUPS, initial_K, parameter_value, probe_run, set_parameters

__all__ = ["SCALE_GROUPS", "group_study", "local_derivatives", "sensitivity_report"]


def _rises(probes_K: dict, T0: float) -> dict:
    return {p: T - T0 for p, T in probes_K.items()}


def group_study(cfg, factor: float = 2.0, *, groups=SCALE_GROUPS, solver: str = "periodic-steady") -> dict:
    """Scale each correlation group by ``factor`` in turn; the relative change of every probe's rise.

    Returns
    -------
    dict
        ``base_K`` (probe -> K), ``T_ini_K``, ``factor``, ``groups`` (group ->
        ``{probes_K, relative_change: {probe: s}, max_abs}``) and ``ranking``
        (groups, largest max |s| first).
    """
    if not (isinstance(factor, (int, float)) and math.isfinite(factor) and factor > 0 and factor != 1):
        raise ConfigError(f"--factor = {factor!r}: allowed a finite number > 0 other than 1")
    for g in groups:
        if g not in SCALE_GROUPS:
            raise ConfigError(f"sensitivity group {g!r}: allowed {', '.join(SCALE_GROUPS)}")
    T0 = initial_K(cfg)
    base = probe_run(cfg, solver)
    rise0 = _rises(base, T0)
    for p, r in rise0.items():
        if not abs(r) > 1e-9:
            raise ConfigError(f"probe {p} does not rise above the initial temperature ({r:.3g} K): no relative change to form")
    out = {}
    for g in groups:
        key = f"heat_transfer.scale.{g}"
        cur = parameter_value(cfg, key)
        probes = probe_run(set_parameters(cfg, {key: cur * factor}), solver)
        rel = {p: (probes[p] - T0 - rise0[p]) / rise0[p] for p in base}
        out[g] = {"probes_K": probes, "relative_change": rel, "max_abs": max(abs(v) for v in rel.values())}
    ranking = sorted(out, key=lambda g: -out[g]["max_abs"])
    return {"base_K": base, "T_ini_K": T0, "factor": float(factor), "solver": solver, "groups": out, "ranking": ranking}


def _allowed(cfg, key, value) -> bool:
    try:
        set_parameters(cfg, {key: value})
    except ConfigError:
        return False
    return True


def local_derivatives(cfg, keys, *, rel_step: float = 1e-2, solver: str = "periodic-steady", base_K: dict | None = None) -> dict:
    """d(T_probe)/d(p) for each numeric key, by central differences (one-sided at a range limit).

    Returns
    -------
    dict
        key -> ``{value, step, scheme, dT_dp: {probe: K per unit}, elasticity: {probe: -}}``.
    """
    if not (math.isfinite(rel_step) and 0 < rel_step < 1):
        raise ConfigError(f"relative step = {rel_step!r}: allowed 0 < step < 1")
    T0 = initial_K(cfg)
    values = {k: parameter_value(cfg, k) for k in keys}  # refuses bad names before any run
    base = base_K if base_K is not None else probe_run(cfg, solver)
    out = {}
    for key, p in values.items():
        h = rel_step * abs(p) if p != 0 else rel_step
        up, down = _allowed(cfg, key, p + h), _allowed(cfg, key, p - h)
        if up and down:
            Tu = probe_run(set_parameters(cfg, {key: p + h}), solver)
            Td = probe_run(set_parameters(cfg, {key: p - h}), solver)
            d = {q: (Tu[q] - Td[q]) / (2 * h) for q in base}
            scheme = "central"
        elif up or down:
            s = h if up else -h
            Ts = probe_run(set_parameters(cfg, {key: p + s}), solver)
            d = {q: (Ts[q] - base[q]) / s for q in base}
            scheme = "forward" if up else "backward"
        else:
            raise ConfigError(f"--param {key} = {p!r}: neither {p + h!r} nor {p - h!r} is allowed; cannot differentiate")
        el = {q: (p * d[q] / (base[q] - T0) if abs(base[q] - T0) > 1e-12 else None) for q in base}
        out[key] = {"value": p, "step": h, "scheme": scheme, "dT_dp": d, "elasticity": el}
    return out


def sensitivity_report(cfg, *, factor: float = 2.0, params=(), rel_step: float = 1e-2, solver: str = "periodic-steady",
                       groups=SCALE_GROUPS) -> dict:
    """The JSON object of ``fvthermal sensitivity``: the group study and the derivatives of ``params``."""
    for k in params:  # refuse bad names before the (longer) group study
        parameter_value(cfg, k)
    study = group_study(cfg, factor, groups=groups, solver=solver)
    study["derivatives"] = local_derivatives(cfg, params, rel_step=rel_step, solver=solver, base_K=study["base_K"]) if params else {}
    return study
