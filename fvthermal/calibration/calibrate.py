"""Calibration: bounded least squares of configuration parameters on measured probe temperatures.

The measured file is the ``--measured`` CSV of ``fvthermal run``
(:func:`fvthermal.plots.check_measured_csv`): a header ``time_s`` followed by
probe columns, ``<probe>`` or ``<probe>_C`` in °C, ``<probe>_K`` in kelvin; an
empty cell is "not measured then"; ``#`` lines are comments.

* **one data row**: final values, compared with the model's stabilisation
  temperatures (solver ``periodic-steady`` by default, Table 1's meaning) or,
  with ``solver="periodic"``, its values at the end of the test;
* **several rows**: histories, compared with the model's probe histories
  (solver ``periodic``) interpolated linearly at the measured times, which
  must lie inside the test's duration.

The residuals r = T_model − T_measured [K] of every measured value are
minimised with :func:`scipy.optimize.least_squares` (trust-region
reflective, bounds as given). At the solution, with the Jacobian J,

    cov = s² (JᵀJ)⁻¹,   s² = Σ r² / (m − n)   (or σ² when the noise σ is given),

the standard errors are √diag(cov) and the correlations cov_ij/(σ_i σ_j);
with m = n and no σ there is no residual to estimate the noise from, and
the standard errors are reported as None. A fit that does not converge is
reported as such, with its best point, and no calibrated file is written.

Parameters are named as in ``--param`` of ``fvthermal sensitivity``: any
continuous numeric configuration key (``heat_transfer.external_C``,
``heat_transfer.scale.internal``, ``geometry.reserve_oil_level_mid_m``...);
default bounds are the key's allowed range.

>>> [(p.key, p.lo, p.hi) for p in parse_fit("heat_transfer.external_C=0.1:20,heat_transfer.external_m")]
[('heat_transfer.external_C', 0.1, 20.0), ('heat_transfer.external_m', 0.0, 2.0)]
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ._common import initial_K, numeric_key, parameter_value, probe_run, set_parameters

__all__ = ["FitParam", "Measured", "parse_fit", "read_measured", "calibrate", "write_calibrated", "format_report"]


@dataclass(frozen=True)
class FitParam:
    """A parameter to fit: configuration ``key`` and its bounds [lo, hi]."""

    key: str
    lo: float
    hi: float
    given: bool = True  # False: the key's allowed range (an open end is moved just inside)


@dataclass(frozen=True)
class Measured:
    """Measured probe temperatures [K]: ``t`` (s), ``T_K`` (probe -> array, NaN = not measured), ``final``."""

    path: str
    t: np.ndarray
    T_K: dict
    final: bool


def _schema_range(key: str):
    from ..damper.config import SCHEMA

    if key.startswith("heat_transfer.scale."):
        return 0.0, 100.0
    node = SCHEMA
    for part in key.split("."):
        part = part.split("[")[0]
        if not isinstance(node, dict) or part not in node:
            return -math.inf, math.inf
        node = node[part]
    if isinstance(node, tuple) and isinstance(node[2], tuple) and len(node[2]) == 2 \
            and all(isinstance(v, (int, float)) for v in node[2]):
        return float(node[2][0]), float(node[2][1])
    return -math.inf, math.inf


def _number(text: str, spec: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"--fit {spec}: bound {text!r} is not a number; allowed NAME or NAME=LO:HI") from None
    if not math.isfinite(v):
        raise ConfigError(f"--fit {spec}: bound {text!r} is not finite")
    return v


def parse_fit(text) -> list:
    """``"NAME[=LO:HI],..."`` (a string or a list of them) -> [FitParam]; bad names and bounds refused."""
    specs = [text] if isinstance(text, str) else list(text)
    out, seen = [], set()
    for spec_all in specs:
        for spec in (s.strip() for s in spec_all.split(",")):
            if not spec:
                raise ConfigError(f"--fit {spec_all!r}: an empty entry; allowed NAME[=LO:HI],...")
            key, _, bounds = spec.partition("=")
            key = key.strip()
            numeric_key(key, "--fit")
            lo, hi = _schema_range(key)
            given = bool(bounds)
            if bounds:
                parts = bounds.split(":")
                if len(parts) != 2:
                    raise ConfigError(f"--fit {spec}: bounds {bounds!r}; allowed LO:HI")
                lo, hi = _number(parts[0], spec), _number(parts[1], spec)
                if not lo < hi:
                    raise ConfigError(f"--fit {spec}: lower bound {lo!r} is not below the upper bound {hi!r}")
            if key in seen:
                raise ConfigError(f"--fit {key}: given twice")
            seen.add(key)
            out.append(FitParam(key, lo, hi, given))
    if not out:
        raise ConfigError("--fit: no parameter; allowed NAME[=LO:HI],...")
    return out


def read_measured(path, probes) -> Measured:
    """The measured file, checked against the model's ``probes``; kelvin inside."""
    from ..plots import check_measured_csv

    try:
        t, temps = check_measured_csv(path, probes=list(probes))
    except (ValueError, FileNotFoundError) as exc:
        raise ConfigError(f"--measured: {exc}") from None
    T_K = {p: np.asarray(v, float) + 273.15 for p, v in temps.items()}
    T_K = {p: v for p, v in T_K.items() if np.any(np.isfinite(v))}
    if not T_K:
        raise ConfigError(f"--measured {path}: no measured temperature in any probe column "
                          f"(allowed columns: {', '.join(probes)}, as <probe>[_C] in °C or <probe>_K in K)")
    return Measured(str(path), np.asarray(t, float), T_K, final=len(t) == 1)


