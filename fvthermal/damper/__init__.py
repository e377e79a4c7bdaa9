"""The composition layer: damper layouts (the twin-tube of Ramos et al. 2005, a monotube, your own) as fvthermal networks.

This is the one place that ties ``geometry``, ``correlations`` and ``clamping``
to the engine; ``import fvthermal`` does not import it. Its names load on first
use (PEP 562): ``fvthermal.damper.config`` alone needs no numpy.
"""

_LAZY = {"DamperConfig": "config", "load_config": "config", "DamperModel": "model", "Probe": "model",
         "build_model": "model", "SOLVERS": "run", "DamperResult": "run", "run_model": "run"}

__all__ = ["DamperConfig", "DamperModel", "DamperResult", "Probe", "SOLVERS", "build_model", "load_config", "run_model"]


def __getattr__(name):
    import importlib
    import importlib.util

    mod = _LAZY.get(name)
    if mod is not None:
        value = getattr(importlib.import_module(f".{mod}", __name__), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f".{name}", __name__)  # a submodule: fvthermal.damper.model etc.
    else:
        raise AttributeError(f"module 'fvthermal.damper' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
