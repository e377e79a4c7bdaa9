"""The convection methods a layout's ``wets`` rules name, in one registry (docs/model.md §7).

Each method is one module of this package holding one :class:`~fvthermal.damper.methods.base.ConvectionMethod`
subclass, and one entry in :data:`_BUILTIN` below. A user adds a method from their own module with
:func:`register_method` (or through the entry-point group ``fvthermal.convection_methods``, each entry a
``ConvectionMethod`` subclass or instance, loaded on first use); a layout's ``method = "..."`` may then name it.
Nothing else changes: the compiler takes the method's parameters and checks from it, the signal its constants and
scale group, the averager whether it moves with the stroke, the validity report its range.

Examples
--------
>>> from fvthermal.damper.methods import get_method, scale_groups
>>> get_method("tube_ext").group, get_method("tube_ext").moving
('external', True)
>>> scale_groups()
('internal', 'disc', 'external', 'free', 'gas_gap')
"""

from __future__ import annotations

from collections.abc import Mapping

from .base import RULE_KEYS, ConvectionMethod
from .disc import Disc
from .free_air import FreeAir
from .free_gas import FreeGas
from .gap import Gap
from .internal import Internal
from .rod_ext import RodExt
from .tube_ext import TubeExt
from .tube_mixed import TubeMixed

__all__ = ["ConvectionMethod", "ENTRY_POINT_GROUP", "MethodParams", "get_method", "method_constants", "method_names", "method_params",
           "methods", "register_method", "scale_groups", "unregister_method"]

#: The importlib.metadata entry-point group read (once) for methods other packages ship.
ENTRY_POINT_GROUP = "fvthermal.convection_methods"

#: The built-in methods, in registration order (the order their paths are batched in: elementwise, same values).
_BUILTIN = (Internal, Disc, FreeAir, FreeGas, TubeExt, RodExt, Gap, TubeMixed)

_REGISTRY: dict[str, ConvectionMethod] = {}
_entry_points_loaded = False

#: ``heat_transfer.scale`` groups that exist whatever is registered (a contract: docs/model.md §7).
_CORE_GROUPS = ("internal", "disc", "external", "free", "gas_gap")


def register_method(method, *, overwrite: bool = False) -> ConvectionMethod:
    """Register a convection method (a :class:`ConvectionMethod` subclass or instance) under its ``name``.

    Raises ValueError for a missing name or scale group, a name already registered (unless ``overwrite``), or a
    parameter name the ``wets`` rules use for something else.
    """
    m = method() if isinstance(method, type) else method
    if not isinstance(m, ConvectionMethod):
        raise ValueError(f"register_method: {method!r} is not a ConvectionMethod (subclass fvthermal.damper.methods."
                         f"ConvectionMethod)")
    if not isinstance(m.name, str) or not m.name.isidentifier():
        raise ValueError(f"register_method: name = {m.name!r} is not allowed; give an identifier")
    if not isinstance(m.group, str) or not m.group.isidentifier():
        raise ValueError(f"register_method {m.name!r}: group = {m.group!r}; give a heat_transfer.scale group name "
                         f"(existing: {', '.join(scale_groups())})")
    if m.fluid not in (None, "oil", "gas"):
        raise ValueError(f"register_method {m.name!r}: fluid = {m.fluid!r}; allowed: None, 'oil', 'gas'")
    if m.free not in (None, "plate", "cylinder"):
        raise ValueError(f"register_method {m.name!r}: free = {m.free!r}; allowed: None, 'plate', 'cylinder'")
    clash = sorted(set(m.params) & (RULE_KEYS | {"path", "wall", "chamber", "up", "fluid", "slot"}))
    if clash:
        raise ValueError(f"register_method {m.name!r}: parameter {clash[0]!r} is a key the wets rules already use")
    if m.name in _REGISTRY and not overwrite and _REGISTRY[m.name] is not m:
        raise ValueError(f"register_method: {m.name!r} is already registered ({type(_REGISTRY[m.name]).__qualname__}); "
                         f"pass overwrite=True to replace it")
    _REGISTRY[m.name] = m
    return m


def unregister_method(name: str) -> None:
    """Remove a registered method (ValueError listing the known names if absent)."""
    get_method(name)
    del _REGISTRY[name]


def _load_entry_points() -> None:
    global _entry_points_loaded
    if _entry_points_loaded:
        return
    _entry_points_loaded = True
    from importlib.metadata import entry_points

    for ep in entry_points(group=ENTRY_POINT_GROUP):
        register_method(ep.load())


def get_method(name: str) -> ConvectionMethod:
    """The registered method ``name``; ValueError listing the known names otherwise."""
    m = _REGISTRY.get(name) if isinstance(name, str) else None
    if m is None:
        _load_entry_points()
        m = _REGISTRY.get(name) if isinstance(name, str) else None
    if m is None:
        raise ValueError(f"method {name!r} is not a registered convection method; known: {', '.join(method_names())}")
    return m


def method_names() -> tuple[str, ...]:
    """Names of the registered methods, in registration order."""
    _load_entry_points()
    return tuple(_REGISTRY)


def methods() -> tuple[ConvectionMethod, ...]:
    """The registered methods, in registration order."""
    _load_entry_points()
    return tuple(_REGISTRY.values())


def method_params() -> dict[str, dict]:
    """{method: {layout key: default (None: required)}} of every registered method."""
    return {n: dict(m.params) for n, m in zip(method_names(), methods())}


class MethodParams(Mapping):
    """{method: {layout key: default}} of every registered method, read from the registry when asked (a method
    registered later is in it)."""

    def __getitem__(self, name):
        if name not in method_names():
            raise KeyError(name)
        return dict(get_method(name).params)

    def __iter__(self):
        return iter(method_names())

    def __len__(self):
        return len(method_names())


def scale_groups() -> tuple[str, ...]:
    """The ``heat_transfer.scale`` groups: the core groups (a contract) and every registered method's group."""
    out = list(_CORE_GROUPS)
    for m in methods():
        if m.group not in out:
            out.append(m.group)
    return tuple(out)


def method_constants() -> dict[str, object]:
    """{``heat_transfer`` key: default} of the constants the registered methods read (for the schema)."""
    out = {}
    for m in methods():
        for key, default in m.constants.values():
            out.setdefault(key, default)
    return out


for _m in _BUILTIN:
    register_method(_m)
del _m