def _allowed(cfg, key, v) -> bool:
    try:
        set_parameters(cfg, {key: v})
    except ConfigError:
        return False
    return True


def _inside(cfg, p: FitParam) -> FitParam:
    """Default bounds: an end the key's range excludes (e.g. (0, 2]) moves inside by 1e-9 of the range."""
    if p.given:
        return p
    lo, hi = p.lo, p.hi
    eps = 1e-9 * (hi - lo if math.isfinite(hi - lo) else 1.0)
    if math.isfinite(lo) and not _allowed(cfg, p.key, lo):
        lo += eps
    if math.isfinite(hi) and not _allowed(cfg, p.key, hi):
        hi -= eps
    return FitParam(p.key, lo, hi, False)


def _residual_function(cfg, params, measured: Measured, solver: str):
    keys = [p.key for p in params]
    names = [p for p in measured.T_K]
    if measured.final:
        target = np.array([measured.T_K[p][0] for p in names])
        labels = [(p, None) for p in names]
    else:
        labels, target = [], []
        for p in names:
            ok = np.isfinite(measured.T_K[p])
            for k in np.nonzero(ok)[0]:
                labels.append((p, float(measured.t[k])))
                target.append(measured.T_K[p][k])
        target = np.array(target)

    def model_values(x):
        c = set_parameters(cfg, dict(zip(keys, (float(v) for v in x))))
        if measured.final:
            T = probe_run(c, solver)
            return np.array([T[p] for p in names])
        t, hist = probe_run(c, solver, history=True)
        return np.array([np.interp(tk, t, hist[p]) for p, tk in labels])

    best = {"cost": math.inf, "x": None}

    def fun(x):
        try:
            r = model_values(x) - target
        except ConfigError as exc:
            at = ", ".join(f"{k} = {float(v):.6g}" for k, v in zip(keys, x))
            so_far = ("" if best["x"] is None else "; best point so far: " + ", ".join(
                f"{k} = {float(v):.6g}" for k, v in zip(keys, best["x"])) + f" (RMS {math.sqrt(best['cost'] / len(target)):.3g} K)")
            raise ConfigError(f"calibrate: the fit tried {at}, where the model is refused ({exc}); narrow the --fit "
                              f"bounds{so_far}") from None
        c = float(r @ r)
        if c < best["cost"]:
            best["cost"], best["x"] = c, np.array(x, float)
        return r

    return fun, labels, target, model_values


