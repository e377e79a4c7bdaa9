"""fvthermal: thermal modelling of shock absorbers as networks of control volumes.

The engine (this package's core) knows networks, symbolic equations, solvers
and results; it imports none of ``geometry``, ``correlations`` or
``clamping``. The damper model that ties them together is the submodule
:mod:`fvthermal.damper`, imported on use.
"""

from .errors import ConfigError, FvthermalError, NetworkError, SolverError, StabilityError

# The engine's names load on first use (PEP 562), so that ``import fvthermal`` (and the ``fvthermal`` command's
# help and input errors) need no numpy, scipy or sympy.
_LAZY = {
    "CompiledNetwork": "compiled", "compile_network": "compiled",
    **{n: "network" for n in ("SIGMA", "Advection", "Boundary", "Conduction", "Convection", "Gas", "Junction", "Liquid",
                              "Network", "Radiation", "Signal", "SignalGroup", "Solid", "Source", "axial_resistance",
                              "radial_resistance")},
    **{n: "periodic" for n in ("averaging_error_estimate", "solve_periodic_averaged", "solve_periodic_steady")},
    **{n: "solution" for n in ("EnergyLedger", "Solution", "SolverStats")},
    **{n: "solvers" for n in ("explicit_stable_step", "solve_explicit", "solve_implicit", "solve_ivp_reference",
                              "solve_steady")},
    **{n: "windowed" for n in ("solve_windowed_averaged", "windowed_error_estimate")},
}


def __getattr__(name):
    import importlib
    import importlib.util

    mod = _LAZY.get(name)
    if mod is not None:
        value = getattr(importlib.import_module(f".{mod}", __name__), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f".{name}", __name__)  # a submodule: fvthermal.periodic etc.
    else:
        raise AttributeError(f"module 'fvthermal' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__version__ = "0.1.0"

__all__ = [
    "solve_windowed_averaged",
    "windowed_error_estimate",
    "Advection",
    "Boundary",
    "CompiledNetwork",
    "Conduction",
    "ConfigError",
    "Convection",
    "EnergyLedger",
    "FvthermalError",
    "Gas",
    "Junction",
    "Liquid",
    "Network",
    "NetworkError",
    "Radiation",
    "SIGMA",
    "Signal",
    "SignalGroup",
    "Solid",
    "Solution",
    "SolverError",
    "SolverStats",
    "Source",
    "StabilityError",
    "averaging_error_estimate",
    "axial_resistance",
    "compile_network",
    "explicit_stable_step",
    "radial_resistance",
    "solve_explicit",
    "solve_implicit",
    "solve_ivp_reference",
    "solve_periodic_averaged",
    "solve_periodic_steady",
    "solve_steady",
    "__version__",
]
