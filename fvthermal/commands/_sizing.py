"""How big a run is, estimated from the configuration before anything is built.

``fvthermal run --rod 100000000`` must be refused at once, with an estimate,
not after it has eaten the machine's memory. The number of control volumes
follows from the subdivision counts; memory and time follow from it with
per-volume constants measured once on the reference damper (``build_model`` +
``run_model`` at rod = 2000 and 20 000 segments, peak RSS and wall time, on the
project's 2-core x86_64 machine, Python 3.11, numpy 2.4, 2026-12-15):

==================  ================================  =============================================
solver              memory per volume                 time
==================  ================================  =============================================
periodic            ``MEM_PERIODIC_B`` = 280 kB        ``T_PERIODIC_S`` = 10 ms per volume, 6000 s test
periodic-steady     as periodic                        half of periodic's
explicit            ``MEM_RESOLVED_B`` = 15 kB         ``T_STEP_S["explicit"]`` = 0.7 µs per volume-step
implicit            as explicit                        1.7 µs per volume-step
bdf                 as explicit                        ~5 µs per volume-step (3x implicit, not measured)
==================  ================================  =============================================

plus ``MEM_BASE_B`` = 100 MB for the interpreter and its libraries and
``T_BUILD_S`` = 60 µs per volume to build and compile the network
(``MEM_BUILD_B`` = 5 kB per volume; ``fvthermal connections``). Writing
every volume's equation with sympy (``fvthermal equations``) takes
``T_EQUATIONS_S`` = 10 ms and ``MEM_EQUATIONS_B`` = 80 kB per volume
(2014 volumes: 21 s, 266 MB peak). The period
averaging holds ``solver.samples_per_period`` (2048) samples of every moving
path, hence the periodic solver's memory; its constants scale with the sample
count. Measured: 2014 volumes 650 MB / 11.7 s, 20 014 volumes 5.6 GB / 204 s
(periodic, 6000 s); implicit 2014 volumes 1000 steps 3.4 s, 20 014 volumes
200 steps 6.0 s. The estimates are order-of-magnitude (±50 %): they decide
whether to refuse, not how long to wait.

A model is refused, before it is built, when it has more than ``--max-volumes``
volumes (default ``DEFAULT_MAX_VOLUMES``, the largest size benchmarked with
room) or when its estimated memory exceeds ``MEMORY_FRACTION`` of the memory
available on this machine now; ``--force-size`` lifts both limits.

>>> count_volumes({"subdivision": {"rod": 3, "pressure_tube": 1, "reserve_tube": 3, "rod_guide": 2}})
17
>>> count_volumes({"subdivision": {"rod": {"n": 24, "ratio": 0.5}, "reserve_tube": {"fractions": [0, 0.5, 1]}}})
37
>>> format_estimate(estimate(100_000_014, "periodic", 6000.0))
'100000014 volumes: about 28.0 TB of memory and 12 days'
"""

from __future__ import annotations

from ..errors import FvthermalError

__all__ = ["DEFAULT_MAX_VOLUMES", "MEMORY_FRACTION", "add_size_arguments", "check_size", "count_volumes", "estimate",
           "format_estimate", "machine_memory_B"]

#: The twin-tube's volumes that are not subdivided (rco, bco, reco, air, p, ptfe, bv and the base rt1).
FIXED_VOLUMES = 8
#: Default subdivision counts (the reference damper's) for parts a configuration does not give.
DEFAULT_COUNTS = {"rod": 3, "pressure_tube": 1, "reserve_tube": 3, "rod_guide": 2}
#: Volumes a clamp adds (the machine of a kind = "mass" clamp; none for a boundary machine).
VOLUMES_PER_CLAMP = 1