def calibrate(cfg, params, measured: Measured, *, solver: str | None = None, sigma_K: float | None = None,
              max_evaluations: int | None = None) -> dict:
    """Fit ``params`` (list of :class:`FitParam`) to ``measured``; the report (see the module docstring).

    Returns
    -------
    dict
        ``fitted``, ``start``, ``bounds``, ``stderr`` (None where undetermined), ``correlation``,
        ``residuals_K`` (probe -> model − measured [K]; for histories the RMS), ``converged``,
        ``status``, ``message``, ``evaluations``, ``dof``, ``sigma_K``, ``mode``, ``at_bound``,
        and for final values ``relative_difference`` ((T_meas − T_model)/(T_meas − T_ini)) and ``model_K``.
    """
    from scipy.optimize import least_squares

    if solver is None:
        solver = "periodic-steady" if measured.final else "periodic"
    if not measured.final and solver == "periodic-steady":
        raise ConfigError("calibrate: histories need a transient solver; periodic-steady gives final values only")
    if sigma_K is not None and not (math.isfinite(sigma_K) and sigma_K > 0):
        raise ConfigError(f"--sigma = {sigma_K!r} K: allowed a finite number > 0")
    duration = float(cfg.get("test.duration_s"))
    if not measured.final and (measured.t[-1] > duration * (1 + 1e-12) or measured.t[0] < 0):
        raise ConfigError(f"--measured {measured.path}: times {measured.t[0]:g}..{measured.t[-1]:g} s are outside the test "
                          f"(0..{duration:g} s, test.duration_s)")
    x0 = np.array([parameter_value(cfg, p.key, "--fit") for p in params])
    params = [_inside(cfg, p) for p in params]
    lo = np.array([p.lo for p in params])
    hi = np.array([p.hi for p in params])
    for p, v in zip(params, x0):
        if not p.lo <= v <= p.hi:
            raise ConfigError(f"--fit {p.key}={p.lo:g}:{p.hi:g}: the start value {v:g} (the configuration's) lies outside "
                              f"the bounds; widen them or set the start in the configuration")
        for b in (p.lo, p.hi):
            if math.isfinite(b):
                try:
                    set_parameters(cfg, {p.key: b})
                except ConfigError as exc:
                    raise ConfigError(f"--fit {p.key}: bound {b:g} is not an allowed value ({exc})") from None
    fun, labels, target, model_values = _residual_function(cfg, params, measured, solver)
    m, n = len(target), len(params)
    if m < n:
        raise ConfigError(f"calibrate: {m} measured value(s) for {n} parameter(s); allowed: at least as many values as parameters")
    scale = np.where(np.abs(x0) > 0, np.abs(x0), 1.0)
    x0f = np.clip(x0, lo, hi)
    x0f = np.where(x0f == lo, x0f + 1e-9 * scale, x0f)
    x0f = np.where(x0f == hi, x0f - 1e-9 * scale, x0f)
    res = least_squares(fun, x0f, bounds=(lo, hi), x_scale=scale, diff_step=1e-4, method="trf",
                        max_nfev=max_evaluations or 60 * n, xtol=1e-10, ftol=1e-10, gtol=1e-10)
    r = np.asarray(res.fun, float)
    J = np.asarray(res.jac, float)
    dof = m - n
    ssr = float(r @ r)
    keys = [p.key for p in params]
    stderr = {k: None for k in keys}
    corr = {k: {k2: None for k2 in keys} for k in keys}
    note = None
    s2 = sigma_K**2 if sigma_K is not None else (ssr / dof if dof > 0 else None)
    sv = np.linalg.svd(J, compute_uv=False) if J.size else np.zeros(0)
    identifiable = bool(sv.size == n and sv[-1] > 1e-10 * max(sv[0], 1e-300))
    if not identifiable:
        dead = [k for k, col in zip(keys, J.T) if not np.any(col)]
        note = ("the Jacobian is singular: " + (f"{', '.join(dead)} change(s) no measured probe here" if dead else
                "the parameters' effects are not independent") + " (not identifiable); try another start or fit fewer parameters")
    elif s2 is None:
        note = "as many measured values as parameters: no residual to estimate the noise from; give --sigma"
    else:
        cov = s2 * np.linalg.inv(J.T @ J)
        sd = np.sqrt(np.diag(cov))
        stderr = dict(zip(keys, (float(v) for v in sd)))
        ok = sd > 0  # a perfect fit (zero residual, no --sigma) has zero standard errors and no correlation
        corr = {k: {k2: (float(cov[i, j] / (sd[i] * sd[j])) if ok[i] and ok[j] else None) for j, k2 in enumerate(keys)}
                for i, k in enumerate(keys)}
    # a zero or singular Jacobian (e.g. a start where a max() floor hides the parameter) is no calibration
    converged = bool(res.status > 0) and identifiable
    fitted = dict(zip(keys, (float(v) for v in res.x)))
    at_bound = [k for k, a in zip(keys, res.active_mask) if a != 0]
    report = {
        "mode": "final" if measured.final else "history",
        "solver": solver,
        "measured": measured.path,
        "fitted": fitted,
        "start": dict(zip(keys, (float(v) for v in x0))),
        "bounds": {p.key: [p.lo, p.hi] for p in params},
        "stderr": stderr,
        "correlation": corr,
        "converged": converged,
        "status": int(res.status),
        "message": str(res.message),
        "evaluations": int(res.nfev),
        "n_values": m,
        "dof": dof,
        "sigma_K": (float(sigma_K) if sigma_K is not None else (math.sqrt(s2) if s2 is not None else None)),
        "rms_K": math.sqrt(ssr / m),
        "at_bound": at_bound,
        "note": note,
    }
    if measured.final:
        T0 = initial_K(cfg)
        model = dict(zip((p for p, _ in labels), (float(v) for v in r + target)))
        report["residuals_K"] = dict(zip((p for p, _ in labels), (float(v) for v in r)))
        report["model_K"] = model
        report["measured_K"] = dict(zip((p for p, _ in labels), (float(v) for v in target)))
        report["relative_difference"] = {p: (report["measured_K"][p] - model[p]) / (report["measured_K"][p] - T0)
                                         for p in model}
        report["T_ini_K"] = T0
    else:
        by = {}
        for (p, _), v in zip(labels, r):
            by.setdefault(p, []).append(v)
        report["residuals_K"] = {p: float(np.sqrt(np.mean(np.square(v)))) for p, v in by.items()}
        report["residuals_max_abs_K"] = {p: float(np.max(np.abs(v))) for p, v in by.items()}
    return report


