"""Shared helpers: reading a numeric configuration parameter, running the model for its probes."""

from __future__ import annotations

import math
import re

import numpy as np

from ..errors import ConfigError

__all__ = ["initial_K", "parameter_value", "set_parameters", "numeric_key", "probe_run", "SCALE_GROUPS"]

#: The correlation groups of ``heat_transfer.scale.<group>`` (docs/model.md §7).
SCALE_GROUPS = ("internal", "disc", "external", "free", "gas_gap")

_INDEX = re.compile(r"\[(\d+)\]")


def initial_K(cfg) -> float:
    """The initial temperature of the test (``test.initial_K``, default the ambient), K."""
    T = cfg.get("test.initial_K")
    return float(T if T is not None else cfg.get("test.ambient_K"))


def _schema_kind(key: str) -> str:
    from ..damper.config import SCHEMA

    node = SCHEMA
    for part in key.split("."):
        node = node.get(_INDEX.sub("", part)) if isinstance(node, dict) else None
    if not isinstance(node, tuple) or not node:
        raise ConfigError(f"{key}: unknown configuration key")
    typ = node[0]
    if typ is bool:
        return "bool"
    if typ is str:
        return "text"
    if typ is int or typ is object:
        return "integer"
    return "number"


def numeric_key(key: str, option: str = "--param", cfg=None) -> None:
    """Refuse a key that is not a numeric configuration value of ``cfg`` (default: the reference damper)."""
    from ..studies.params import key_kind

    try:
        kind, _ = key_kind(key, cfg)
    except ConfigError as exc:
        raise ConfigError(str(exc).replace("--param", option, 1)) from None
    except (ValueError, TypeError):  # a schema entry key_kind does not know: classify it by its type here
        kind = _schema_kind(key)
    if kind not in ("number", "integer"):
        raise ConfigError(f"{option} {key}: a {kind} value; allowed: a numeric configuration key")
    if kind == "integer":
        raise ConfigError(f"{option} {key}: a whole number (a count); allowed: a continuous numeric key")


def parameter_value(cfg, key: str, option: str = "--param") -> float:
    """The current value of numeric key ``key`` (defaults filled in; scale groups and aliases default to 1)."""
    from ..studies.params import ALIASES

    numeric_key(key, option, cfg)
    if key in ALIASES:
        return 1.0
    if key.startswith("heat_transfer.scale."):
        return float((cfg.get("heat_transfer.scale") or {}).get(key.rsplit(".", 1)[1], 1.0))
    node = cfg.resolved()
    for part in key.split("."):
        name = _INDEX.sub("", part)
        if not isinstance(node, dict) or name not in node:
            raise ConfigError(f"{option} {key}: the configuration has no value there (no default either)")
        node = node[name]
        for i in (int(j) for j in _INDEX.findall(part)):
            if not isinstance(node, list) or i >= len(node):
                raise ConfigError(f"{option} {key}: index {i} out of range")
            node = node[i]
    if isinstance(node, bool) or not isinstance(node, (int, float)) or not math.isfinite(node):
        raise ConfigError(f"{option} {key} = {node!r}: not a finite number")
    return float(node)


def set_parameters(cfg, values: dict):
    """A validated copy of ``cfg`` with ``{key: value}`` written in (scale groups merged into their table)."""
    from ..studies.params import apply_values

    scale = {k: v for k, v in values.items() if k.startswith("heat_transfer.scale.")}
    rest = {k: v for k, v in values.items() if k not in scale}
    if scale:
        table = dict(cfg.get("heat_transfer.scale") or {})
        table.update({k.rsplit(".", 1)[1]: float(v) for k, v in scale.items()})
        cfg = cfg.with_overrides(**{"heat_transfer.scale": table})
    return apply_values(cfg, rest) if rest else cfg


def probe_run(cfg, solver: str = "periodic-steady", history: bool = False):
    """Run the model of ``cfg``: ``probes_K`` ({probe: K}), or ``(t, {probe: history K})`` with ``history``."""
    from ..damper.model import build_model
    from ..damper.run import run_model

    res = run_model(build_model(cfg), solver)
    for p, T in res.probes_K.items():
        if not np.isfinite(T):
            raise ConfigError(f"the model gave a non-finite temperature at probe {p} ({solver}); check the parameters")
    if history:
        return np.asarray(res.solution.t, float), {p: np.asarray(h, float) for p, h in res.probe_history_K.items()}
    return dict(res.probes_K)
