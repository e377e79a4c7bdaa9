"""Uncertainty bands (``fvthermal uncertainty``, issue 15): every probe's history as a mean and a 5–95 % band.

Inputs are distributions (``KEY=normal(mu,sigma)`` or ``KEY=uniform(lo,hi)``,
:mod:`fvthermal.studies.params`), assumed independent. Two methods:

* ``lhs`` — sampling: ``N`` Latin-hypercube samples (``scipy.stats.qmc``,
  seeded), each a full run of the test; at every output time the band is the
  5 % and 95 % sample quantiles (``numpy.quantile``, linear) and the mean the
  sample mean. Which input drives the band: the standardised regression
  coefficients (SRC) of the final probe temperature on the inputs; an input's
  share is ``SRC_i^2 / sum SRC^2`` (Saltelli et al. 2008, *Global Sensitivity
  Analysis: The Primer*, §1.2.5), with the regression's R² reported (near 1:
  the response is close to linear and the shares are variance fractions).
* ``linear`` — linearised propagation (first-order, "delta method"): one run at
  the inputs' means and two per input at ``mean ± h·sigma`` (central finite
  differences, ``h = 1`` by default), giving the sensitivities
  ``S_i(t) = dT/dx_i``. The mean is the run at the means; the variance is
  ``sum (S_i sigma_i)^2``. With only normal inputs the band is
  ``mean ± 1.6449 sigma_T`` (exact for the linear model); otherwise the linear
  model is sampled (8192 Latin-hypercube draws) for its quantiles. An input's
  share is ``(S_i sigma_i)^2 / sigma_T^2`` at the end of the test. It costs
  ``1 + 2k`` runs for ``k`` inputs, and is right when the response is close to
  linear over the inputs' spread.

Samples whose values fall outside a key's allowed range (a normal tail) or
whose run fails are left out and reported (``failed``).
"""

from __future__ import annotations

import math
import time

from ..errors import ConfigError, FvthermalError
from . import executor
from .params import apply_values, design_points

__all__ = ["propagate", "history_point", "as_json", "plot_bands", "write_bands_csv", "METHODS", "Z95"]

METHODS = ("lhs", "linear")
#: The standard normal's 95 % quantile: the 5–95 % band of a normal is mean ± Z95·sigma.
Z95 = 1.6448536269514722


def history_point(payload: dict) -> dict:
    """One run (in a worker): ``{config, values, solver, duration}`` -> ``{t_s, probes_K: {probe: history}}``."""
    from ..damper.model import build_model
    from ..damper.run import run_model

    cfg = apply_values(payload["config"], payload["values"])
    model = build_model(cfg)
    res = run_model(model, payload.get("solver"), duration=payload.get("duration"))
    return {"t_s": [float(v) for v in res.solution.t],
            "probes_K": {p: [float(v) for v in h] for p, h in res.probe_history_K.items()},
            "solver": res.solver}


def _run_all(cfg, points, solver, duration, jobs, scheduler, connect_timeout):
    tasks = [(i, {"config": cfg, "values": v, "solver": solver, "duration": duration}) for i, v in enumerate(points)]
    client = executor.connect(scheduler, connect_timeout) if isinstance(scheduler, str) else scheduler
    try:
        got = {k: (r, e) for k, r, e in executor.run_tasks(history_point, tasks, jobs=jobs, scheduler=client)}
    finally:
        if isinstance(scheduler, str):
            client.close()
    return [got[i] for i in range(len(points))]


def _shares(contrib: dict) -> list:
    tot = sum(contrib.values())
    rows = [{"key": k, "share": (v / tot if tot > 0 else 0.0), "contribution_K": math.sqrt(v)} for k, v in contrib.items()]
    return sorted(rows, key=lambda r: -r["share"])


