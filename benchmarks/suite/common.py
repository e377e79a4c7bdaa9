"""Shared helpers of the benchmark suite: logging, time budgets, the machine record, the damper model, grids and comparisons."""

from __future__ import annotations

import contextlib
import datetime as _dt
import os
import platform
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import scipy

from fvthermal import solvers as sv
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.damper.run import periodic_options

from .settings import BDF_OPTS
from ._paths import _ROOT


def _log(msg: str):
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------- time budgets
class BudgetExceeded(Exception):
    pass


@contextlib.contextmanager
def time_budget(seconds, what=""):
    """Raise :class:`BudgetExceeded` in the main thread after ``seconds`` of wall time (POSIX only; else no limit)."""
    usable = (seconds is not None and hasattr(signal, "setitimer")
              and threading.current_thread() is threading.main_thread())
    if not usable:
        yield
        return

    def _alarm(signum, frame):
        raise BudgetExceeded(f"{what} exceeded its budget of {seconds:.0f} s")

    old = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, float(seconds))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def _peak_rss_MB():
    try:
        import resource

        r = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return round(r / 1024.0 if sys.platform != "darwin" else r / 2**20, 1)
    except Exception:  # pragma: no cover - non-POSIX
        return None


# ---------------------------------------------------------------------------- machine
def machine_info() -> dict:
    cpu = platform.processor() or None
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.lower().startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        affinity = None
    try:
        load = [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):  # pragma: no cover
        load = None
    info = {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "cpu_affinity": affinity,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "loadavg_start": load,
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    try:
        head = subprocess.run(["git", "-C", str(_ROOT), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10)
        dirty = subprocess.run(["git", "-C", str(_ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10)
        if head.returncode == 0:
            info["git_commit"] = head.stdout.strip()
            info["git_modified_files"] = [ln[3:] for ln in dirty.stdout.splitlines() if ln.strip()]
    except (OSError, subprocess.SubprocessError):
        pass
    return info


# ---------------------------------------------------------------------------- helpers
def _model(n_rod=None, duration=None):
    cfg = load_config()
    over = {}
    if n_rod is not None:
        over["subdivision.rod"] = int(n_rod)
    if duration is not None:
        over["test.duration_s"] = float(duration)
    return build_model(cfg.with_overrides(**over) if over else cfg)


def solver_defaults(model) -> dict:
    """The periodic solver's settings as run_model uses them (:func:`fvthermal.damper.run.periodic_options`)."""
    o = periodic_options(model.config, float(model.excitation.period))
    return {"samples": o["samples"], "max_dT": o["max_dT"], "reaverage_dT": o["reaverage_dT"],
            "error_tol_K": o["error_tol_K"], "mean_start": o["mean_start"]}


def _grid(t0, t1, h):
    n = int(round((t1 - t0) / h))
    return np.linspace(t0, t1, n + 1)


def _counting_bdf():
    """scipy's BDF with a counter of accepted steps (solve_ivp_reference reports rhs evaluations as steps)."""
    from scipy.integrate import BDF

    count = [0]

    class CountingBDF(BDF):
        def step(self):
            msg = super().step()
            if self.status != "failed":
                count[0] += 1
            return msg

    return CountingBDF, count


def _solve_ivp_damper(system, span, T0, t_eval):
    """solve_ivp_reference with run_model's 'bdf' settings; returns (solution, accepted steps or None)."""
    cls, count = _counting_bdf()
    opts = dict(BDF_OPTS)
    opts.pop("method")
    try:
        sol = sv.solve_ivp_reference(system, span, T0, t_eval, method=cls, save_heat_rates=False, name="solve_ivp-BDF", **opts)
        return sol, count[0]
    except TypeError:  # the library refused a solver class: fall back to the name, steps unknown
        sol = sv.solve_ivp_reference(system, span, T0, t_eval, save_heat_rates=False, **BDF_OPTS)
        return sol, None


def window_means(t, T, times, period, kind):
    """Period means of rows ``T`` (uniform grid ``t``) over the window ending at (``trailing``) or centred on each time."""
    t = np.asarray(t, float)
    h = (t[-1] - t[0]) / (len(t) - 1)
    out = np.empty((len(times), T.shape[1]))
    for k, tau in enumerate(times):
        a, b = (tau - period, tau) if kind == "trailing" else (tau - period / 2, tau + period / 2)
        ia, ib = int(round((a - t[0]) / h)), int(round((b - t[0]) / h))
        if ia < 0 or ib >= len(t) or ib <= ia:
            raise ValueError(f"window [{a}, {b}] outside the dense output [{t[0]}, {t[-1]}]")
        seg = T[ia:ib + 1]
        out[k] = (seg.sum(axis=0) - 0.5 * (seg[0] + seg[-1])) / (ib - ia)  # trapezoid
    return out


def _rows_at(t, T, times):
    """Rows of a solution at given times (nearest output row; the times are output times)."""
    t = np.asarray(t, float)
    idx = [int(np.argmin(np.abs(t - tau))) for tau in times]
    return T[idx]


def compare(model, times, Tc, Tr):
    """Probe (and volume) deviations of rows ``Tc`` from reference rows ``Tr`` at ``times``."""
    names = [p.name for p in model.probes]
    pc = np.array([[model.read_probes(r)[n] for n in names] for r in Tc])
    pr = np.array([[model.read_probes(r)[n] for n in names] for r in Tr])
    d = np.abs(pc - pr)
    dv = np.abs(np.asarray(Tc) - np.asarray(Tr))
    k, j = np.unravel_index(int(np.argmax(d)), d.shape)
    return {
        "max_dev_K": float(d.max()),
        "max_dev_end_K": float(d[-1].max()),
        "per_probe_K": {n: float(d[:, i].max()) for i, n in enumerate(names)},
        "worst": {"probe": names[j], "t_s": float(times[k])},
        "max_dev_any_volume_K": float(dv.max()),
        "compared_times": len(times),
    }


def _duration(s):
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.0f} min" if s < 7200 else f"{s / 3600:.1f} h"


def _row(solver, wall_s, steps, **kw):
    r = {"solver": solver, "wall_s": None if wall_s is None else float(wall_s), "steps": steps}
    r.update(kw)
    return r
