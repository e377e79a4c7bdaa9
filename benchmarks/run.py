#!/usr/bin/env python
"""The fvthermal benchmark suite: every solver side by side, in one process.

    python benchmarks/run.py [--quick | --smoke] [--json] [--out FILE]
    python benchmarks/run.py --from-json benchmarks/latest.json     # re-print a saved run

Machines are noisy, so speed is reported as *ratios* against a baseline
measured in the same process (the paper's explicit Euler), and the machine,
the load and the package versions are recorded with the numbers.

Sections (see benchmarks/README.md for what each number means):

``baseline``
    The 17-volume reference damper's thermal stability test (6000 s) with
    explicit Euler (dt = 0.01 s, the baseline and the reference), resolved
    BDF2 (dt = 0.01 s), the period-averaged solver (the default), the
    periodic steady state, and scipy's ``solve_ivp`` BDF with the sparse
    Jacobian pattern (on a shortened span, its time scaled to the full test
    and labelled ``extrapolated``). Accuracy is the largest probe deviation
    from the reference, the resolved reference being taken as its *period
    mean* because the averaged solvers return period-mean temperatures.
``scaling``
    The rod refined to N = 10 ... 1e5 volumes: build time, wall time of the
    full test with the default solver, time per step per volume, solve_ivp
    BDF where it is affordable; the growth exponent of the wall time; a
    tridiagonal solve of the same size measured here as the yardstick; and a
    "same physics" comparison of our implicit stepping against solve_ivp BDF
    on the identical period-averaged network at matched accuracy.

``--quick`` is a reduced version (< 1 min, N <= 1000, short spans);
``--smoke`` a tiny one for the CI import test (a few seconds). Their numbers
are for checking that the suite runs, not for quoting.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import gc
import json
import math
import os
import platform
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import scipy

_HERE = Path(__file__).resolve().parent
_ROOT = _HERE.parent
if str(_ROOT) not in sys.path:  # benchmark the working tree this file belongs to
    sys.path.insert(0, str(_ROOT))

from fvthermal import periodic as per  # noqa: E402
from fvthermal import solvers as sv  # noqa: E402
from fvthermal.damper.config import load_config  # noqa: E402
from fvthermal.damper.model import build_model  # noqa: E402
from fvthermal.damper.run import periodic_options, run_model  # noqa: E402

SCHEMA_VERSION = 1
BASELINE_KEYS = ("solver", "wall_s", "steps", "max_dev_K", "speedup_vs_explicit")
SCALING_KEYS = ("n_volumes", "solver", "wall_s", "build_s", "ns_per_volume_step")

# ---------------------------------------------------------------------------- settings per mode
# spans in s, budgets in s of wall time (None: no budget)
MODES = {
    "full": dict(
        # <= 10 min on 2 cores: the explicit Euler run is the reference, the resolved implicit and solve_ivp are measured on
        # shorter spans and scaled (labelled extrapolated), the rod goes to 1e5 volumes (~12 s since the analytic averaging)
        baseline_span=6000.0, dense_dt=0.01, ref_dt=0.005, ref_check_span=30.0, bdf_span=20.0, reference_solver="explicit",
        implicit_span=150.0,
        contenders=("explicit", "implicit", "periodic", "periodic-steady", "bdf"), sample_sweep=(1024, 2048, 4096),
        scaling_N=(10, 100, 1000, 10_000, 100_000), scaling_span=6000.0,
        scaling_bdf_max_N=100, scaling_bdf_span=5.0,
        same_physics_N=(1000,), same_physics_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7),
        fit_range=(1000, 100_000), memory_guard=True, scaling_alt_samples=None, scaling_alt_N=(),
        signal_span=120.0, signal_window=1.0, chain_N=1000, chain_span=6000.0,
        chain_tols=(1e-2, 1e-3, 1e-4, 1e-5), chain_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8), synth_steps=20000,
        chain_tols_loose=(5e-2, 2e-2), road_drive_s=1200.0, road_ref_s=15.0, sweep_points=100, sweep_span=6000.0,
        budgets=dict(reference=4800.0, explicit=2400.0, implicit=3000.0, bdf=1200.0, scaling_case=2400.0, same_physics=1200.0,
                     signal=600.0, chain=300.0, chain_pyrc=600.0),
    ),
    "quick": dict(
        baseline_span=30.0, dense_dt=0.01, ref_dt=0.005, ref_check_span=15.0, bdf_span=3.0, reference_solver="explicit",
        implicit_span=15.0,
        contenders=("explicit", "implicit", "periodic", "periodic-steady", "bdf"), sample_sweep=(),
        scaling_N=(10, 100, 1000), scaling_span=300.0,
        scaling_bdf_max_N=10, scaling_bdf_span=2.0,
        same_physics_N=(100,), same_physics_rtols=(1e-3, 1e-5, 1e-7),
        fit_range=(100, 1000), memory_guard=True, scaling_alt_samples=None, scaling_alt_N=(),
        signal_span=30.0, signal_window=1.0, chain_N=1000, chain_span=6000.0,
        chain_tols=(1e-2, 1e-3, 1e-4), chain_rtols=(1e-3, 1e-4, 1e-5, 1e-6), synth_steps=5000,
        road_drive_s=60.0, road_ref_s=2.0, sweep_points=4, sweep_span=300.0,
        budgets=dict(reference=120.0, explicit=120.0, implicit=120.0, bdf=120.0, scaling_case=120.0, same_physics=120.0,
                     signal=60.0, chain=60.0, chain_pyrc=60.0),
    ),
    "large": dict(  # the 1e5-volume rod and the growth fit to it (not in the 10-minute full run): --large --sections scaling
        baseline_span=6000.0, dense_dt=0.01, ref_dt=0.005, ref_check_span=60.0, bdf_span=60.0, reference_solver="explicit",
        implicit_span=300.0, contenders=("explicit", "periodic"), sample_sweep=(),
        scaling_N=(1000, 10_000, 100_000), scaling_span=6000.0, scaling_bdf_max_N=0, scaling_bdf_span=1.0,
        same_physics_N=(10_000,), same_physics_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7),
        fit_range=(1000, 100_000), memory_guard=True, scaling_alt_samples=None, scaling_alt_N=(),
        signal_span=1200.0, signal_window=1.0, chain_N=1000, chain_span=6000.0,
        chain_tols=(1e-2, 1e-3, 1e-4, 1e-5), chain_rtols=(1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8), synth_steps=20000,
        road_drive_s=1200.0, road_ref_s=30.0, sweep_points=100, sweep_span=6000.0,
        budgets=dict(reference=4800.0, explicit=2400.0, implicit=3000.0, bdf=1200.0, scaling_case=2400.0, same_physics=1200.0,
                     signal=1200.0, chain=300.0, chain_pyrc=600.0),
    ),
    "smoke": dict(
        baseline_span=20.0, dense_dt=0.01, ref_dt=0.005, ref_check_span=15.0, bdf_span=1.0,
        contenders=("explicit", "periodic"), sample_sweep=(),
        scaling_N=(10, 100), scaling_span=60.0,
        scaling_bdf_max_N=10, scaling_bdf_span=0.5,
        same_physics_N=(100,), same_physics_rtols=(1e-3, 1e-5),
        fit_range=(10, 100), memory_guard=False, scaling_alt_samples=512, scaling_alt_N=(100,),
        signal_span=4.0, signal_window=1.0, chain_N=50, chain_span=600.0,
        chain_tols=(1e-2,), chain_rtols=(1e-3, 1e-5), synth_steps=200,
        road_drive_s=5.0, road_ref_s=0.5, sweep_points=2, sweep_span=60.0,
        budgets=dict(reference=None, explicit=None, implicit=None, bdf=None, scaling_case=None, same_physics=None,
                     signal=None, chain=None, chain_pyrc=None),
    ),
}

TARGETS = {
    "default_speedup_min": 300.0,  # periodic vs explicit, full test
    "default_max_dev_K": 0.05,  # every probe, over the whole history
    "growth_exponent_max": 1.1,  # wall ~ n^p from 1e3 to 1e5 volumes
    "build_s_max": 2.0,  # build + compile of the 1e5 network (issue 13)
    "rod1e4_wall_s_max": 1.0,  # rod 1e4, the full 6000 s test, default solver (solver wall)
    "rod1e4_vs_17_max": 20.0,  # ... or at most 20x the 17-volume test in the same process
    "rod1e5_wall_s_max": 10.0,  # rod 1e5, the full test, default solver
    "explicit_step_us_max": 25.0,  # the paper's explicit Euler, 17 volumes, the whole damper step
    "per_volume_step_vs_tridiagonal_max": 3.0,  # ns per volume-step at 1e5 / ns per unknown of solve_banded
    "signal_realtime_min": 100.0,  # windowed averaging of a recorded signal: simulated s per wall s
    "signal_max_dev_K": 0.1,  # ... within this of the resolved run (window means, every probe)
    "chain_ratio_min": 3.0,  # pyrc_chain: scipy BDF stepping wall / ours at matched accuracy
    "pyrc_ratio_min": 1000.0,  # pyrc_chain: PyRC wall (setup included) / ours at the same or better accuracy
    "explicit_engine_us_max": 25.0,  # explicit Euler, engine share per step, 17 volumes (synthetic signal)
}

BDF_OPTS = dict(method="BDF", rtol=1e-6, atol=1e-4, max_step=0.02)  # run_model's "bdf", max_step resolves 10 Hz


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


# ---------------------------------------------------------------------------- 1. baseline
def _short_times(t_out, P, S):
    """Output times in [P, S], plus S itself when it is not one (windows need a whole period behind them)."""
    times = t_out[(t_out >= P - 1e-9) & (t_out <= S + 1e-9)]
    if S >= P and (len(times) == 0 or times[-1] < S - 1e-9):
        times = np.append(times, S)
    return times


def bench_baseline(mode: dict, report: dict):
    D = float(mode["baseline_span"])
    dd = float(mode["dense_dt"])
    budgets = mode["budgets"]
    model = _model(duration=D)
    system = model.compile()
    P = float(model.excitation.period)
    T0 = model.T_initial
    interval = min(60.0, D / 10)  # run_model's output interval
    t_out = _grid(0.0, D, interval)
    cmp_times = t_out[t_out >= P - 1e-9]
    info = {"volumes": system.n, "duration_s": D, "period_s": P, "output_interval_s": interval, "dense_dt_s": dd,
            "compared_from_s": float(cmp_times[0]) if len(cmp_times) else None}
    rows = []
    t_dense = _grid(0.0, D, dd)
    dflt = solver_defaults(model)
    info["periodic_defaults"] = dflt

    # ---- the reference: resolved BDF2 at dt = 0.005 s with dense output. It runs to D + P/2 so that the period window
    # centred on the last output time exists.
    ref_from_explicit = mode.get("reference_solver") == "explicit"
    if ref_from_explicit:
        # the paper's explicit Euler at dt = 0.01 s is both the reference and the baseline of the ratios (one resolved run:
        # a BDF2 reference at dt = 0.005 s over the full test would alone take longer than the whole benchmark may)
        rdt = 0.01
        _log(f"baseline: reference = explicit Euler dt=0.01 s over {D:g} + {P / 2:g} s (dense output every {dd:g} s)")
        with time_budget(budgets["explicit"], "explicit Euler (the reference)"):
            ref = sv.solve_explicit(system, (0.0, D + P / 2), T0, rdt, _grid(0.0, D + P / 2, dd), save_heat_rates=False,
                                    name="reference-explicit")
    else:
        rdt = float(mode["ref_dt"])
        _log(f"baseline: reference, resolved BDF2 dt={rdt:g} s over {D:g} + {P / 2:g} s (dense output every {dd:g} s)")
        with time_budget(budgets["reference"], "the reference (BDF2)"):
            ref = sv.solve_implicit(system, (0.0, D + P / 2), T0, rdt, _grid(0.0, D + P / 2, dd), method="bdf2",
                                    save_heat_rates=False, name="reference-bdf2")
    ref_centred = window_means(ref.t, ref.T, cmp_times, P, "centred")
    ref_trailing = window_means(ref.t, ref.T, cmp_times, P, "trailing")
    names = [p.name for p in model.probes]
    reference = {
        "solver": "explicit Euler (resolved, the baseline)" if ref_from_explicit else "implicit BDF2 (resolved)", "dt_s": rdt, "dense_output_s": dd, "span_s": D + P / 2, "wall_s": float(ref.stats.wall_s),
        "window": "period means: centred (t - P/2, t + P/2) against the averaged solvers (which return period means), "
                  "trailing (t - P, t) against the resolved solvers (the same window of both)",
        "final_probes_period_mean_K": model.read_probes(ref_centred[-1]),
        "final_probes_instant_K": model.read_probes(ref.T[int(round(D / dd))]),
    }
    if len(cmp_times) > 1:
        k0 = int(np.argmin(np.abs(cmp_times - max(cmp_times[0], D - 600.0))))
        drift = np.abs(np.array([model.read_probes(ref_centred[-1])[n] - model.read_probes(ref_centred[k0])[n] for n in names]))
        reference["last_change_K"] = {"over_s": float(D - cmp_times[k0]), "max_probe_K": float(drift.max())}

    def ref_trailing_until(times):
        return window_means(ref.t, ref.T, times, P, "trailing")

    # ---- explicit Euler, dt = 0.01 s (the paper's method): the baseline of the speed ratios
    if ref_from_explicit:
        explicit_wall = float(ref.stats.wall_s) * D / (D + P / 2)
        c = compare(model, cmp_times, ref_trailing, ref_trailing)
        rows.append(_row("explicit", explicit_wall, int(round(D / 0.01)), max_dev_K=c["max_dev_K"], max_dev_end_K=c["max_dev_end_K"],
                         speedup_vs_explicit=1.0, dt_s=0.01, baseline=True, extrapolated=False, span_s=D,
                         compared="it is the reference", detail=c, note="wall time of the reference run scaled to the test's span"))
    else:
        _log(f"baseline: explicit Euler dt=0.01 s over {D:g} s")
        with time_budget(budgets["explicit"], "explicit Euler"):
            exp = sv.solve_explicit(system, (0.0, D), T0, 0.01, t_dense, save_heat_rates=False)
        explicit_wall = float(exp.stats.wall_s)
        c = compare(model, cmp_times, window_means(exp.t, exp.T, cmp_times, P, "trailing"), ref_trailing)
        rows.append(_row("explicit", explicit_wall, int(exp.stats.steps), max_dev_K=c["max_dev_K"], max_dev_end_K=c["max_dev_end_K"],
                         speedup_vs_explicit=1.0, dt_s=0.01, baseline=True, extrapolated=False, span_s=D,
                         compared="period means (trailing windows) of both", detail=c))
        del exp
    gc.collect()

    def speedup(w):
        return None if not w else explicit_wall / w

    # ---- resolved BDF2, dt = 0.01 s; with the reference (dt / 2) it also gives the reference's own error
    if "implicit" in mode["contenders"]:
        Si = min(float(mode.get("implicit_span", D)), D)
        _log(f"baseline: implicit BDF2 dt=0.01 s over {Si:g} s")
        try:
            with time_budget(budgets["implicit"], "implicit BDF2"):
                imp = sv.solve_implicit(system, (0.0, Si), T0, 0.01, _grid(0.0, Si, dd), method="bdf2", save_heat_rates=False)
            it_ = cmp_times[cmp_times <= Si + 1e-9] if Si < D else cmp_times
            c = compare(model, it_, window_means(imp.t, imp.T, it_, P, "trailing"), ref_trailing_until(it_)) if len(it_) else None
            w_i = float(imp.stats.wall_s) * D / Si
            rows.append(_row("implicit", w_i, int(round(imp.stats.steps * D / Si)), max_dev_K=None if c is None else c["max_dev_K"],
                             max_dev_end_K=None if c is None else c["max_dev_end_K"], speedup_vs_explicit=speedup(w_i), dt_s=0.01,
                             extrapolated=Si < D, span_s=Si, measured_wall_s=float(imp.stats.wall_s),
                             compared="period means (trailing windows) of both" + (f", over 0-{Si:g} s" if Si < D else ""),
                             factorizations=int(imp.stats.factorizations),
                             newton_iterations=int(imp.stats.newton_iterations), detail=c))
            if not ref_from_explicit and c is not None and Si == D:
                reference["error_estimate"] = {
                "method": f"Richardson, second order: |T(0.01) - T({rdt:g})| / ((0.01/{rdt:g})^2 - 1), BDF2 at both steps, "
                          "whole history",
                    "max_probe_K": c["max_dev_K"] / ((0.01 / rdt) ** 2 - 1.0), "end_probe_K": c["max_dev_end_K"] / ((0.01 / rdt) ** 2 - 1.0)}
            del imp
        except BudgetExceeded as exc:
            rows.append(_row("implicit", None, None, max_dev_K=None, speedup_vs_explicit=None, skipped=str(exc)))
        gc.collect()

    # ---- an independent check of the reference: explicit Euler at dt = 0.0025 s on a short span
    S = min(float(mode["ref_check_span"]), D)
    if S >= P:
        _log(f"baseline: reference check, explicit dt=0.0025 s over {S:g} s")
        fine = sv.solve_explicit(system, (0.0, S), T0, 0.0025, _grid(0.0, S, dd), save_heat_rates=False)
        ct = _short_times(t_out, P, S)
        cc = compare(model, ct, window_means(fine.t, fine.T, ct, P, "trailing"), ref_trailing_until(ct))
        reference["independent_check"] = {"solver": "explicit Euler", "dt_s": 0.0025, "span_s": S, "wall_s": float(fine.stats.wall_s),
                                          "max_probe_diff_K": cc["max_dev_K"], "end_probe_diff_K": cc["max_dev_end_K"]}
        del fine

    # ---- the default: period-averaged
    if "periodic" in mode["contenders"]:
        _log(f"baseline: periodic (default) over {D:g} s")
        res = run_model(model, "periodic")
        sol = res.solution
        Tc = _rows_at(sol.t, sol.T, cmp_times)
        c = compare(model, cmp_times, Tc, ref_centred)
        ct = compare(model, cmp_times, Tc, ref_trailing)
        rows.append(_row("periodic", sol.stats.wall_s, int(sol.stats.steps), max_dev_K=c["max_dev_K"],
                         max_dev_end_K=c["max_dev_end_K"], speedup_vs_explicit=speedup(sol.stats.wall_s),
                         extrapolated=False, span_s=D, default=True,
                         compared="against the reference's period mean centred on each output time",
                         max_dev_trailing_window_K=ct["max_dev_K"], averagings=sol.stats.extra.get("averagings"),
                         factorizations=int(sol.stats.factorizations), detail=c))
        # diagnostic: the same averaging with small steps, to separate the averaging error from the stepping error
        _log("baseline: periodic with small steps (diagnostic)")
        sol = per.solve_periodic_averaged(system, P, (0.0, D), T0, t_out, samples=dflt["samples"], max_dT=0.1, reaverage_dT=0.1,
                                          save_heat_rates=False)
        c = compare(model, cmp_times, _rows_at(sol.t, sol.T, cmp_times), ref_centred)
        rows.append(_row("periodic-fine", sol.stats.wall_s, int(sol.stats.steps), max_dev_K=c["max_dev_K"],
                         max_dev_end_K=c["max_dev_end_K"], speedup_vs_explicit=speedup(sol.stats.wall_s), extrapolated=False,
                         span_s=D, diagnostic=True, averagings=sol.stats.extra.get("averagings"),
                         compared="as periodic; max_dT = reaverage_dT = 0.1 K instead of 2 K / 1 K: what is left is the "
                                  "error of the averaging itself", detail=c))

        # diagnostics of the stepping and of the start: the proposed step control (local error, finer re-averaging),
        # and the small steps without the mean start (what the start from the period mean removes)
        for label, kw, what in (
                ("periodic-previous-defaults", dict(max_dT=2.0, reaverage_dT=1.0, mean_start=False),
                 "as periodic with the defaults before issue 13's accuracy work: steps by max_dT = 2 K alone, "
                 "re-averaging every 1 K, started at T0 (now: error_tol_K 0.02 K, reaverage_dT 0.25 K, mean start)"),
                ("periodic-fine-mean-start", dict(max_dT=0.1, reaverage_dT=0.1, mean_start=True),
                 "as periodic-fine, started from the period mean of T0 (periodic.initial_mean_offset): the averaging "
                 "error that is left")):
            _log(f"baseline: {label} (diagnostic)")
            sol = per.solve_periodic_averaged(system, P, (0.0, D), T0, t_out, samples=dflt["samples"], save_heat_rates=False, **kw)
            c = compare(model, cmp_times, _rows_at(sol.t, sol.T, cmp_times), ref_centred)
            rows.append(_row(label, sol.stats.wall_s, int(sol.stats.steps), max_dev_K=c["max_dev_K"],
                             max_dev_end_K=c["max_dev_end_K"], speedup_vs_explicit=speedup(sol.stats.wall_s), extrapolated=False,
                             span_s=D, diagnostic=True, averagings=sol.stats.extra.get("averagings"),
                             newton_iterations=int(sol.stats.newton_iterations), compared=what, detail=c))

        # diagnostic: the optional ripple correction (second-order averaging)
        _log("baseline: periodic with the ripple correction (diagnostic)")
        sol = per.solve_periodic_averaged(system, P, (0.0, D), T0, t_out, save_heat_rates=False,
                                          **dict(periodic_options(model.config, P), ripple=True))
        c = compare(model, cmp_times, _rows_at(sol.t, sol.T, cmp_times), ref_centred)
        rows.append(_row("periodic-ripple", sol.stats.wall_s, int(sol.stats.steps), max_dev_K=c["max_dev_K"],
                         max_dev_end_K=c["max_dev_end_K"], speedup_vs_explicit=speedup(sol.stats.wall_s), extrapolated=False,
                         span_s=D, diagnostic=True, averagings=sol.stats.extra.get("averagings"),
                         compared="as periodic, with solver.ripple_correction = true (off by default)", detail=c))

        # diagnostic: the number of averaging samples per period
        sweep = []
        for K in mode["sample_sweep"]:
            _log(f"baseline: periodic with {K} samples per period (diagnostic)")
            sol = per.solve_periodic_averaged(system, P, (0.0, D), T0, t_out, save_heat_rates=False,
                                              **dict(periodic_options(model.config, P), samples=int(K)))
            c = compare(model, cmp_times, _rows_at(sol.t, sol.T, cmp_times), ref_centred)
            sweep.append({"samples": int(K), "wall_s": float(sol.stats.wall_s), "steps": int(sol.stats.steps),
                          "max_dev_K": c["max_dev_K"], "max_dev_end_K": c["max_dev_end_K"], "per_probe_K": c["per_probe_K"],
                          "default": int(K) == dflt["samples"]})
        report["baseline_samples"] = sweep

    # ---- the periodic steady state (final values only)
    if "periodic-steady" in mode["contenders"]:
        _log("baseline: periodic-steady")
        res = run_model(model, "periodic-steady")
        sol = res.solution
        fin = sol.T[-1][None, :]
        c = compare(model, cmp_times[-1:], fin, ref_centred[-1:])
        rows.append(_row("periodic-steady", sol.stats.wall_s, int(sol.stats.steps), max_dev_K=c["max_dev_K"],
                         max_dev_end_K=c["max_dev_K"], speedup_vs_explicit=speedup(sol.stats.wall_s), extrapolated=False,
                         compared=f"final values only: the stabilisation temperatures against the reference's period mean at t = {D:g} s "
                                  "(includes whatever transient is left at the end of the test, see reference.last_change_K)",
                         steps_are="Newton iterations", detail=c))

    # ---- scipy solve_ivp BDF with the sparse Jacobian pattern: shortened span, time scaled to the full test
    if "bdf" in mode["contenders"]:
        Sb = min(float(mode["bdf_span"]), D)
        _log(f"baseline: solve_ivp BDF over {Sb:g} s (max_step 0.02 s, rtol 1e-6, atol 1e-4)")
        try:
            with time_budget(budgets["bdf"], "solve_ivp BDF"):
                bsol, nsteps = _solve_ivp_damper(system, (0.0, Sb), T0, _grid(0.0, Sb, dd))
            bt = _short_times(t_out, P, Sb)
            c = compare(model, bt, window_means(bsol.t, bsol.T, bt, P, "trailing"), ref_trailing_until(bt)) if len(bt) else None
            w = bsol.stats.wall_s * D / Sb
            rows.append(_row("solve_ivp BDF", w, None if nsteps is None else int(round(nsteps * D / Sb)),
                             max_dev_K=None if c is None else c["max_dev_K"],
                             max_dev_end_K=None if c is None else c["max_dev_end_K"],
                             speedup_vs_explicit=speedup(w), extrapolated=Sb < D, span_s=Sb,
                             measured_wall_s=float(bsol.stats.wall_s), measured_steps=nsteps,
                             rhs_evaluations=int(bsol.stats.rhs_evaluations), lu_decompositions=int(bsol.stats.factorizations),
                             jacobian_evaluations=int(bsol.stats.extra.get("njev", 0)),
                             compared=f"period means (trailing windows) over 0-{Sb:g} s only" if c else "nothing to compare (span < period)",
                             note=(f"run on {Sb:g} s, wall time and steps scaled by {D / Sb:g} to the {D:g} s test"
                                   f" (the full test would take ~{_duration(w)})") if Sb < D else "",
                             detail=c))
            del bsol
        except BudgetExceeded as exc:
            rows.append(_row("solve_ivp BDF", None, None, max_dev_K=None, speedup_vs_explicit=None, extrapolated=False,
                             skipped=f"{exc} on a {Sb:g} s span"))
    report["baseline"] = rows
    report["baseline_info"] = info
    report["reference"] = reference
    del ref
    gc.collect()


# ---------------------------------------------------------------------------- 2. scaling
class _TimedMean:
    """Times every call of ``system.coefficients_mean`` (the period averaging) while active."""

    def __init__(self, system):
        self.system, self.s, self.calls = system, 0.0, 0

    def __enter__(self):
        orig = type(self.system).coefficients_mean.__get__(self.system)

        def timed(ts, T, **kw):
            t0 = time.perf_counter()
            try:
                return orig(ts, T, **kw)
            finally:
                self.s += time.perf_counter() - t0
                self.calls += 1

        self.system.coefficients_mean = timed
        return self

    def __exit__(self, *exc):
        del self.system.coefficients_mean
        return False


def averaged_ivp(system, period, span, T0, t_eval, *, rtol, atol, samples=2048, reaverage_dT=1.0):
    """solve_ivp BDF on the period-averaged network, with the same averaging as the periodic solver.

    dT/dt = R(T) / (Mbar c(T)), R the energy rate of the period-averaged coefficients (refreshed when T has
    moved by ``reaverage_dT``), Mbar the period-mean masses; analytic sparse Jacobian from the templates.
    """
    import scipy.sparse as sps
    from scipy.integrate import solve_ivp

    cls, count = _counting_bdf()
    wall0 = time.perf_counter()
    ts = per.period_samples(period, samples)
    T0v = np.broadcast_to(np.asarray(T0, float), (system.n,)).copy()
    Mbar = per.mean_masses(system, ts, period, T0v)
    avg = per._Averager(system, ts, reaverage_dT, period, Mbar, ripple=False)
    c1 = system.c1
    nfev = [0]

    def rhs(t, T):
        nfev[0] += 1
        coefs = avg(t, T)
        dE, _ = system.energy_rate(coefs, system.extended(t, T))
        return dE / (Mbar * system.specific_heat(T))

    def jac(t, T):
        coefs = avg(t, T)
        Tx = system.extended(t, T)
        dE, _ = system.energy_rate(coefs, Tx)
        cap = Mbar * system.specific_heat(T)
        J = system.jacobian(coefs, Tx)
        return (sps.diags(1.0 / cap) @ J - sps.diags(dE * Mbar * c1 / cap**2)).tocsc()

    res = solve_ivp(rhs, span, T0v, method=cls, t_eval=t_eval, rtol=rtol, atol=atol, jac=jac)
    wall = time.perf_counter() - wall0
    if not res.success:
        raise RuntimeError(f"solve_ivp on the averaged network failed: {res.message}")
    return {"t": res.t, "T": res.y.T, "wall_s": wall, "steps": count[0], "rhs_evaluations": int(res.nfev),
            "jacobian_evaluations": int(res.njev), "lu_decompositions": int(res.nlu), "averagings": avg.evaluations}


def same_physics(model, system, span, rtols, budget):
    """Our periodic solver vs solve_ivp BDF on the same averaged network, at matched accuracy.

    Both run after the scaling row has warmed the model's caches of time-only quantities, so neither pays the
    first call; our solver is run again here for that reason.
    """
    P = float(model.excitation.period)
    T0 = model.T_initial
    out = {"n_volumes": system.n, "span_s": span, "ours": {}, "solve_ivp": [], "matched": None,
           "error_metric": "max over the output times and all volumes of |T - T_tight| [K], T_tight: solve_ivp BDF rtol 1e-10 "
                           "on the same averaged network (same averaging and re-averaging threshold)"}
    try:
        with time_budget(budget, f"same-physics comparison at {system.n} volumes"):
            _log(f"same physics, {system.n} volumes: our periodic solver (warm caches)")
            dflt = solver_defaults(model)
            # the same averaged network from the same T0 for both: our default step control, without the mean start
            kw = dict(periodic_options(model.config, P), mean_start=False)
            t_eval = _grid(0.0, span, float(model.config.get("solver.output_interval_s")))
            avg_timer = _TimedMean(system)
            with avg_timer:
                psol = per.solve_periodic_averaged(system, P, (0.0, span), T0, t_eval, save_heat_rates=False, **kw)
            _log(f"same physics, {system.n} volumes: tight solve_ivp reference of the averaged network (rtol 1e-10)")
            out["settings"] = dflt
            same_avg = dict(samples=dflt["samples"], reaverage_dT=dflt["reaverage_dT"])
            tight = averaged_ivp(system, P, (0.0, span), T0, t_eval, rtol=1e-10, atol=1e-8, **same_avg)

            def err(T):
                return float(np.max(np.abs(np.asarray(T) - tight["T"])))

            def probe_err(T):
                return compare(model, t_eval, np.asarray(T), tight["T"])["max_dev_K"]

            e_ours = err(psol.T)
            st = psol.stats
            out["tight_reference"] = {k: tight[k] for k in ("wall_s", "steps", "rhs_evaluations", "averagings")}
            out["ours"] = {"solver": "periodic (BDF2, modified Newton, sparse LU)", "wall_s": float(st.wall_s),
                           "steps": int(st.steps), "rhs_evaluations": int(st.rhs_evaluations),
                           "lu_decompositions": int(st.factorizations), "averagings": int(st.extra.get("averagings", 0)),
                           "averaging_s": avg_timer.s, "stepping_s": float(st.wall_s) - avg_timer.s, "max_err_K": e_ours,
                           "max_probe_err_K": probe_err(psol.T)}
            for rtol in rtols:
                _log(f"same physics, {system.n} volumes: solve_ivp BDF on the averaged network, rtol {rtol:g}")
                sys_t = _TimedMean(system)
                with sys_t:
                    r = averaged_ivp(system, P, (0.0, span), T0, t_eval, rtol=rtol, atol=1e-6, **same_avg)
                e = err(r["T"])
                row = {"rtol": rtol, "atol": 1e-6, **{k: r[k] for k in ("wall_s", "steps", "rhs_evaluations",
                                                                          "jacobian_evaluations", "lu_decompositions", "averagings")},
                       "averaging_s": sys_t.s, "stepping_s": r["wall_s"] - sys_t.s, "max_err_K": e,
                       "max_probe_err_K": probe_err(r["T"])}
                out["solve_ivp"].append(row)
                if e <= e_ours:
                    out["matched"] = dict(row, wall_ratio_ivp_over_ours=r["wall_s"] / float(st.wall_s),
                                          stepping_ratio_ivp_over_ours=(r["wall_s"] - sys_t.s) / max(1e-12, float(st.wall_s) - avg_timer.s))
                    break
            if out["matched"] is None:
                out["note"] = "no tolerance tried reached our accuracy"
    except BudgetExceeded as exc:
        out["skipped"] = str(exc)
    return out


def _mem_total_bytes():
    try:
        with open("/proc/meminfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return None


@contextlib.contextmanager
def memory_limit(limit_bytes):
    """Cap the address space (RLIMIT_AS) so that a case too big for the machine raises MemoryError, not the OOM killer."""
    try:
        import resource
    except ImportError:  # pragma: no cover - non-POSIX
        yield None
        return
    if not limit_bytes:
        yield None
        return
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    new = int(limit_bytes) if hard == resource.RLIM_INFINITY else min(int(limit_bytes), hard)
    resource.setrlimit(resource.RLIMIT_AS, (new, hard))
    try:
        yield new
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))


def _periodic_case(N, span, budget, samples=None, label="periodic"):
    """Build the damper with an N-volume rod and run the default periodic solver; returns (row, model, system, result, timer)."""
    over = {} if samples is None else {"solver.samples_per_period": int(samples)}
    _log(f"scaling: rod N = {N}{'' if samples is None else f', {samples} samples'}: build + compile")
    gc.collect()
    row = {"n_rod": N, "n_volumes": None, "solver": label, "wall_s": None, "build_s": None, "ns_per_volume_step": None}
    model = system = res = None
    try:
        with time_budget(budget, f"N = {N} ({label})"):
            t0 = time.perf_counter()
            cfg = load_config().with_overrides(**{"subdivision.rod": int(N), "test.duration_s": float(span), **over})
            model = build_model(cfg)
            system = model.compile()
            row["build_s"] = time.perf_counter() - t0
            row["n_volumes"] = n = system.n
            row["samples"] = solver_defaults(model)["samples"]
            _log(f"scaling: N = {N} ({n} volumes, built in {row['build_s']:.2f} s): {label} over {span:g} s")
            timer = _TimedMean(system)
            with timer:
                res = run_model(model, "periodic")
    except (BudgetExceeded, MemoryError) as exc:
        why = str(exc) if isinstance(exc, BudgetExceeded) else (
            f"MemoryError: the run needs more memory than the {_gb(_current_as_limit())} GB the benchmark allows "
            f"(machine: {_gb(_mem_total_bytes())} GB)")
        row.update(skipped=why, peak_rss_MB=_peak_rss_MB())
        _log(f"scaling: N = {N} ({label}) skipped: {why}")
        del exc
        model = system = res = None
        gc.collect()
        return row, None, None, None, None
    st = res.solution.stats
    row.update({"wall_s": float(st.wall_s), "ns_per_volume_step": float(st.wall_s) / (st.steps * n) * 1e9, "steps": int(st.steps),
                "averagings": int(st.extra.get("averagings", 0)), "averaging_s": timer.s,
                "lu_decompositions": int(st.factorizations), "newton_iterations": int(st.newton_iterations),
                "ns_per_volume_newton_iteration_excl_averaging": (float(st.wall_s) - timer.s) / max(1, st.newton_iterations) / n * 1e9,
                "n_paths": int(system.n_exchange), "span_s": span, "extrapolated": False, "peak_rss_MB": _peak_rss_MB()})
    return row, model, system, res, timer


def _gb(b):
    return None if not b else round(b / 2**30, 1)


def _current_as_limit():
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        return None if soft == resource.RLIM_INFINITY else soft
    except ImportError:  # pragma: no cover
        return None


def _fit(rows, label, lo, hi):
    pts = [(r["n_volumes"], r["wall_s"]) for r in rows if r["solver"] == label and r.get("wall_s") and lo <= r["n_rod"] <= hi]
    fit = {"series": label, "range_N": [lo, hi], "points": len(pts), "n_volumes": [p[0] for p in pts]}
    if len(pts) >= 2:
        x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
        fit["exponent"] = float(np.polyfit(x, y, 1)[0])
        if len(pts) > 2:
            fit["exponent_last_decade"] = float((y[-1] - y[-2]) / (x[-1] - x[-2]))
    return fit


def bench_scaling(mode: dict, report: dict, mem_limit=None):
    span = float(mode["scaling_span"])
    budgets = mode["budgets"]
    rows, same, breakdown = [], [], None
    alt = mode.get("scaling_alt_samples")
    alt_label = f"periodic-{alt}" if alt else None
    total = _mem_total_bytes()
    limit = mem_limit if mem_limit is not None else (int(0.9 * total) if (total and mode.get("memory_guard")) else None)
    with memory_limit(limit) as applied:
        for N in mode["scaling_N"]:
            row, model, system, res, timer = _periodic_case(N, span, budgets["scaling_case"])
            rows.append(row)
            n = row["n_volumes"]
            # solve_ivp BDF on the same (resolved) network
            if system is not None and N <= mode["scaling_bdf_max_N"]:
                Sb = min(float(mode["scaling_bdf_span"]), span)
                _log(f"scaling: N = {N}: solve_ivp BDF over {Sb:g} s")
                try:
                    with time_budget(budgets["bdf"], f"solve_ivp BDF at N = {N}"):
                        bsol, nsteps = _solve_ivp_damper(system, (0.0, Sb), model.T_initial, np.array([0.0, Sb]))
                    w = bsol.stats.wall_s
                    rows.append({"n_rod": N, "n_volumes": n, "solver": "solve_ivp BDF", "wall_s": w * span / Sb, "build_s": row["build_s"],
                                 "ns_per_volume_step": (w / (nsteps * n) * 1e9) if nsteps else None, "steps": nsteps,
                                 "extrapolated": Sb < span, "span_s": Sb, "measured_wall_s": float(w),
                                 "rhs_evaluations": int(bsol.stats.rhs_evaluations),
                                 "jacobian_evaluations": int(bsol.stats.extra.get("njev", 0)),
                                 "note": f"resolved (max_step 0.02 s); measured on {Sb:g} s, wall scaled by {span / Sb:g}" if Sb < span else ""})
                except BudgetExceeded as exc:
                    rows.append({"n_rod": N, "n_volumes": n, "solver": "solve_ivp BDF", "wall_s": None, "build_s": row["build_s"],
                                 "ns_per_volume_step": None, "skipped": str(exc)})
            elif N > mode["scaling_bdf_max_N"]:
                prev = [r for r in rows if r["solver"] == "solve_ivp BDF" and r.get("wall_s")]
                est = ""
                if prev:
                    p = prev[-1]
                    est = (f"; at {p['n_volumes']} volumes it needs ~{_duration(p['wall_s'])} for the {span:g} s test, and its cost "
                           "grows at least linearly with the volumes (the Jacobian is estimated by finite differences and the "
                           "chamber and ledger rows couple every volume, so each estimate costs ~n rhs evaluations)")
                rows.append({"n_rod": N, "n_volumes": n, "solver": "solve_ivp BDF", "wall_s": None, "build_s": row["build_s"],
                             "ns_per_volume_step": None, "skipped": f"not run above N = {mode['scaling_bdf_max_N']}: resolving the "
                                                                    f"10 Hz forcing needs >= {span / 0.02:.0f} steps{est}"})
            if system is not None and N in mode["same_physics_N"]:
                same.append(same_physics(model, system, span, mode["same_physics_rtols"], budgets["same_physics"]))
            if system is not None and N == max(mode["scaling_N"]):
                breakdown = cost_breakdown(model, system, res)
            model = system = res = timer = None
            gc.collect()
            # the same networks with fewer averaging samples (the default before it became 2048)
            if alt and N in mode.get("scaling_alt_N", ()):
                arow, model, system, res, timer = _periodic_case(N, span, budgets["scaling_case"], samples=alt, label=alt_label)
                rows.append(arow)
                if system is not None and breakdown is None and N == max(mode["scaling_N"]):
                    breakdown = cost_breakdown(model, system, res)
                model = system = res = timer = None
                gc.collect()
    report["scaling"] = rows
    report["scaling_info"] = {"span_s": span, "memory_limit_GB": _gb(applied) if limit else None, "machine_memory_GB": _gb(total),
                              "note": "wall_s of the periodic rows: the solver's own wall time of the whole test; "
                                      "ns_per_volume_step = wall_s / (steps x n_volumes)"
                                      + (f"; rows '{alt_label}' rerun the default solver with solver.samples_per_period = {alt}"
                                         if alt else "")}
    report["same_physics"] = same
    report["cost_breakdown"] = breakdown
    lo, hi = mode["fit_range"]
    report["growth"] = _fit(rows, "periodic", lo, hi)
    if alt:
        report["growth_alt"] = _fit(rows, alt_label, lo, hi)


def cost_breakdown(model, system, res):
    """One of each operation the periodic solver repeats, on the largest network (for reading ns_per_volume_step)."""
    import scipy.sparse as sps

    out = {"n_volumes": system.n}
    P = float(model.excitation.period)
    T = np.asarray(res.solution.T[-1], float)
    K = solver_defaults(model)["samples"]
    out["samples"] = K
    ts = per.period_samples(P, K)
    t0 = time.perf_counter()
    coefs = system.coefficients_mean(ts, T)
    out["averaging_s"] = time.perf_counter() - t0
    Tx = system.extended(0.0, T)
    t0 = time.perf_counter()
    system.energy_rate(coefs, Tx)
    out["energy_rate_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    J = system.jacobian(coefs, Tx)
    out["jacobian_s"] = time.perf_counter() - t0
    A = (sps.diags(system.M0 * system.specific_heat(T)) - 100.0 * J).tocsc()
    lin = sv.LinearSolver()
    t0 = time.perf_counter()
    lin.factor(A)
    out["splu_factor_s"] = time.perf_counter() - t0
    b = np.ones(system.n)
    t0 = time.perf_counter()
    lin.solve(b)
    out["splu_solve_s"] = time.perf_counter() - t0
    out["jacobian_nnz"] = int(J.nnz)
    out["dense_rows_over_100_nnz"] = int(np.sum(np.diff(J.tocsr().indptr) > 100))
    st = res.solution.stats
    out["run"] = {"steps": int(st.steps), "averagings": int(st.extra.get("averagings", 0)),
                  "lu_decompositions": int(st.factorizations), "newton_iterations": int(st.newton_iterations),
                  "rhs_evaluations": int(st.rhs_evaluations), "wall_s": float(st.wall_s)}
    est = (out["run"]["averagings"] * out["averaging_s"] + out["run"]["lu_decompositions"] * out["splu_factor_s"]
           + out["run"]["newton_iterations"] * out["splu_solve_s"] + out["run"]["rhs_evaluations"] * out["energy_rate_s"]
           + out["run"]["lu_decompositions"] * out["jacobian_s"])
    out["model_of_wall_s"] = {"total": est,
                              "averaging_share": out["run"]["averagings"] * out["averaging_s"] / est if est else None}
    return out


def bench_tridiagonal(n: int, repeats: int = 5) -> dict:
    """scipy.linalg.solve_banded and a numpy Thomas algorithm on a random diagonally dominant tridiagonal system."""
    from scipy.linalg import solve_banded

    rng = np.random.default_rng(12345)
    lo, up = -rng.random(n), -rng.random(n)
    lo[0] = 0.0
    up[-1] = 0.0
    d = 1.0 + np.abs(lo) + np.abs(up) + rng.random(n)
    b = rng.random(n)
    ab = np.zeros((3, n))
    ab[0, 1:] = up[:-1]
    ab[1] = d
    ab[2, :-1] = lo[1:]

    def best(f):
        ts = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            x = f()
            ts.append(time.perf_counter() - t0)
        return min(ts), x

    t_b, xb = best(lambda: solve_banded((1, 1), ab, b))

    def thomas():
        c = np.empty(n)
        g = np.empty(n)
        c[0] = up[0] / d[0]
        g[0] = b[0] / d[0]
        for i in range(1, n):
            m = d[i] - lo[i] * c[i - 1]
            c[i] = up[i] / m
            g[i] = (b[i] - lo[i] * g[i - 1]) / m
        x = np.empty(n)
        x[-1] = g[-1]
        for i in range(n - 2, -1, -1):
            x[i] = g[i] - c[i] * x[i + 1]
        return x

    t_t, xt = best(thomas) if n <= 200_000 else (None, None)
    resid = d * xb + np.concatenate([[0.0], lo[1:] * xb[:-1]]) + np.concatenate([up[:-1] * xb[1:], [0.0]]) - b
    out = {"n": n, "solve_banded_s": t_b, "solve_banded_ns_per_unknown": t_b / n * 1e9,
           "residual_max": float(np.max(np.abs(resid))), "repeats": repeats}
    if t_t is not None:
        out.update(thomas_numpy_loop_s=t_t, thomas_ns_per_unknown=t_t / n * 1e9,
                   thomas_agrees=bool(np.allclose(xt, xb, rtol=1e-10, atol=1e-12)))
    return out


# ---------------------------------------------------------------------------- targets
# ---------------------------------------------------------------------------- 3. recorded signal: resolved vs windowed
def recorded_displacement(model, span, dt=1e-3):
    """A non-periodic 1-ms displacement inside the damper's stroke: body (1.2 Hz), an incommensurate one, wheel hop (9.7 Hz)."""
    lo, hi = model.excitation.x_range()
    mid, amp = 0.5 * (lo + hi), 0.45 * (hi - lo)
    phi = (1 + 5**0.5) / 2
    t = np.arange(0.0, span + 10.0 + 1e-9, dt)  # beyond the span: the error estimate resolves a few windows past its time
    x = mid + amp * (0.5 * np.sin(2 * np.pi * 1.2 * t) + 0.3 * np.sin(2 * np.pi * 1.2 * phi * t + 0.5)
                     + 0.2 * np.sin(2 * np.pi * 9.7 * t + 1.0))
    return t, x


