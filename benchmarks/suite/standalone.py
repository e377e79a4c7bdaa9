"""The benchmark files that also run alone (``benchmarks/fmu.py``, ``explicit_compiled.py``, ``road_memory.py``,
``sizing.py``) as sections of ``benchmarks/run.py``.

Each file keeps its own command line; here each is loaded by path and its entry point called with the mode's
settings, so that one command reports every section in one process (ratios measured side by side).
``fmu`` and ``explicit_compiled`` run in the full mode (a few tens of seconds); ``road_memory`` (an 8-hour drive,
7-18 min) and ``sizing`` (fresh processes per measurement, ~6 min) only when asked for with ``--sections``.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

__all__ = ["STANDALONE", "DEFAULT_STANDALONE", "bench_standalone"]

_HERE = Path(__file__).resolve().parents[1]

#: section name -> the file beside run.py that holds it
STANDALONE = {"fmu": "fmu.py", "explicit_compiled": "explicit_compiled.py", "road_memory": "road_memory.py",
              "sizing": "sizing.py"}
#: the ones a full run includes by default
DEFAULT_STANDALONE = ("fmu", "explicit_compiled")


def _load(name: str):
    path = _HERE / STANDALONE[name]
    mod_name = f"_fvthermal_bench_{name}"
    if mod_name in sys.modules:
        return sys.modules[mod_name]
    spec = importlib.util.spec_from_file_location(mod_name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = mod
    spec.loader.exec_module(mod)
    return mod


def bench_standalone(name: str, mode_name: str, mode: dict, doc: dict) -> None:
    """Run the standalone section ``name`` in ``mode`` and put its result under ``doc[name]``."""
    mod = _load(name)
    quick = mode_name in ("quick", "smoke")
    if name == "fmu":
        doc["fmu"] = mod.section(quick=quick, smoke=mode_name == "smoke")
    elif name == "explicit_compiled":
        steps = 300 if mode_name == "smoke" else 1000 if quick else 3000
        mod.bench_explicit_compiled({**mode, "explicit_steps": steps}, doc)
    elif name == "road_memory":
        mod.bench_road_memory({**mode, "road_memory_s": (320.0, 960.0) if quick else (1200.0, 28800.0)}, doc)
    elif name == "sizing":
        doc["sizing"] = mod.section(quick=True, write_file=False, check_after=True)
    else:  # pragma: no cover
        raise KeyError(name)
