"""Parameter sweeps (``fvthermal sweep``; README, "Design studies"): one table of inputs and results.

A sweep runs the configuration's test at every point of a design
(:func:`fvthermal.studies.params.design_points`: a grid of lists and ranges, or
a seeded Latin hypercube), on a local process pool or a Dask cluster
(:mod:`fvthermal.studies.executor`). Its folder (``--out``) holds:

* ``design.json`` — the configuration, the parameters and every point's inputs,
  written before the first point runs;
* ``points.jsonl`` — one JSON line per point, appended (and flushed to disk) as
  each point finishes, in completion order. A sweep that stops (killed, a
  lost cluster, ``stop_after``) loses no finished point: ``resume=True``
  (``--resume``) reads this file, checks that the design is the same, and runs
  only the points that have no successful line (failed points are re-run);
  a torn last line (a kill while writing) is dropped;
* ``sweep.csv`` (and ``sweep.parquet`` where pyarrow is installed) — the table,
  one row per point in design order; ``summary.json`` — the JSON summary.

Table columns: ``point``, one column per parameter key, ``status`` (``ok``,
``failed`` or ``pending``), ``error``, ``n_volumes``, ``final_K.<probe>`` and
``peak_K.<probe>`` (the last and the highest value of the probe's history [K];
for the periodic solvers these are period means), ``mean_power_W`` (energy put
in / test duration: dissipated power and gas compression work; empty for
``periodic-steady``, which has no history), ``ledger_residual`` (relative
energy imbalance), ``t_end_s``, ``margin_K.<limit>`` when the configuration has
``[limits]`` (:mod:`fvthermal.studies.limits`), and ``wall_s`` (the point's
wall time, build included). Every column but ``wall_s`` is the same whichever
executor ran the points.

Values from lists and ranges are checked before anything starts (one bad value
is bad input); a point that fails later (a geometry that does not fit, a
sampled value outside a key's range, a solver failure, an energy ledger that does
not close to 1e-6) is a failed row with its error, and the other points complete.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import shutil
import time
from pathlib import Path

from ..errors import FvthermalError
from . import executor
from .params import apply_values, design_points

__all__ = ["run_sweep", "run_point", "read_points", "table_rows", "write_table", "TABLE_FILES"]

TABLE_FILES = ("design.json", "points.jsonl", "sweep.csv", "sweep.parquet", "summary.json")
_DESIGN_VERSION = 1


def run_point(payload: dict) -> dict:
    """Run one point (in a worker): ``payload = {config, values, solver, duration, size}`` -> its results; the
    point's own size is checked first (``size``: the command's limits, :func:`fvthermal.commands._sizing.check_point`)."""
    from ..damper.model import build_model
    from ..damper.run import run_model

    t0 = time.perf_counter()
    cfg = apply_values(payload["config"], payload["values"])
    from ..commands._sizing import check_point

    check_point(cfg, payload.get("solver"), payload.get("duration"), payload.get("size"))  # again, where it runs
    model = build_model(cfg)
    res = run_model(model, payload.get("solver"), duration=payload.get("duration"))
    sol = res.solution
    from ..results import ledger_failure

    why = ledger_failure(sol)
    if why:  # a point whose energy does not balance is a failed row, never a number in the table
        raise FvthermalError(why)
    t_end = float(sol.t[-1])
    finite = [i for i, t in enumerate(sol.t) if math.isfinite(t)]
    peak = {p: float(max(h[i] for i in finite) if math.isfinite(t_end) else max(h)) for p, h in res.probe_history_K.items()}
    out = {
        "n_volumes": len(model.volume_names),
        "solver": res.solver,
        "final_K": {p: float(v) for p, v in res.probes_K.items()},
        "peak_K": peak,
        "mean_power_W": float(sol.ledger.input_J / t_end) if math.isfinite(t_end) and t_end > 0 else None,
        "ledger_residual": float(sol.ledger.residual),
        "t_end_s": t_end if math.isfinite(t_end) else None,
    }
    if cfg.get("limits"):
        from .limits import limit_report

        out["margin_K"] = {n: r["margin_K"] for n, r in limit_report(model, res).items()}
    out["wall_s"] = time.perf_counter() - t0
    return out


# ------------------------------------------------------------------------------------------ files
def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def read_points(path) -> dict:
    """The records of ``points.jsonl``, the last line of each point winning; a torn last line is dropped
    (and cut from the file, so that appending goes on cleanly)."""
    path = Path(path)
    recs = {}
    if not path.exists():
        return recs
    raw = path.read_bytes()
    good = 0
    pos = 0
    for line in raw.splitlines(keepends=True):
        pos += len(line)
        if not line.endswith(b"\n"):
            break
        try:
            rec = json.loads(line)
        except ValueError:
            break
        recs[int(rec["point"])] = rec
        good = pos
    if good != len(raw):
        with path.open("r+b") as fh:
            fh.truncate(good)
    return recs


def _flat(rec: dict) -> dict:
    row = {}
    for k, v in rec.items():
        if isinstance(v, dict) and k != "inputs":
            for kk, vv in v.items():
                row[f"{k}.{kk}"] = vv
        elif k != "inputs":
            row[k] = v
    return row


def table_rows(design: dict, records: dict) -> tuple:
    """``(columns, rows)``: one row per design point, in design order (``pending`` where no record)."""
    keys = list(design["params_keys"])
    rows, result_cols = [], []
    for pt in design["points"]:
        i = pt["point"]
        rec = records.get(i)
        row = {"point": i, **pt["inputs"]}
        if rec is None:
            row.update({"status": "pending", "error": None})
        else:
            flat = _flat(rec)
            row.update({"status": flat.pop("status"), "error": flat.pop("error", None)})
            flat.pop("point", None)
            for c in flat:
                if c not in result_cols:
                    result_cols.append(c)
            row.update(flat)
        rows.append(row)
    result_cols.sort(key=lambda c: (c == "wall_s", 0))  # wall time last
    cols = ["point", *keys, "status", "error", *[c for c in result_cols if c not in keys]]
    return cols, rows


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_table(out: Path, columns: list, rows: list) -> dict:
    """Write ``sweep.csv`` (and ``sweep.parquet`` when pyarrow is installed); returns the file names."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    _atomic_write(out / "sweep.csv", buf.getvalue().encode())
    files = {"csv": str(out / "sweep.csv"), "parquet": None}
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return files
    data = {}
    for c in columns:
        vals = [r.get(c) for r in rows]
        try:
            data[c] = pa.array(vals, type=pa.string() if c in ("status", "error", "solver") else None)
        except (pa.ArrowInvalid, pa.ArrowTypeError):
            data[c] = pa.array([None if v is None else str(v) for v in vals], type=pa.string())
    tmp = out / f".sweep.parquet.tmp-{os.getpid()}"
    pq.write_table(pa.table(data), tmp)
    os.replace(tmp, out / "sweep.parquet")
    files["parquet"] = str(out / "sweep.parquet")
    return files


