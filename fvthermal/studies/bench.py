"""A 100-point sweep's wall time: the local process pool against a Dask ``LocalCluster`` on the same cores.

For ``benchmarks/run.py`` (benchmarks/README.md): :func:`pool_vs_dask` runs the same sweep
(a grid over ``heat_transfer.fan_air_speed_m_s`` and ``oil.nu40_cSt``, the
reference damper, the default periodic solver) three ways in this process and
returns the wall times, the ratio to the pool, and whether the tables agree
(every column but ``wall_s``):

* ``pool``: :class:`concurrent.futures.ProcessPoolExecutor` with ``workers`` processes;
* ``dask``: ``LocalCluster(n_workers=workers, threads_per_worker=1, processes=True)``,
  the cluster's start-up excluded (it is reported apart as ``dask_startup_s``);
* ``serial``: one process, the baseline of both.

``python -m fvthermal.studies.bench [N]`` prints the result as JSON.
"""

from __future__ import annotations

import csv
import os
import tempfile
import time
from pathlib import Path

__all__ = ["pool_vs_dask"]


def _table(out):
    with open(Path(out) / "sweep.csv", newline="") as fh:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(fh)]


def _differences(a, b) -> dict:
    """Cells that differ between two tables, and the largest difference of a numeric cell."""
    n, worst, where = 0, 0.0, None
    for ra, rb in zip(a, b):
        for k in ra:
            if ra[k] != rb.get(k):
                n += 1
                try:
                    d = abs(float(ra[k]) - float(rb[k]))
                except (TypeError, ValueError):
                    d = float("inf")
                if d > worst:
                    worst, where = d, f"point {ra['point']} {k}"
    return {"cells": n, "max_abs": worst, "where": where}


def pool_vs_dask(n_points: int = 100, duration_s: float = 6000.0, workers: int | None = None, dask: bool = True,
                 serial: bool = True) -> dict:
    """Wall times [s] of an ``n_points`` sweep (a square-ish grid) run serially, on a pool and on Dask."""
    from ..damper.config import load_config
    from .params import parse_params
    from .sweep import run_sweep

    workers = workers or os.cpu_count() or 1
    a = max(1, int(round(n_points ** 0.5)))
    b = max(1, -(-n_points // a))
    cfg = load_config()
    params = parse_params([f"heat_transfer.fan_air_speed_m_s=0:8:{a}" if a > 1 else "heat_transfer.fan_air_speed_m_s=3",
                           f"oil.nu40_cSt=10:30:{b}" if b > 1 else "oil.nu40_cSt=15"], cfg)
    out = {"n_points": a * b, "duration_s": duration_s, "workers": workers, "cpu_count": os.cpu_count()}
    with tempfile.TemporaryDirectory(prefix="fvthermal-bench-") as tmp:
        tables = {}

        def timed(name, **kw):
            t0 = time.perf_counter()
            s = run_sweep(cfg, params, out=Path(tmp) / name, duration=duration_s, **kw)
            out[f"{name}_s"] = time.perf_counter() - t0
            out[f"{name}_ok"] = s["ok"]
            tables[name] = _table(Path(tmp) / name)

        if serial:
            timed("serial", jobs=1)
        timed("pool", jobs=workers)
        if dask:
            from dask.distributed import Client, LocalCluster

            t0 = time.perf_counter()
            with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
                    Client(cluster, set_as_default=False) as client:
                out["dask_startup_s"] = time.perf_counter() - t0
                timed("dask", scheduler=client)
        for name in tables:
            if name != "pool":
                out[f"{name}_over_pool"] = out[f"{name}_s"] / out["pool_s"]
                out[f"{name}_table_identical"] = tables[name] == tables["pool"]
                out[f"{name}_differences"] = _differences(tables[name], tables["pool"])
    return out


if __name__ == "__main__":  # pragma: no cover
    import json
    import sys

    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    print(json.dumps(pool_vs_dask(n), indent=2))
