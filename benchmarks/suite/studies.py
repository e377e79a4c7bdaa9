"""Sections road and sweep."""

from __future__ import annotations

import time

from .common import _log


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