# Measured per-volume costs (see the module docstring).
MEM_BASE_B = 100e6
MEM_PERIODIC_B = 280e3
MEM_RESOLVED_B = 15e3
T_BUILD_S = 6e-5
MEM_BUILD_B = 5e3  # build only (fvthermal connections)
MEM_EQUATIONS_B = 80e3  # sympy equations of every volume (fvthermal equations)
T_EQUATIONS_S = 1e-2
T_PERIODIC_S = 1e-2  # per volume, for a 6000 s test (scales with the duration)
T_STEP_S = {"explicit": 7e-7, "implicit": 1.7e-6, "bdf": 5e-6}  # per volume and time step
SAMPLES_MEASURED = 2048

#: Refuse a run whose estimated memory exceeds this fraction of the machine's physical memory.
MEMORY_FRACTION = 0.8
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


def estimate(n_volumes: int, solver: str, duration_s: float, dt_s: float | None = None,
             samples: int = SAMPLES_MEASURED) -> dict:
    """``{"volumes", "memory_B", "time_s", "build_s"}`` for a run of ``n_volumes`` with ``solver``."""
    n = float(n_volumes)
    build = n * T_BUILD_S
    if solver == "build":  # build the network only (connections)
        return {"volumes": int(n_volumes), "memory_B": MEM_BASE_B + n * MEM_BUILD_B, "time_s": build, "build_s": build}
    if solver == "equations":  # build, then write every volume's equation with sympy
        return {"volumes": int(n_volumes), "memory_B": MEM_BASE_B + n * MEM_EQUATIONS_B,
                "time_s": build + n * T_EQUATIONS_S, "build_s": build}
    if solver in ("periodic", "periodic-steady"):
        f = samples / SAMPLES_MEASURED
        mem = MEM_BASE_B + n * MEM_PERIODIC_B * f
        t = n * T_PERIODIC_S * f * (duration_s / 6000.0 if solver == "periodic" else 0.5)
    else:
        dt = dt_s or 0.01
        mem = MEM_BASE_B + n * MEM_RESOLVED_B
        t = n * T_STEP_S.get(solver, T_STEP_S["bdf"]) * duration_s / dt
    return {"volumes": int(n_volumes), "memory_B": mem, "time_s": build + t, "build_s": build}


def machine_memory_B() -> float | None:
    """The memory available on this machine now [bytes]: ``MemAvailable`` of /proc/meminfo, else the physical
    memory (None where the OS says neither)."""
    import os

    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except (OSError, ValueError, IndexError):
        pass
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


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
    """Refuse a model beyond ``--max-volumes`` or this machine's memory (unless ``--force-size``), with the estimate."""
    duration = getattr(args, "duration", None) or float(cfg.get("test.duration_s") or 6000.0)
    samples = int(cfg.get("solver.samples_per_period", SAMPLES_MEASURED) or SAMPLES_MEASURED)
    est = estimate(count_volumes(cfg.tree), solver, duration, getattr(args, "dt", None), samples)
    limit = getattr(args, "max_volumes", DEFAULT_MAX_VOLUMES)
    if limit is not None and limit < 1:
        raise FvthermalError(f"--max-volumes {limit}: allowed: >= 1")
    if getattr(args, "force_size", False):
        return est
    more = f" (x{runs} runs)" if runs > 1 else ""
    more += {"build": " to build", "equations": " to build and write the equations"}.get(solver, f" with solver {solver}")
    if limit is not None and est["volumes"] > limit:
        raise FvthermalError(f"model too large: {format_estimate(est)}{more}; allowed: <= {limit} "
                             f"volumes (--max-volumes N raises the limit, --force-size lifts it)")
    mem = machine_memory_B()
    if mem is not None and est["memory_B"] > MEMORY_FRACTION * mem:
        raise FvthermalError(f"model too large for this machine: {format_estimate(est)}{more}; "
                             f"allowed: <= {_human_bytes(MEMORY_FRACTION * mem)} ({100 * MEMORY_FRACTION:.0f} % of the "
                             f"{_human_bytes(mem)} available now); use fewer segments, or --force-size to run anyway")
    return est