def bench_resolved_signal(mode: dict, report: dict):
    """The 17-volume damper driven by a recorded (non-periodic) 1-ms signal: resolved explicit Euler vs windowed averaging."""
    from fvthermal.excitation import RecordedSignal
    from fvthermal.windowed import solve_windowed_averaged, windowed_error_estimate

    span, W = float(mode["signal_span"]), float(mode["signal_window"])
    out = {"span_s": span, "window_s": W, "signal_dt_s": 1e-3, "rows": []}
    try:
        with time_budget(mode["budgets"]["signal"], "recorded signal"):
            base = _model(duration=span)
            t, x = recorded_displacement(base, span + 6 * W)
            model = build_model(load_config().with_overrides(**{"test.duration_s": span}), excitation=RecordedSignal(t, x))
            system = model.compile()
            T0 = model.T_initial
            t_out = _grid(0.0, span, min(W, span / 4))
            dd = 0.01
            _log(f"resolved signal: explicit Euler dt = {dd} s over {span:g} s (the resolved reference)")
            res = sv.solve_explicit(system, (0.0, span + W), T0, dd, _grid(0.0, span + W, dd), save_heat_rates=False)
            _log(f"resolved signal: windowed averaging, window {W:g} s, {int(W / 1e-3)} samples")
            win = solve_windowed_averaged(system, (0.0, span), T0, t_out, window_s=W, samples_per_window=int(round(W / 1e-3)),
                                          save_heat_rates=False)
            times = t_out[t_out >= W - 1e-9]
            ref_c = window_means(res.t, res.T, times, W, "centred")
            c_win = compare(model, times, _rows_at(win.t, win.T, times), ref_c)
            out["rows"].append({"solver": "explicit (resolved)", "wall_s": float(res.stats.wall_s), "steps": int(res.stats.steps),
                                "realtime_factor": (span + W) / float(res.stats.wall_s), "max_dev_K": 0.0, "reference": True})
            out["rows"].append({"solver": "windowed", "wall_s": float(win.stats.wall_s), "steps": int(win.stats.steps),
                                "realtime_factor": span / float(win.stats.wall_s), "max_dev_K": c_win["max_dev_K"],
                                "windows_evaluated": int(win.stats.extra["windows_evaluated"]), "detail": c_win,
                                "speedup_vs_resolved": float(res.stats.wall_s) * span / (span + W) / float(win.stats.wall_s)})
            tk = float(times[len(times) // 2])
            est = windowed_error_estimate(system, tk, win.at(tk), window_s=W, samples_per_window=int(round(W / 1e-3)), dt=dd)
            out["error_estimate"] = {"t_s": tk, "max_abs_K": est["max_abs_K"], "max_volume": est["max_volume"],
                                     "probes_K": model.read_probes(np.abs(est["dT_K"]))}
            out["compared"] = "window means centred on each output time (resolved) against the windowed state"
    except BudgetExceeded as exc:
        out["skipped"] = str(exc)
    report["resolved_signal"] = out


# ---------------------------------------------------------------------------- 4. a rod chain built as an engine network
def rod_chain(N, *, L=1.0, k=50.0, A=1e-4, rho_c=3.8e6, h=10.0, perimeter=0.01, T_amb=293.15, q=2.0):
    """PyRC's rod chain: N solids in series, each convecting to ambient, a heater at one end (SI)."""
    import fvthermal as fv

    from fvthermal.network import build_many

    net = fv.Network("rod chain")
    dx = L / N
    nodes = [f"n{i}" for i in range(N)]
    net.extend(build_many(fv.Solid, name=nodes, C=rho_c * A * dx))  # the engine's bulk constructors (same objects)
    net.add(fv.Boundary("amb", T_amb))
    net.extend(build_many(fv.Conduction, name=[f"k{i}" for i in range(N - 1)], a=nodes[:-1], b=nodes[1:], G=k * A / dx))
    net.extend(build_many(fv.Convection, name=[f"h{i}" for i in range(N)], a=nodes, b="amb", h=h, area=perimeter * dx))
    net.add(fv.Source("heater", "n0", Q=q))
    return net


def _best_of(f, repeats):
    """The fastest of ``repeats`` calls of ``f() -> (result, timings dict)`` (timings in s; the least total wins)."""
    best = None
    for _ in range(max(1, int(repeats))):
        r, tm = f()
        if best is None or tm["wall_s"] < best[1]["wall_s"]:
            best = (r, tm)
    return best


def _pyrc_run(N, span, n_out, rtol, budget):
    """PyRC's own build and solve of the chain (benchmarks/pyrc_chain.py): in this process when ``import pyrc`` works,
    else with the interpreter in $FVTHERMAL_PYRC_PYTHON; None when neither has PyRC."""
    import importlib.util
    import subprocess

    here = Path(__file__).resolve().parent
    kw = {"N": N, "span": span, "n_out": n_out, "rtol": rtol}
    if importlib.util.find_spec("pyrc") is not None:
        sys.path.insert(0, str(here))
        import pyrc_chain

        return pyrc_chain.run(**kw), "in this process"
    py = os.environ.get("FVTHERMAL_PYRC_PYTHON")
    if not py:
        return None, "not installed (pip install pyrc leanplot, or FVTHERMAL_PYRC_PYTHON=<python with pyrc>)"
    out = subprocess.run([py, str(here / "pyrc_chain.py"), json.dumps(kw)], capture_output=True, text=True, timeout=budget)
    if out.returncode != 0:
        return None, f"PyRC run failed: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}"
    return json.loads(out.stdout.strip().splitlines()[-1]), f"separate process ({py})"


def bench_pyrc_chain(mode: dict, report: dict):
    """Ours (ESDIRK4 on the linear chain, and BDF2; banded LU) against scipy's solve_ivp BDF on the same chain, and PyRC.

    Every run is timed in parts: ``setup_s`` (building and compiling the network, the same for ours and scipy),
    ``stepping_s`` (ours: solve_implicit; scipy: its Jacobian, the right-hand side and solve_ivp) and ``wall_s``
    (both). Each run is the fastest of ``chain_repeats`` (this machine is shared and noisy).
    """
    import scipy.sparse as sps
    from scipy.integrate import solve_ivp

    N, span = int(mode["chain_N"]), float(mode["chain_span"])
    reps = int(mode.get("chain_repeats", 3))
    out = {"n_volumes": N, "span_s": span, "ours": [], "ours_bdf2": [], "solve_ivp": [], "matched": None,
           "error_metric": "max |T - T_tight| over the output times and all volumes [K]; T_tight: solve_ivp BDF rtol 1e-10",
           "timing": "setup_s: build + compile (shared by ours and scipy); stepping_s: the integration (scipy: with its "
                     "Jacobian and rhs set-up); wall_s = both; fastest of %d runs each" % reps}
    t_eval = np.linspace(0.0, span, 61)

    def build():
        t0 = time.perf_counter()
        s = rod_chain(N).compile()
        return s, time.perf_counter() - t0

    try:
        with time_budget(mode["budgets"]["chain"], "pyrc chain"):
            def scipy_run(rtol, atol=1e-8):
                s, setup = build()
                t0 = time.perf_counter()
                T0 = np.full(s.n, 293.15)
                coefs = s.coefficients(0.0, T0)
                C = s.M0 * s.c0
                J = (sps.diags(1.0 / C) @ s.jacobian(coefs, s.extended(0.0, T0))).tocsc()

                def rhs(t, T):
                    return s.energy_rate(coefs, s.extended(t, T))[0] / C

                r = solve_ivp(rhs, (0.0, span), T0, method="BDF", t_eval=t_eval, rtol=rtol, atol=atol, jac=J)
                st = time.perf_counter() - t0
                return r, {"setup_s": setup, "stepping_s": st, "wall_s": setup + st}

            tight, tw = scipy_run(1e-10, 1e-10)
            ref = tight.y.T
            out["tight_reference"] = {"wall_s": tw["wall_s"], "rhs_evaluations": int(tight.nfev)}

            def ours_run(tol, method):
                s, setup = build()
                t0 = time.perf_counter()
                sol = sv.solve_implicit(s, (0.0, span), 293.15, 1.0, t_eval, method=method, error_tol_K=tol, save_heat_rates=False)
                st = time.perf_counter() - t0
                return sol, {"setup_s": setup, "stepping_s": st, "wall_s": setup + st}

            # esdirk4 also at looser tolerances: against a coarse contender (PyRC at rtol 1e-4 is ~0.03 K off) the fair
            # match is our cheapest run that is still at least as accurate
            loose = tuple(mode.get("chain_tols_loose", ()))
            for key, method, tols in (("ours", "esdirk4", loose + tuple(mode["chain_tols"])),
                                      ("ours_bdf2", "bdf2", mode["chain_tols"][:2])):
                for tol in tols:
                    sol, tm = _best_of(lambda: ours_run(tol, method), reps)
                    out[key].append({"method": method, "error_tol_K": tol, **tm, "steps": int(sol.stats.steps),
                                     "lu_decompositions": int(sol.stats.factorizations),
                                     "linear_solves": int(sol.stats.newton_iterations),
                                     "newton_iterations": int(sol.stats.newton_iterations),
                                     "ledger_residual": float(sol.ledger.residual),
                                     "max_err_K": float(np.max(np.abs(sol.T - ref)))})
            for rtol in mode["chain_rtols"]:
                r, tm = _best_of(lambda: scipy_run(rtol), reps)
                out["solve_ivp"].append({"rtol": rtol, "atol": 1e-8, **tm, "rhs_evaluations": int(r.nfev),
                                         "lu_decompositions": int(r.nlu), "max_err_K": float(np.max(np.abs(r.y.T - ref)))})
            # matched accuracy: for each of our runs, the cheapest scipy run at least as accurate; the best pair by stepping
            best = None
            for o in out["ours"] + out["ours_bdf2"]:
                ok = [r for r in out["solve_ivp"] if r["max_err_K"] <= o["max_err_K"]]
                if ok:
                    r = min(ok, key=lambda r: r["stepping_s"])
                    pair = {"ours": o, "solve_ivp": r, "stepping_ratio_ivp_over_ours": r["stepping_s"] / o["stepping_s"],
                            "wall_ratio_ivp_over_ours": r["wall_s"] / o["wall_s"]}
                    if best is None or pair["stepping_ratio_ivp_over_ours"] > best["stepping_ratio_ivp_over_ours"]:
                        best = pair
            out["matched"] = best
    except BudgetExceeded as exc:
        out["skipped"] = str(exc)
    # PyRC itself (not a dependency): its own build and solve_ivp of the same chain, setup included
    if mode.get("chain_pyrc", True) and "skipped" not in out:
        pr_rtol = float(mode.get("chain_pyrc_rtol", 1e-4))
        try:
            res, where = _pyrc_run(N, span, len(t_eval), pr_rtol, mode["budgets"]["chain_pyrc"])
        except Exception as exc:  # a failing optional contender must not sink the benchmark
            res, where = None, f"PyRC run failed: {type(exc).__name__}: {exc}"
        if res is None:
            out["pyrc"] = {"status": where}
        else:
            Tp = np.asarray(res["T"], float)
            tp = np.asarray(res["t"], float)
            err = float(np.max(np.abs(Tp - ref[[int(np.argmin(np.abs(t_eval - x))) for x in tp]]))) \
                if Tp.shape[1:] == ref.shape[1:] else None
            pr = {"status": "measured", "where": where, "version": res.get("pyrc_version"), "settings": res["settings"],
                  "setup_s": res["setup_s"], "solve_s": res["solve_s"], "wall_s": res["wall_s"], "max_err_K": err}
            # ours at least as accurate (the cheapest of our runs whose error is not larger), setup included
            ok = [o for o in out["ours"] if err is not None and o["max_err_K"] <= err]
            if ok:
                o = min(ok, key=lambda o: o["wall_s"])
                pr["ours"] = {"error_tol_K": o["error_tol_K"], "wall_s": o["wall_s"], "max_err_K": o["max_err_K"]}
                pr["wall_ratio_pyrc_over_ours"] = res["wall_s"] / o["wall_s"]
            out["pyrc"] = pr
    report["pyrc_chain"] = out


def bench_explicit_engine(mode: dict, report: dict):
    """The explicit Euler's engine share per step: a 17-volume network shaped like the damper with a cheap synthetic signal."""
    import fvthermal as fv

    rng = np.random.default_rng(0)
    net = fv.Network("synthetic 17")
    liq = ["l0", "l1", "l2"]
    for nm in liq:
        net.add(fv.Liquid(nm, mass0=0.1, c0=1900.0, c1=3.0))
    sol = [f"s{i}" for i in range(13)]
    for nm in sol:
        net.add(fv.Solid(nm, C=float(rng.uniform(50, 500))))
    net.add(fv.Gas("gas", mass=1e-3, cv=743.0, R=296.8, volume=1e-4))
    net.add(fv.Boundary("amb", 300.0))
    pairs = [(liq[i % 3], sol[i]) for i in range(13)] + [(sol[i], sol[i + 1]) for i in range(12)] + [(x, "amb") for x in sol[-4:]]
    size = 2 * len(pairs) + 3
    base = rng.uniform(0.5, 2.0, size)
    base[size - 3] = 2e-3  # the stream's mass flow [kg/s]
    w = 2 * np.pi * 10.0

    def f(t, T):
        return base * (1.0 + 0.5 * np.sin(w * np.asarray(t, float))[..., None])

    g = fv.SignalGroup("signal", f, size, vectorized_time=True)
    for i, (a, b) in enumerate(pairs):
        net.add(fv.Convection(f"p{i}", a, b, h=g[2 * i], area=g[2 * i + 1]))
    net.add(fv.Conduction("gas-l0", "gas", "l0", G=0.05))
    net.add(fv.Advection("stream", "l0", "l1", mdot=g[size - 3]))
    net.add(fv.Advection("return", "l1", "l0", mdot=g[size - 3]))  # the same flow back: the masses stay
    net.add(fv.Source("q0", "l0", Q=g[size - 2]))
    net.add(fv.Source("q1", "l1", Q=g[size - 1]))
    s = net.compile()
    nsteps = int(mode["synth_steps"])
    span = nsteps * 0.01
    t0 = time.perf_counter()
    for _ in range(nsteps):
        f(0.1, None)
    sig_us = (time.perf_counter() - t0) / nsteps * 1e6
    res = {}
    for path in ("kernel", "reference"):
        r = sv.solve_explicit(s, (0.0, span), 300.0, 0.01, np.linspace(0.0, span, 11), save_heat_rates=False, _path=path)
        res[path] = r.stats.wall_s / nsteps * 1e6
    report["explicit_engine"] = {"n_volumes": s.n, "n_paths": s.n_exchange, "steps": nsteps, "us_per_step": res["kernel"],
                                 "us_per_step_reference_loop": res["reference"], "signal_us_per_call": sig_us,
                                 "engine_us_per_step": res["kernel"] - sig_us,
                                 "note": "stability checked at every step; the damper's own signal function comes on top"}


def evaluate_targets(report: dict, mode_name: str) -> list:
    out = []
    full = mode_name == "full"
    base = {r["solver"]: r for r in report.get("baseline", [])}
    p = base.get("periodic")
    if p and p.get("speedup_vs_explicit"):
        out.append({"target": "default solver >= 300x faster than explicit (full test)", "value": p["speedup_vs_explicit"],
                    "limit": TARGETS["default_speedup_min"], "met": p["speedup_vs_explicit"] >= TARGETS["default_speedup_min"],
                    "binding": full})
        out.append({"target": "default solver: every probe within 0.05 K of the reference (whole history)", "value": p["max_dev_K"],
                    "limit": TARGETS["default_max_dev_K"], "met": p["max_dev_K"] <= TARGETS["default_max_dev_K"], "binding": full})
    for key in ("growth", "growth_alt"):
        g = report.get(key) or {}
        if "exponent" in g:
            full_range = g["points"] >= 3
            out.append({"target": f"growth exponent of wall time ({g['series']}), volumes {min(g['n_volumes'])}..{max(g['n_volumes'])}",
                        "value": g["exponent"], "limit": TARGETS["growth_exponent_max"],
                        "met": g["exponent"] <= TARGETS["growth_exponent_max"], "binding": full and full_range,
                        "detail": "" if full_range else "fewer than 3 sizes ran: not the 1e3..1e5 fit"})
    rows = report.get("scaling", [])
    nmax = max((r["n_rod"] for r in rows), default=None)
    built = [r for r in rows if r["n_rod"] == nmax and r.get("build_s") is not None and r["solver"].startswith("periodic")]
    if built:
        b_s = built[0]["build_s"]
        out.append({"target": f"build + compile of the N = {nmax} network <= {TARGETS['build_s_max']:g} s", "value": b_s,
                    "limit": TARGETS["build_s_max"], "met": b_s <= TARGETS["build_s_max"], "binding": full and nmax == 100_000})
    per_n = {r["n_rod"]: r for r in rows if r["solver"] == "periodic" and r.get("wall_s")}
    w17 = p.get("wall_s") if p else None
    if 10_000 in per_n:
        w = per_n[10_000]["wall_s"]
        ratio = w / w17 if w17 else None
        out.append({"target": "rod 1e4, full test, default solver <= 1 s (or <= 20x the 17-volume test)", "value": w,
                    "limit": TARGETS["rod1e4_wall_s_max"], "binding": full,
                    "met": w <= TARGETS["rod1e4_wall_s_max"] or (ratio is not None and ratio <= TARGETS["rod1e4_vs_17_max"]),
                    "detail": f"{ratio:.1f}x the 17-volume test ({w17:.3f} s)" if ratio else "17-volume test not run"})
    if 100_000 in per_n:
        w = per_n[100_000]["wall_s"]
        out.append({"target": "rod 1e5, full test, default solver <= 10 s", "value": w, "limit": TARGETS["rod1e5_wall_s_max"],
                    "met": w <= TARGETS["rod1e5_wall_s_max"], "binding": full,
                    "detail": f"build + compile {per_n[100_000]['build_s']:.2f} s on top"})
    ex = base.get("explicit")
    if ex and ex.get("wall_s") and ex.get("steps"):
        us = ex["wall_s"] / ex["steps"] * 1e6
        out.append({"target": "the paper's explicit Euler, 17 volumes: whole damper step <= 25 us", "value": us,
                    "limit": TARGETS["explicit_step_us_max"], "met": us <= TARGETS["explicit_step_us_max"], "binding": full})
    rs = report.get("resolved_signal") or {}
    wrow = next((r for r in rs.get("rows", []) if r["solver"] == "windowed"), None)
    if wrow:
        out.append({"target": "recorded signal, 17 volumes: windowed >= 100x real time", "value": wrow["realtime_factor"],
                    "limit": TARGETS["signal_realtime_min"], "met": wrow["realtime_factor"] >= TARGETS["signal_realtime_min"],
                    "binding": full})
        out.append({"target": "recorded signal: windowed within 0.1 K of resolved (every probe, window means)", "value": wrow["max_dev_K"],
                    "limit": TARGETS["signal_max_dev_K"], "met": wrow["max_dev_K"] <= TARGETS["signal_max_dev_K"], "binding": full})
    pc = (report.get("pyrc_chain") or {}).get("matched")
    if pc:
        v = pc.get("stepping_ratio_ivp_over_ours", pc["wall_ratio_ivp_over_ours"])
        out.append({"target": "rod chain N = 1000: scipy BDF / ours at matched accuracy >= 3 (stepping)", "value": v,
                    "limit": TARGETS["chain_ratio_min"], "met": v >= TARGETS["chain_ratio_min"], "binding": full,
                    "detail": f"ours {pc['ours'].get('method', 'bdf2')} tol {pc['ours']['error_tol_K']:g} K vs scipy rtol "
                              f"{pc['solve_ivp']['rtol']:g}; setup included (build + compile, the same for both): "
                              f"{pc['wall_ratio_ivp_over_ours']:.2f}"})
    pr = (report.get("pyrc_chain") or {}).get("pyrc") or {}
    if pr.get("wall_ratio_pyrc_over_ours") is not None:
        out.append({"target": "rod chain N = 1000: PyRC / ours, setup included, same accuracy >= 1000",
                    "value": pr["wall_ratio_pyrc_over_ours"], "limit": TARGETS["pyrc_ratio_min"],
                    "met": pr["wall_ratio_pyrc_over_ours"] >= TARGETS["pyrc_ratio_min"], "binding": full})
    ee = report.get("explicit_engine")
    if ee:
        out.append({"target": "explicit Euler, 17 volumes: engine share <= 25 us/step", "value": ee["engine_us_per_step"],
                    "limit": TARGETS["explicit_engine_us_max"], "met": ee["engine_us_per_step"] <= TARGETS["explicit_engine_us_max"],
                    "binding": full})
    tri = report.get("tridiagonal")
    for r in [r for r in rows if r["n_rod"] == nmax and r["solver"].startswith("periodic")]:
        if not tri:
            break
        if not r.get("ns_per_volume_step"):
            out.append({"target": f"time per step per volume at N = {nmax} ({r['solver']}) within 3x of a tridiagonal solve",
                        "value": None, "limit": TARGETS["per_volume_step_vs_tridiagonal_max"], "met": False,
                        "binding": full and nmax == 100_000, "detail": "not measured: " + str(r.get("skipped"))})
            continue
        ratio = r["ns_per_volume_step"] / tri["solve_banded_ns_per_unknown"]
        out.append({"target": f"time per step per volume at N = {nmax} ({r['solver']}) within 3x of a tridiagonal solve",
                    "value": ratio, "limit": TARGETS["per_volume_step_vs_tridiagonal_max"],
                    "met": ratio <= TARGETS["per_volume_step_vs_tridiagonal_max"], "binding": full and nmax == 100_000,
                    "detail": f"{r['ns_per_volume_step']:.0f} ns per volume-step vs {tri['solve_banded_ns_per_unknown']:.1f} ns "
                              f"per unknown (solve_banded); excluding the averaging, "
                              f"{r['ns_per_volume_newton_iteration_excl_averaging']:.0f} ns per volume per Newton iteration"})
    return out


# ---------------------------------------------------------------------------- output
def _f(x, fmt="{:.3g}", none="-"):
    if x is None:
        return none
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return fmt.format(x)


def render(doc: dict) -> str:
    L = []
    m = doc.get("machine", {})
    L.append(f"fvthermal benchmarks ({doc.get('mode')}), {m.get('date_utc')}")
    L.append(f"machine: {m.get('cpu')} | {m.get('cpu_count')} CPUs (affinity {m.get('cpu_affinity')}) | {m.get('platform')}")
    L.append(f"python {m.get('python')}, numpy {m.get('numpy')}, scipy {m.get('scipy')} | load {m.get('loadavg_start')} -> "
             f"{m.get('loadavg_end')} | git {str(m.get('git_commit', '?'))[:10]}"
             + (f" + {len(m['git_modified_files'])} modified files" if m.get("git_modified_files") else ""))
    bi = doc.get("baseline_info")
    if bi:
        L.append("")
        ref = doc.get("reference", {})
        L.append(f"1. baseline: reference damper, {bi['volumes']} volumes, {bi['duration_s']:g} s test, period {bi['period_s']:g} s")
        L.append(f"  max_dev_K / end_dev_K: largest probe deviation from the reference ({ref.get('solver')}, dt = {ref.get('dt_s')} s, "
                 f"as period means) over the output times {_f(bi.get('compared_from_s'), '{:g}')}..{bi['duration_s']:g} s "
                 f"every {bi['output_interval_s']:g} s / at the end")
        hdr = f"  {'solver':<28}{'wall_s':>10}{'steps':>10}{'speedup':>10}{'max_dev_K':>11}{'end_dev_K':>11}  notes"
        L.append(hdr)
        for r in doc.get("baseline", []):
            notes = []
            if r.get("baseline"):
                notes.append("baseline of the speed-ups")
            if r.get("default"):
                notes.append("the default solver")
            if r.get("solver") == "periodic-fine":
                notes.append("diagnostic: max_dT = reaverage_dT = 0.1 K")
            if r.get("solver") == "periodic-ripple":
                notes.append("diagnostic: ripple correction on")
            if r.get("solver") == "periodic-error-control":
                notes.append("diagnostic: error_tol_K 0.02 K, reaverage_dT 0.25 K, mean start (proposed defaults)")
            if r.get("solver") == "periodic-fine-mean-start":
                notes.append("diagnostic: as periodic-fine, started from the period mean")
            if r.get("extrapolated"):
                notes.append(f"extrapolated from {r['span_s']:g} s (deviations over that span only)")
            if r.get("solver") == "periodic-steady":
                notes.append("final values only; steps = Newton iterations")
            if r.get("skipped"):
                notes.append("SKIPPED: " + r["skipped"])
            L.append(f"  {r['solver']:<28}{_f(r.get('wall_s'), '{:.3f}'):>10}{_f(r.get('steps'), '{:d}'):>10}"
                     f"{_f(r.get('speedup_vs_explicit'), '{:.1f}'):>10}{_f(r.get('max_dev_K'), '{:.4f}'):>11}"
                     f"{_f(r.get('max_dev_end_K'), '{:.4f}'):>11}  {'; '.join(notes)}")
        sw = doc.get("baseline_samples")
        if sw:
            L.append("  periodic with K samples per period: " + ", ".join(
                f"K = {r['samples']}{' (default)' if r.get('default') else ''}: {r['max_dev_K']:.4f} K / {r['max_dev_end_K']:.4f} K"
                f" in {r['wall_s']:.2f} s" for r in sw))
        parts = [f"reference: {ref.get('solver')} dt = {ref.get('dt_s')} s, {_f(ref.get('wall_s'), '{:.0f}')} s of wall"]
        ee = ref.get("error_estimate")
        if ee:
            parts.append(f"its own error (Richardson against dt = 0.01 s) <= {ee['max_probe_K']:.4f} K")
        ic = ref.get("independent_check")
        if ic:
            parts.append(f"explicit dt = {ic['dt_s']} s differs from it by <= {ic['max_probe_diff_K']:.4f} K over {ic['span_s']:g} s")
        lc = ref.get("last_change_K")
        if lc:
            parts.append(f"probes still moved {lc['max_probe_K']:.3f} K in the last {lc['over_s']:g} s")
        L.append("  " + "; ".join(parts))
    rows = doc.get("scaling")
    if rows:
        si = doc.get("scaling_info", {})
        L.append("")
        L.append(f"2. scaling: rod refined, {si.get('span_s', 0):g} s test")
        L.append(f"  {'n_volumes':>10}  {'solver':<15}{'wall_s':>10}{'build_s':>9}{'steps':>8}{'ns/vol/step':>13}{'averagings':>11}  notes")
        for r in rows:
            notes = []
            if r.get("extrapolated"):
                notes.append(f"extrapolated from {r['span_s']:g} s")
            if r.get("skipped"):
                notes.append("SKIPPED: " + r["skipped"][:150] + ("..." if len(r["skipped"]) > 150 else ""))
            if r.get("solver", "").startswith("periodic") and r.get("averaging_s") is not None and r.get("wall_s"):
                notes.append(f"{r.get('samples')} samples; averaging {100 * r['averaging_s'] / r['wall_s']:.0f}% of wall; "
                             f"process peak RSS {r.get('peak_rss_MB')} MB")
            L.append(f"  {_f(r.get('n_volumes'), '{:d}'):>10}  {r['solver']:<15}{_f(r.get('wall_s'), '{:.3f}'):>10}"
                     f"{_f(r.get('build_s'), '{:.3f}'):>9}{_f(r.get('steps'), '{:d}'):>8}{_f(r.get('ns_per_volume_step'), '{:.0f}'):>13}"
                     f"{_f(r.get('averagings'), '{:d}'):>11}  {'; '.join(notes)}")
        for key in ("growth", "growth_alt"):
            g = doc.get(key) or {}
            if "exponent" in g:
                L.append(f"  growth exponent of wall time ({g.get('series', 'periodic')}), volumes {min(g['n_volumes'])}..{max(g['n_volumes'])}: "
                         f"{g['exponent']:.3f}" + (f" (last decade {g['exponent_last_decade']:.3f})" if "exponent_last_decade" in g else ""))
        tri = doc.get("tridiagonal")
        if tri:
            L.append(f"  tridiagonal, n = {tri['n']}: solve_banded {tri['solve_banded_ns_per_unknown']:.1f} ns/unknown"
                     + (f", numpy Thomas loop {tri['thomas_ns_per_unknown']:.0f} ns/unknown" if "thomas_ns_per_unknown" in tri else ""))
        cb = doc.get("cost_breakdown")
        if cb:
            L.append(f"  one of each at {cb['n_volumes']} volumes: averaging ({cb.get('samples')} samples) {cb['averaging_s']:.3f} s, "
                     f"energy rate {cb['energy_rate_s'] * 1e3:.2f} ms, Jacobian {cb['jacobian_s'] * 1e3:.2f} ms, "
                     f"sparse LU factor {cb['splu_factor_s'] * 1e3:.2f} ms, solve {cb['splu_solve_s'] * 1e3:.2f} ms")
        for sp in doc.get("same_physics", []):
            L.append(f"  same physics (averaged network, {sp['n_volumes']} volumes, {sp['span_s']:g} s):")
            if sp.get("skipped"):
                L.append(f"    SKIPPED: {sp['skipped']}")
                continue
            o = sp["ours"]
            L.append(f"    ours      : wall {o['wall_s']:.3f} s (averaging {o['averaging_s']:.3f} s), {o['steps']} steps, "
                     f"{o['rhs_evaluations']} rhs, {o['lu_decompositions']} LU, {o['averagings']} averagings, err {o['max_err_K']:.2e} K")
            for r in sp["solve_ivp"]:
                L.append(f"    solve_ivp rtol {r['rtol']:.0e}: wall {r['wall_s']:.3f} s (averaging {r['averaging_s']:.3f} s), "
                         f"{r['steps']} steps, {r['rhs_evaluations']} rhs, {r['lu_decompositions']} LU, "
                         f"{r['averagings']} averagings, err {r['max_err_K']:.2e} K")
            mt = sp.get("matched")
            if mt:
                L.append(f"    matched at rtol {mt['rtol']:.0e}: solve_ivp / ours = {mt['wall_ratio_ivp_over_ours']:.2f} (wall), "
                         f"{mt['stepping_ratio_ivp_over_ours']:.2f} (excluding the averaging)")
            else:
                L.append(f"    {sp.get('note', '')}")
    rs = doc.get("resolved_signal")
    if rs:
        L.append("")
        L.append(f"recorded signal (17 volumes, {rs['span_s']:g} s of a 1-ms signal, window {rs['window_s']:g} s):")
        if rs.get("skipped"):
            L.append(f"  SKIPPED: {rs['skipped']}")
        for r in rs.get("rows", []):
            L.append(f"  {r['solver']:<20} wall {r['wall_s']:.3f} s, {r['steps']} steps, {r['realtime_factor']:.0f}x real time, "
                     f"max probe dev {r['max_dev_K']:.3f} K")
        if rs.get("error_estimate"):
            e = rs["error_estimate"]
            L.append(f"  windowed error estimate at t = {e['t_s']:g} s: max {e['max_abs_K']:.3f} K ({e['max_volume']})")
    pc = doc.get("pyrc_chain")
    if pc:
        L.append("")
        L.append(f"rod chain (engine network, N = {pc['n_volumes']}, {pc['span_s']:g} s; setup = build + compile, shared):")
        if pc.get("skipped"):
            L.append(f"  SKIPPED: {pc['skipped']}")
        for o in pc.get("ours", []) + pc.get("ours_bdf2", []):
            L.append(f"  ours {o.get('method', 'bdf2'):8s} tol {o['error_tol_K']:.0e} K: stepping {_f(o.get('stepping_s'), '{:.4f}')} s, "
                     f"wall {o['wall_s']:.4f} s, {o['steps']} steps, {o['lu_decompositions']} LU, err {o['max_err_K']:.2e} K")
        for r in pc.get("solve_ivp", []):
            L.append(f"  solve_ivp BDF rtol {r['rtol']:.0e}: stepping {_f(r.get('stepping_s'), '{:.4f}')} s, wall {r['wall_s']:.4f} s, "
                     f"{r['rhs_evaluations']} rhs, {r['lu_decompositions']} LU, err {r['max_err_K']:.2e} K")
        m = pc.get("matched")
        if m:
            L.append(f"  matched: scipy / ours = {_f(m.get('stepping_ratio_ivp_over_ours'), '{:.2f}')} (stepping), "
                     f"{m['wall_ratio_ivp_over_ours']:.2f} (setup included)")
        pr = pc.get("pyrc")
        if pr:
            if pr.get("status") != "measured":
                L.append(f"  PyRC: {pr.get('status')}")
            else:
                L.append(f"  PyRC {pr.get('version') or ''} ({pr['settings']['method']}, rtol {pr['settings']['rtol']:g}; {pr['where']}): "
                         f"wall {pr['wall_s']:.2f} s (setup {pr['setup_s']:.2f} s), err {_f(pr.get('max_err_K'), '{:.2e}')} K; "
                         f"PyRC / ours = {_f(pr.get('wall_ratio_pyrc_over_ours'), '{:.0f}')}")
    ee = doc.get("explicit_engine")
    if ee:
        L.append("")
        L.append(f"explicit Euler engine share ({ee['n_volumes']} volumes, synthetic signal): {ee['us_per_step']:.1f} us/step "
                 f"(signal {ee['signal_us_per_call']:.1f} us; reference loop {ee['us_per_step_reference_loop']:.1f} us/step)")
    tg = doc.get("targets")
    if tg:
        L.append("")
        L.append("targets (printed, not asserted" + ("" if doc.get("mode") == "full" else "; this is not the full benchmark") + "):")
        for t in tg:
            L.append(f"  [{'met   ' if t['met'] else 'MISSED'}] {t['target']}: {_f(t['value'], '{:.4g}')} (limit {t['limit']:g})"
                     + (f" -- {t['detail']}" if t.get("detail") else ""))
    return "\n".join(L)


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    return x


def bench_road(mode: dict, report: dict):
    """A road drive of the default car (class C, 20 m/s) with four reference dampers: the windowed thermal models over
    ``road_drive_s`` (issue 14: a 20-minute drive in <= 1/100 of its duration), and windowed against the resolved
    reference (every 1-ms car step) over ``road_ref_s``: wall times and the largest probe difference."""
    from fvthermal.road.drive import run_drive

    out = {"road": "C", "speed_m_s": 20.0, "rows": []}
    for label, solver, dur in (("windowed", "windowed", mode["road_drive_s"]), ("windowed (short)", "windowed", mode["road_ref_s"]),
                               ("resolved (short)", "resolved", mode["road_ref_s"])):
        _log(f"road: {label}, {dur:g} s drive")
        t0 = time.perf_counter()
        s = run_drive(None, speed=20.0, duration=float(dur), road="C", seed=1, solver=solver).summary()
        wall = time.perf_counter() - t0
        out["rows"].append({"solver": label, "drive_s": float(dur), "wall_s": wall, "realtime_factor": float(dur) / wall,
                            "probes_K": {d["corner"]: d["probes_K"] for d in s["dampers"]},
                            "mean_power_W": {d["corner"]: d["mean_power_W"] for d in s["dampers"]},
                            "residual": s["energy"]["total"]["residual"]})
    a, b = out["rows"][1]["probes_K"], out["rows"][2]["probes_K"]
    out["windowed_vs_resolved_max_K"] = max(abs(a[c][p] - b[c][p]) for c in a for p in a[c])
    report["road"] = out


def bench_sweep(mode: dict, report: dict):
    """A sweep of ``sweep_points`` points (full test each): a local process pool against a Dask LocalCluster on the
    same cores (issue 15), with their tables compared; skipped where dask is not installed."""
    try:
        import dask.distributed  # noqa: F401
    except ImportError:
        report["sweep"] = {"skipped": "dask.distributed is not installed (pip install -e '.[dist]')"}
        return
    from fvthermal.studies.bench import pool_vs_dask

    _log(f"sweep: {mode['sweep_points']} points, pool against Dask LocalCluster")
    report["sweep"] = pool_vs_dask(int(mode["sweep_points"]), float(mode["sweep_span"]), serial=False)


SECTIONS = ("baseline", "scaling", "resolved_signal", "pyrc_chain", "explicit_engine", "road", "sweep")


def run(mode_name: str = "full", sections=SECTIONS, partial_out=None, mem_limit=None) -> dict:
    """Run the sections of a mode; with ``partial_out`` the document so far is written there after each section."""
    mode = MODES[mode_name]
    doc = {"schema": SCHEMA_VERSION, "mode": mode_name, "machine": machine_info(), "targets_definition": TARGETS, "complete": False}
    t0 = time.perf_counter()

    def checkpoint():
        if partial_out:
            Path(partial_out).write_text(json.dumps(_jsonable(doc), indent=1) + "\n", encoding="utf-8")

    if "baseline" in sections:
        bench_baseline(mode, doc)
        checkpoint()
    if "scaling" in sections:
        bench_scaling(mode, doc, mem_limit=mem_limit)
        checkpoint()
        biggest = max((r["n_volumes"] for r in doc["scaling"] if r.get("n_volumes")), default=1000)
        _log(f"tridiagonal solve, n = {biggest}")
        doc["tridiagonal"] = bench_tridiagonal(int(biggest))
    for name, fn in (("resolved_signal", bench_resolved_signal), ("pyrc_chain", bench_pyrc_chain),
                     ("explicit_engine", bench_explicit_engine), ("road", bench_road), ("sweep", bench_sweep)):
        if name in sections:
            _log(f"section {name}")
            fn(mode, doc)
            checkpoint()
    doc["targets"] = evaluate_targets(doc, mode_name)
    doc["total_wall_s"] = time.perf_counter() - t0
    try:
        doc["machine"]["loadavg_end"] = [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):  # pragma: no cover
        pass
    doc["machine"]["peak_rss_MB"] = _peak_rss_MB()
    doc["complete"] = True
    return _jsonable(doc)


def main(argv=None):
    ap = argparse.ArgumentParser(description="fvthermal benchmark suite (solvers side by side, one process)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--quick", action="store_true", help="reduced version (< 1 min; N <= 1000, short spans)")
    g.add_argument("--smoke", action="store_true", help="tiny version for the CI import test (a few seconds)")
    g.add_argument("--large", action="store_true", help="the 1e5-volume rod and a 20-min recorded signal (beyond the 10-min full run)")
    ap.add_argument("--json", action="store_true", help="print one JSON document instead of the table")
    ap.add_argument("--out", metavar="FILE", help="also write the JSON document to FILE")
    ap.add_argument("--sections", default=",".join(SECTIONS), help=f"comma-separated subset of: {', '.join(SECTIONS)}")
    ap.add_argument("--from-json", metavar="FILE", help="print the table of a saved JSON document and exit")
    ap.add_argument("--mem-limit-GB", type=float, default=None,
                    help="address-space cap of the scaling cases (default: 90%% of the machine's memory in the full and quick modes)")
    a = ap.parse_args(argv)
    if a.from_json:
        doc = json.loads(Path(a.from_json).read_text(encoding="utf-8"))
        print(json.dumps(doc, indent=1) if a.json else render(doc))
        return doc
    mode = "quick" if a.quick else "smoke" if a.smoke else "large" if a.large else "full"
    sections = tuple(s.strip() for s in a.sections.split(",") if s.strip())
    bad = set(sections) - set(SECTIONS)
    if bad:
        ap.error(f"--sections: unknown {sorted(bad)}; allowed: {', '.join(SECTIONS)}")
    doc = run(mode, sections, partial_out=a.out, mem_limit=None if a.mem_limit_GB is None else int(a.mem_limit_GB * 2**30))
    text = json.dumps(doc, indent=1)
    if a.out:
        Path(a.out).write_text(text + "\n", encoding="utf-8")
    print(text if a.json else render(doc))
    return doc


if __name__ == "__main__":
    main()
