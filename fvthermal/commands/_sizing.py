"""How big a run is, estimated from the configuration before anything is built.

``fvthermal run --rod 100000000`` must be refused at once, with an estimate,
not after it has eaten the machine's memory. The number of control volumes
follows from the subdivision counts; memory and time follow from it with
per-volume constants measured once (below) on the reference damper
(``/tmp`` runs of ``build_model`` + ``run_model``, full 6000 s test, on the
project's 2-core x86_64 machine, Python 3.11, numpy 2.4):

=========================  =====================  =================================
solver                     memory per volume      time
=========================  =====================  =================================
periodic, periodic-steady  ``MEM_PERIODIC_B``     ``T_PERIODIC_S`` per volume for 6000 s
explicit, implicit, bdf    ``MEM_RESOLVED_B``     ``T_STEP_S`` per volume and step
=========================  =====================  =================================

plus ``MEM_BASE_B`` for the interpreter and its libraries and
``T_BUILD_S`` per volume to build the network. The estimates are
order-of-magnitude (±50 %): they decide whether to refuse, not how long to wait.

The limit is ``DEFAULT_MAX_VOLUMES`` volumes (the largest size benchmarked,
~10^5, with room); ``--max-volumes N`` moves it, ``--force-size`` lifts it.

>>> count_volumes({"subdivision": {"rod": 3, "pressure_tube": 1, "reserve_tube": 3, "rod_guide": 2}})
17
>>> count_volumes({"subdivision": {"rod": {"n": 24, "ratio": 0.5}, "reserve_tube": {"fractions": [0, 0.5, 1]}}})
37
"""

from __future__ import annotations

from ..errors import FvthermalError

__all__ = ["DEFAULT_MAX_VOLUMES", "add_size_arguments", "check_size", "count_volumes", "estimate", "format_estimate"]

#: The twin-tube's volumes that are not subdivided (rco, bco, reco, air, p, ptfe, bv and the base rt1).
FIXED_VOLUMES = 8
#: Default subdivision counts (the reference damper's) for parts a configuration does not give.
DEFAULT_COUNTS = {"rod": 3, "pressure_tube": 1, "reserve_tube": 3, "rod_guide": 2}
#: Fixture segments a clamp adds (a conservative count).
VOLUMES_PER_CLAMP = 4

# Measured per-volume costs (see the module docstring).
MEM_BASE_B = 150e6
MEM_PERIODIC_B = 280e3
MEM_RESOLVED_B = 40e3
T_BUILD_S = 5e-5
T_PERIODIC_S = 6e-3  # per volume, for a 6000 s test (scales with the duration)
T_STEP_S = 2e-7  # per volume and time step

DEFAULT_MAX_VOLUMES = 200_000


def _count(value) -> int | None:
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if isinstance(value, dict):
        if "n" in value and isinstance(value["n"], int):
            return value["n"]
        if "fractions" in value and isinstance(value["fractions"], (list, tuple)):
            return max(1, len(value["fractions"]) - 1)
    if isinstance(value, (list, tuple)):
        return max(1, len(value) - 1)
    return None


def count_volumes(tree: dict) -> int:
    """The number of control volumes a configuration tree builds (the twin-tube layout; an estimate for others)."""
    sub = tree.get("subdivision") or {}
    n = FIXED_VOLUMES
    for part, default in DEFAULT_COUNTS.items():
        c = _count(sub.get(part, default))
        n += default if c is None else c
    for part, value in sub.items():  # parts of other layouts
        if part not in DEFAULT_COUNTS:
            c = _count(value)
            n += c or 0
    n += VOLUMES_PER_CLAMP * len(tree.get("clamp") or [])
    return n


def estimate(n_volumes: int, solver: str, duration_s: float, dt_s: float | None = None) -> dict:
    """``{"volumes", "memory_B", "time_s", "build_s"}`` for a run of ``n_volumes`` with ``solver``."""
    n = float(n_volumes)
    build = n * T_BUILD_S
    if solver in ("periodic", "periodic-steady"):
        mem = MEM_BASE_B + n * MEM_PERIODIC_B
        t = n * T_PERIODIC_S * (duration_s / 6000.0 if solver == "periodic" else 0.5)
    else:
        dt = dt_s or 0.01
        mem = MEM_BASE_B + n * MEM_RESOLVED_B
        t = n * T_STEP_S * duration_s / dt * (3.0 if solver in ("implicit", "bdf") else 1.0)
    return {"volumes": int(n_volumes), "memory_B": mem, "time_s": build + t, "build_s": build}


def _human_time(s: float) -> str:
    if s < 120:
        return f"{s:.0f} s"
    if s < 7200:
        return f"{s / 60:.0f} min"
    if s < 172800:
        return f"{s / 3600:.1f} h"
    return f"{s / 86400:.0f} days"


def _human_bytes(b: float) -> str:
    for unit, f in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if b >= f:
            return f"{b / f:.1f} {unit}"
    return f"{b / 1e3:.0f} kB"


def format_estimate(est: dict) -> str:
    """``"1000017 volumes: about 280 GB of memory and 2.3 h"``."""
    return f"{est['volumes']} volumes: about {_human_bytes(est['memory_B'])} of memory and {_human_time(est['time_s'])}"


def add_size_arguments(parser) -> None:
    """``--max-volumes N`` and ``--force-size``."""
    parser.add_argument("--max-volumes", type=int, metavar="N", default=DEFAULT_MAX_VOLUMES,
                        help="refuse a model of more control volumes than N (estimated from the subdivision "
                             "before building)")
    parser.add_argument("--force-size", action="store_true", help="run however large the model is (no size limit)")


def check_size(cfg, args, *, solver: str, runs: int = 1) -> dict:
    """Refuse a model larger than ``--max-volumes`` (unless ``--force-size``), with the estimate; returns it."""
    duration = getattr(args, "duration", None) or float(cfg.get("test.duration_s") or 6000.0)
    est = estimate(count_volumes(cfg.tree), solver, duration, getattr(args, "dt", None))
    limit = getattr(args, "max_volumes", DEFAULT_MAX_VOLUMES)
    if limit is not None and limit < 1:
        raise FvthermalError(f"--max-volumes {limit}: allowed: >= 1")
    if not getattr(args, "force_size", False) and limit is not None and est["volumes"] > limit:
        more = f" (x{runs} runs)" if runs > 1 else ""
        raise FvthermalError(f"model too large: {format_estimate(est)}{more} with solver {solver}; allowed: <= {limit} "
                             f"volumes (--max-volumes N raises the limit, --force-size lifts it)")
    return est