def write_calibrated(cfg, report: dict, path, *, force: bool = False) -> Path:
    """Write the calibrated configuration (every default filled in) as TOML, atomically; only for a converged fit."""
    from ..results import toml_dumps

    if not report.get("converged"):
        raise ConfigError("calibrate: the fit did not converge; no calibrated configuration is written")
    p = Path(path)
    if p.exists() and not force:
        raise ConfigError(f"--out {p}: the file exists; allowed: a new file, or --force to replace it")
    cal = set_parameters(cfg, report["fitted"])
    lines = [f"# calibrated by 'fvthermal calibrate' on {report['measured']} ({report['mode']} values, solver {report['solver']})"]
    for k, v in report["fitted"].items():
        e = report["stderr"].get(k)
        lines.append(f"#   {k} = {v:.6g}" + (f" ± {e:.2g} (1 standard error)" if e is not None else " (standard error undetermined)"))
    lines.append(f"#   RMS residual {report['rms_K']:.3g} K over {report['n_values']} value(s)")
    text = "\n".join(lines) + "\n" + toml_dumps(cal.resolved())
    tmp = p.with_name(p.name + f".tmp{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, p)
    return p


def format_report(report: dict) -> str:
    """The report as text for people (°C for temperatures, K for differences)."""
    out = []
    state = "converged" if report["converged"] else "DID NOT CONVERGE (best point shown; nothing written)"
    out.append(f"calibration on {report['measured']} ({report['mode']} values, {report['n_values']} value(s), "
               f"solver {report['solver']}): {state}")
    out.append(f"  {report['message']} after {report['evaluations']} model evaluations")
    out.append(f"{'parameter':<40} {'start':>10} {'fitted':>12} {'std. error':>11}")
    for k, v in report["fitted"].items():
        e = report["stderr"][k]
        out.append(f"{k:<40} {report['start'][k]:>10.5g} {v:>12.6g} {('—' if e is None else f'{e:.3g}'):>11}"
                   + ("  (at a bound)" if k in report["at_bound"] else ""))
    keys = list(report["fitted"])
    if len(keys) > 1 and report["correlation"][keys[0]][keys[1]] is not None:
        out.append("correlation: " + ", ".join(f"{a} ~ {b}: {report['correlation'][a][b]:+.3f}"
                                               for i, a in enumerate(keys) for b in keys[i + 1:]))
    if report.get("note"):
        out.append(f"note: {report['note']}")
    if report["mode"] == "final":
        out.append(f"{'probe':<8} {'measured [°C]':>14} {'model [°C]':>11} {'residual [K]':>13} {'rel. diff. of rise':>19}")
        for p, r in report["residuals_K"].items():
            out.append(f"{p:<8} {report['measured_K'][p] - 273.15:>14.2f} {report['model_K'][p] - 273.15:>11.2f} {r:>13.2f} "
                       f"{100 * report['relative_difference'][p]:>18.1f}%")
    else:
        out.append(f"{'probe':<8} {'RMS residual [K]':>17} {'max |residual| [K]':>19}")
        for p, r in report["residuals_K"].items():
            out.append(f"{p:<8} {r:>17.3f} {report['residuals_max_abs_K'][p]:>19.3f}")
    return "\n".join(out)