def propagate(cfg, params, *, method: str = "lhs", samples: int = 32, seed: int | None = 0, solver: str | None = None,
              duration: float | None = None, fd_step: float = 1.0, jobs: int | None = None, scheduler=None,
              connect_timeout: float = 5.0) -> dict:
    """Mean and 5–95 % band of every probe's history under the input distributions ``params``.

    Returns ``{method, params, t_s, probes: {probe: {mean_K, p05_K, p95_K}}, final: {probe: {mean_K, p05_K,
    p95_K, std_K}}, ranking: {probe: [{key, share, contribution_K}]}, ranking_overall, samples, failed, ...}``.
    """
    import numpy as np

    if method not in METHODS:
        raise ConfigError(f"--method {method!r}; allowed: {', '.join(METHODS)}")
    notdist = [p for p in params if p.kind != "dist"]
    if notdist:
        raise ConfigError(f"--param {notdist[0].key}={notdist[0].spec}: uncertainty needs distributions, "
                          "normal(mu,sigma) or uniform(lo,hi)")
    if method == "lhs" and samples < 2:
        raise ConfigError(f"--samples {samples}: allowed >= 2 (a band needs samples)")
    if not (math.isfinite(fd_step) and fd_step > 0):
        raise ConfigError(f"fd_step = {fd_step!r}: allowed > 0")
    wall0 = time.perf_counter()
    keys = [p.key for p in params]
    failed = []
    if method == "lhs":
        points = design_points(params, "lhs", samples, seed)
    else:
        mu = {p.key: p.mean() for p in params}
        points = [dict(mu)]
        for p in params:
            h = fd_step * p.std()
            points += [{**mu, p.key: p.mean() + h}, {**mu, p.key: p.mean() - h}]
    apply_values(cfg, {k: (p.mean() if p.kind == "dist" else p.values[0]) for k, p in zip(keys, params)})  # keys valid
    runs = _run_all(cfg, points, solver, duration, jobs, scheduler, connect_timeout)
    good = [(pt, r) for pt, (r, e) in zip(points, runs) if e is None]
    for i, (pt, (r, e)) in enumerate(zip(points, runs)):
        if e is not None:
            failed.append({"sample": i, "inputs": pt, "error": e})
    if method == "linear" and failed:
        raise FvthermalError(f"uncertainty --method linear: the run at {failed[0]['inputs']} failed: {failed[0]['error']}")
    if len(good) < 2:
        raise FvthermalError(f"uncertainty: {len(failed)} of {len(points)} runs failed (first: {failed[0]['error']})")
    t = np.asarray(good[0][1]["t_s"])
    probes = list(good[0][1]["probes_K"])
    H = {p: np.array([r["probes_K"][p] for _, r in good]) for p in probes}  # (runs, times)
    out_probes, final, ranking = {}, {}, {}
    extra = {}
    if method == "lhs":
        X = np.array([[pt[k] for k in keys] for pt, _ in good], float)
        Xs = (X - X.mean(0)) / np.where(X.std(0) > 0, X.std(0), 1.0)
        r2 = {}
        for p in probes:
            h = H[p]
            mean, (p05, p95) = h.mean(0), np.quantile(h, [0.05, 0.95], axis=0, method="hazen")
            out_probes[p] = {"mean_K": mean, "p05_K": p05, "p95_K": p95}
            y = h[:, -1]
            final[p] = {"mean_K": float(mean[-1]), "p05_K": float(p05[-1]), "p95_K": float(p95[-1]), "std_K": float(y.std(ddof=1))}
            if len(good) >= len(keys) + 2 and y.std() > 0:
                A = np.column_stack([np.ones(len(y)), Xs])
                coef, *_ = np.linalg.lstsq(A, (y - y.mean()) / y.std(), rcond=None)
                src = coef[1:]
                fit = A @ coef
                ys = (y - y.mean()) / y.std()
                r2[p] = float(1.0 - np.sum((ys - fit) ** 2) / np.sum(ys ** 2))
                ranking[p] = _shares({k: float(s ** 2) * float(y.std()) ** 2 for k, s in zip(keys, src)})
            else:
                ranking[p] = []
        extra["regression_r2"] = r2
        extra["samples"] = len(points)
    else:
        base = {p: H[p][0] for p in probes}
        S = {}
        for j, par in enumerate(params):
            h = fd_step * par.std()
            for p in probes:
                S.setdefault(p, {})[par.key] = (H[p][1 + 2 * j] - H[p][2 + 2 * j]) / (2 * h)
        sig = {par.key: par.std() for par in params}
        all_normal = all(par.dist == "normal" for par in params)
        if not all_normal:
            from scipy.stats import qmc

            U = qmc.LatinHypercube(d=len(params), rng=seed).random(8192)
            D = np.column_stack([[par.ppf(u) - par.mean() for u in U[:, j]] for j, par in enumerate(params)])
        for p in probes:
            var = sum((S[p][k] * sig[k]) ** 2 for k in keys)
            std = np.sqrt(var)
            if all_normal:
                p05, p95 = base[p] - Z95 * std, base[p] + Z95 * std
            else:
                Smat = np.array([S[p][k] for k in keys])  # (k, times)
                samp = base[p][None, :] + D @ Smat
                p05, p95 = np.quantile(samp, [0.05, 0.95], axis=0)
            out_probes[p] = {"mean_K": base[p], "p05_K": p05, "p95_K": p95}
            final[p] = {"mean_K": float(base[p][-1]), "p05_K": float(p05[-1]), "p95_K": float(p95[-1]), "std_K": float(std[-1])}
            ranking[p] = _shares({k: float((S[p][k][-1] * sig[k]) ** 2) for k in keys})
        extra["sensitivities_K_per_unit"] = {p: {k: float(S[p][k][-1]) for k in keys} for p in probes}
        extra["fd_step_sigma"] = fd_step
        extra["runs"] = len(points)
    overall = {k: 0.0 for k in keys}
    for p in probes:
        for row in ranking[p]:
            overall[row["key"]] += row["share"] / len(probes)
    return {
        "kind": "uncertainty",
        "method": method,
        "params": [{"key": par.key, "spec": par.spec, "mean": par.mean(), "std": par.std()} for par in params],
        "seed": seed,
        "solver": good[0][1]["solver"],
        "t_s": t,
        "probes": out_probes,
        "final": final,
        "ranking": ranking,
        "ranking_overall": sorted(({"key": k, "share": v} for k, v in overall.items()), key=lambda r: -r["share"]),
        "failed": failed,
        "wall_s": time.perf_counter() - wall0,
        **extra,
    }


def as_json(result: dict) -> dict:
    """The result as plain JSON types (arrays as lists, non-finite numbers as ``null``)."""
    from ..results import jsonable

    return jsonable(result)


def write_bands_csv(result: dict, path) -> None:
    """``time_s,<probe>_mean_K,<probe>_p05_K,<probe>_p95_K,...``."""
    from pathlib import Path

    t = result["t_s"]
    probes = list(result["probes"])
    cols = ["time_s"] + [f"{p}_{s}_K" for p in probes for s in ("mean", "p05", "p95")]
    lines = [",".join(cols)]
    for i in range(len(t)):
        vals = [t[i]] + [result["probes"][p][f"{s}_K"][i] for p in probes for s in ("mean", "p05", "p95")]
        lines.append(",".join(repr(float(v)) for v in vals))
    Path(path).write_text("\n".join(lines) + "\n")


def plot_bands(result: dict, path, title: str | None = None):
    """Draw every probe's mean (line) and 5–95 % band in °C against time [min] (:func:`fvthermal.plots.bands_figure`);
    needs matplotlib."""
    from ..plots import bands_figure, save_figure

    save_figure(bands_figure(result, title), path)
    return path