def _canon(obj) -> str:
    return json.dumps(obj, sort_keys=True, default=str)


# ------------------------------------------------------------------------------------------ the sweep
def run_sweep(cfg, params, *, out, method: str = "grid", n: int | None = None, seed: int | None = None,
              solver: str | None = None, duration: float | None = None, jobs: int | None = None, scheduler=None,
              connect_timeout: float = 5.0, resume: bool = False, force: bool = False, stop_after: int | None = None,
              on_point=None, size_limits: dict | None = None) -> dict:
    """Run a sweep into folder ``out``; returns the summary (also written to ``summary.json``).

    ``scheduler``: ``None`` (local: ``jobs`` processes, default the cores; ``jobs=1`` in this process),
    an address ``tcp://host:port`` or a ``dask.distributed.Client``. ``stop_after``: run at most this many
    new points, then stop (``resume=True`` continues). ``on_point(record)`` is called as each point finishes.
    """
    t0 = time.perf_counter()
    points = design_points(params, method, n, seed)
    for p in params:  # values from lists and ranges are checked up front: one bad value is bad input
        if p.kind != "dist":
            for v in p.values:
                apply_values(cfg, {p.key: v})
    if stop_after is not None and stop_after < 0:
        raise FvthermalError(f"stop_after = {stop_after}: allowed >= 0")
    design = {
        "version": _DESIGN_VERSION,
        "params": [{"key": p.key, "spec": p.spec, "kind": p.kind} for p in params],
        "params_keys": [p.key for p in params],
        "method": method, "n": n if method == "lhs" else None, "seed": seed if method == "lhs" else None,
        "solver": solver, "duration_s": duration,
        "config_source": cfg.source, "config": cfg.tree,
        "points": [{"point": i, "inputs": pt} for i, pt in enumerate(points)],
    }
    out = Path(out)
    if resume:
        if not (out / "design.json").is_file():
            raise FvthermalError(f"--resume: {str(out)!r} holds no sweep (no design.json); start it without --resume")
        old = json.loads((out / "design.json").read_text())
        for field in ("params", "method", "n", "seed", "solver", "duration_s", "config", "points"):
            if _canon(old.get(field)) != _canon(design.get(field)):
                raise FvthermalError(f"--resume: the sweep in {str(out)!r} has a different {field}; "
                                     "resume with the same configuration and options, or start a new --out")
    elif out.exists() and any(out.iterdir()):
        if not force:
            raise FvthermalError(f"output folder {str(out)!r} exists and is not empty; --resume continues the sweep in it, "
                                 "--force starts it again")
    client = None
    if isinstance(scheduler, str):  # connect before anything is written or started
        client = executor.connect(scheduler, connect_timeout)
    try:
        if not resume:
            if out.exists() and force:
                shutil.rmtree(out)
            out.mkdir(parents=True, exist_ok=True)
            _atomic_write(out / "design.json", json.dumps(design, indent=1, default=str).encode())
        records = read_points(out / "points.jsonl")
        todo = [pt for pt in design["points"] if records.get(pt["point"], {}).get("status") != "ok"]
        if stop_after is not None:
            todo = todo[:stop_after]
        tasks = [(pt["point"], {"config": cfg, "values": pt["inputs"], "solver": solver, "duration": duration,
                                "size": size_limits})
                 for pt in todo]
        inputs = {pt["point"]: pt["inputs"] for pt in design["points"]}
        with (out / "points.jsonl").open("a", encoding="utf-8") as fh:
            for key, result, error in executor.run_tasks(run_point, tasks, jobs=jobs,
                                                         scheduler=client if client is not None else scheduler):
                rec = {"point": key, "inputs": inputs[key], "status": "ok" if error is None else "failed", "error": error}
                if result:
                    rec.update(result)
                fh.write(json.dumps(rec) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
                records[key] = rec
                if on_point is not None:
                    on_point(rec)
    finally:
        if client is not None:
            client.close()
    columns, rows = table_rows(design, records)
    files = write_table(out, columns, rows)
    files["points"] = str(out / "points.jsonl")
    ok = [r for r in rows if r["status"] == "ok"]
    failed = [r for r in rows if r["status"] == "failed"]
    pending = [r for r in rows if r["status"] == "pending"]
    result_cols = [c for c in columns if c.startswith(("final_K.", "peak_K.", "margin_K.")) or c in ("mean_power_W", "wall_s")]
    ranges = {}
    for c in result_cols:
        vals = [r[c] for r in ok if isinstance(r.get(c), (int, float))]
        if vals:
            ranges[c] = {"min": min(vals), "max": max(vals)}
    summary = {
        "kind": "sweep",
        "out": str(out),
        "points": len(rows), "ok": len(ok), "failed": len(failed), "pending": len(pending), "complete": not pending,
        "method": method, "seed": design["seed"], "params": design["params"],
        "scheduler": scheduler if isinstance(scheduler, str) else (None if scheduler is None else "client"),
        "jobs": jobs, "solver": solver, "duration_s": duration,
        "failures": [{"point": r["point"], "inputs": inputs[r["point"]], "error": r["error"]} for r in failed],
        "columns": columns, "files": files, "ranges": ranges,
        "wall_s": time.perf_counter() - t0,
    }
    _atomic_write(out / "summary.json", json.dumps(summary, indent=2, default=str).encode())
    return summary
