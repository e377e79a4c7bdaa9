"""Layout files: the built-in ones (``fvthermal/data/layouts/*.toml``) and a user's own.

``layout = "twintube"`` (the default), ``layout = "monotube"`` or
``layout = "path/to/file.toml"`` in a configuration selects one; the CLI's
``--layout NAME|FILE`` does the same; ``fvthermal layouts`` lists the built-in
ones and ``fvthermal layouts FILE`` describes any file (:func:`describe_layouts`).
A relative path is relative to the current directory on the command line and
to the configuration file's folder in a configuration's ``layout = "..."``. The
format is described in docs/model.md §11 and in the comments of
``twintube.toml``, ``monotube.toml`` and ``piggyback.toml``.
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path

import geometry as geo
from geometry.components import layout_from_dict

from ..errors import ConfigError

__all__ = ["load_layout", "builtin_layouts", "describe_layouts", "describe_layout", "layout_file", "DEFAULT_LAYOUT"]

DEFAULT_LAYOUT = "twintube"
_CACHE: dict = {}


def builtin_layouts() -> list:
    """Names of the layouts shipped with fvthermal."""
    d = resources.files("fvthermal").joinpath("data/layouts")
    return sorted(p.name[:-5] for p in d.iterdir() if p.name.endswith(".toml"))


def _read(text: str, where: str):
    try:
        tree = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"layout {where}: not valid TOML: {exc}") from None
    try:
        spec = layout_from_dict(tree, f"layout {where}")
    except geo.GeometryError as exc:
        raise ConfigError(str(exc)) from None
    _check_power(spec)
    return spec


_POWER_KEYS = {"stream", "shares", "kinetic", "friction", "gas_force_area", "gas"}


def _check_power(spec) -> None:
    """The ``[power]`` table's keys and the streams it names (docs/model.md §11.1: which entries are optional)."""
    pw = spec.tree.get("power", {})
    w = f"layout {spec.name!r}: power"
    if not isinstance(pw, dict):
        raise ConfigError(f"{w}: must be a table [power]")
    bad = sorted(set(pw) - _POWER_KEYS)
    if bad:
        raise ConfigError(f"{w}.{bad[0]}: unknown key; allowed: {', '.join(sorted(_POWER_KEYS))}")
    names = [s.get("name") for s in spec.tree.get("stream", []) if isinstance(s, dict)]
    shares = pw.get("shares", {})
    if not isinstance(shares, dict):
        raise ConfigError(f"{w}.shares = {shares!r}: allowed: a table {{stream = expression}}")
    for k, v in [("stream", pw.get("stream")), ("kinetic", pw.get("kinetic"))] + [(f"shares.{n}", n) for n in shares]:
        if v is not None and v not in names:
            raise ConfigError(f"{w}.{k}: {v!r} is not a stream; streams: {', '.join(map(str, names)) or 'none'}")


def load_layout(ref: str | None = None):
    """The :class:`geometry.components.LayoutSpec` of a built-in name or a file path (cached)."""
    ref = ref or DEFAULT_LAYOUT
    if not isinstance(ref, str) or not ref:
        raise ConfigError(f"layout = {ref!r}: allowed: a built-in name ({', '.join(builtin_layouts())}) or a .toml path")
    if ref in builtin_layouts():
        key = ("builtin", ref)
        if key not in _CACHE:
            text = resources.files("fvthermal").joinpath(f"data/layouts/{ref}.toml").read_text(encoding="utf-8")
            _CACHE[key] = _read(text, repr(ref))
        return _CACHE[key]
    p = Path(ref)
    if p.suffix != ".toml" or not p.is_file():
        raise ConfigError(f"layout = {ref!r}: no built-in layout of that name and no such .toml file; "
                          f"built-in: {', '.join(builtin_layouts())}")
    key = ("file", str(p.resolve()), p.stat().st_mtime_ns)
    if key not in _CACHE:
        _CACHE[key] = _read(p.read_text(encoding="utf-8"), repr(str(p)))
    return _CACHE[key]


def layout_file(ref: str) -> str:
    """Where a layout's file is: the built-in's path inside the package, or the resolved path of a user's file."""
    if ref in builtin_layouts():
        return str(resources.files("fvthermal").joinpath(f"data/layouts/{ref}.toml"))
    return str(Path(ref).resolve())


def describe_layout(ref: str) -> dict:
    """A built-in layout (by name) or any layout file (by path): name, description, source, its file, the parts (with
    their axis and volumes), the fluid spaces (kind, axis), the axes, the streams, the configuration defaults it sets
    and the volumes at its default subdivision (the layout is compiled, so a bad file is refused here as in a run)."""
    from .config import load_config
    from .model import build_model

    spec = load_layout(ref)
    model = build_model(load_config().with_overrides(layout=ref))
    R = model.geometry
    own = {k: v for k, v in spec.defaults.items() if k not in ("geometry", "probe")}
    return {"name": spec.name, "description": spec.description, "source": spec.source, "file": layout_file(ref),
            "parts": spec.part_names(), "fluids": [f["name"] for f in spec.fluids],
            "part_volumes": {n: list(p.names) for n, p in R.parts.items()},
            "part_axes": {n: p.axis for n, p in R.parts.items()},
            "fluid_kinds": {n: f.kind for n, f in R.fluids.items()},
            "fluid_axes": {n: f.axis for n, f in R.fluids.items()},
            "axes": {n: {"offset_m": math.hypot(*xy), "position_m": list(xy)} for n, xy in R.axes.items()},
            "streams": [{"name": s.get("name"), "from": s.get("from"), "to": s.get("to"), "rate": s.get("rate")}
                        for s in spec.tree.get("stream", [])],
            "defaults": own, "title": model.config.get("title"),
            "volumes": model.volume_names, "n_volumes": len(model.volume_names)}


def describe_layouts(refs=None) -> list:
    """One dict per layout (:func:`describe_layout`): the built-in ones, or the names and files ``refs``."""
    return [describe_layout(r) for r in (builtin_layouts() if not refs else refs)]
