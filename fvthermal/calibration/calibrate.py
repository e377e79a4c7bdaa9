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

Identification: a positive coefficient (lower bound >= 0, start > 0)
is fitted in u = log x (a step is a ratio; J and cov are in u, the standard
error of x is x·σ_u, the delta method). A parameter at a bound, or with a
relative standard error above 50 % (:data:`MAX_RELATIVE_STDERR`), is reported
as not identified (``identified``: parameter -> bool), and then the fit is not
called converged: a constant the data do not determine is no calibration.
Each fitted value is also given as its ratio to the published correlation
value (:data:`PUBLISHED`). A Gaussian prior ``NAME=normal(MU,SIGMA)`` adds
the residual σ_noise·(x − MU)/SIGMA (σ_noise = ``--sigma``, 1 K when not
given): a regularised fit whose standard error is bounded by SIGMA. Further
configurations (``also``) add their residuals with the same parameters.

Parameters are named as in ``--param`` of ``fvthermal sensitivity``: any
continuous numeric configuration key (``heat_transfer.external_C``,
``heat_transfer.scale.internal``, ``geometry.reserve_oil_level_mid_m``...);
default bounds are the key's allowed range.

The parameters and the measured file are read in :mod:`~fvthermal.calibration._fit_inputs`; every name is
imported from here.

>>> [(p.key, p.lo, p.hi) for p in parse_fit("heat_transfer.external_C=0.1:20,heat_transfer.external_m")]
[('heat_transfer.external_C', 0.1, 20.0), ('heat_transfer.external_m', 0.0, 2.0)]
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from ._common import initial_K, parameter_value, probe_run, set_parameters
from ._fit_inputs import (  # noqa: F401 (re-exported: the inputs live there)
    _PRIOR,
    FitParam,
    Measured,
    _number,
    _schema_range,
    _split_top,
    parse_fit,
    read_measured,
    select_probes,
)

__all__ = ["FitParam", "Measured", "parse_fit", "read_measured", "select_probes", "PUBLISHED", "MAX_RELATIVE_STDERR", "calibrate", "write_calibrated", "format_report"]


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


def _targets(measured: Measured):
    names = list(measured.T_K)
    if measured.final:
        return [(p, None) for p in names], np.array([measured.T_K[p][0] for p in names])
    labels, target = [], []
    for p in names:
        ok = np.isfinite(measured.T_K[p])
        for k in np.nonzero(ok)[0]:
            labels.append((p, float(measured.t[k])))
            target.append(measured.T_K[p][k])
    return labels, np.array(target)


def _model_function(cfg, keys, measured: Measured, labels, solver: str):
    names = list(measured.T_K)

    def model_values(x):
        c = set_parameters(cfg, dict(zip(keys, (float(v) for v in x))))
        if measured.final:
            T = probe_run(c, solver)
            return np.array([T[p] for p in names])
        t, hist = probe_run(c, solver, history=True)
        return np.array([np.interp(tk, t, hist[p]) for p, tk in labels])

    return model_values


#: The published value of each correlation constant a fit may name (docs/model.md §7): the laminar flat plate
#: (Nu = 0.664 Re^1/2 Pr^1/3, Incropera eq. 7.30) outside, Colburn (Nu = 0.023 Re^0.8 Pr^1/3) inside; a group's
#: scale multiplies its published correlation, so its published value is 1.
PUBLISHED = {"heat_transfer.external_C": 0.664, "heat_transfer.external_m": 0.5,
             "heat_transfer.internal_C": 0.023, "heat_transfer.internal_m": 0.8,
             **{f"heat_transfer.scale.{g}": 1.0 for g in ("internal", "disc", "external", "free", "gas_gap")}}

#: A parameter whose relative standard error exceeds this is reported as not identified.
MAX_RELATIVE_STDERR = 0.5


def _check_config(cfg, params, measured, solver, x0, label=""):
    where = f" ({label})" if label else ""
    if not measured.final and solver == "periodic-steady":
        raise ConfigError("calibrate: histories need a transient solver; periodic-steady gives final values only")
    duration = float(cfg.get("test.duration_s"))
    if not measured.final and (measured.t[-1] > duration * (1 + 1e-12) or measured.t[0] < 0):
        raise ConfigError(f"--measured {measured.path}: times {measured.t[0]:g}..{measured.t[-1]:g} s are outside the test "
                          f"(0..{duration:g} s, test.duration_s){where}")
    for p, v in zip(params, x0):
        if not p.lo <= v <= p.hi:
            raise ConfigError(f"--fit {p.key}={p.lo:g}:{p.hi:g}: the start value {v:g} (the configuration's{where}) lies "
                              f"outside the bounds; widen them or set the start in the configuration")
        rlo, rhi = _schema_range(p.key)
        for bnd in (p.lo, p.hi):
            if math.isfinite(bnd):
                if not rlo <= bnd <= rhi:  # a scale group is checked only when the model is built: refuse it here
                    raise ConfigError(f"--fit {p.key}: bound {bnd:g} is not an allowed value (allowed {rlo:g}..{rhi:g})")
                try:
                    set_parameters(cfg, {p.key: bnd})
                except ConfigError as exc:
                    raise ConfigError(f"--fit {p.key}: bound {bnd:g} is not an allowed value ({exc})") from None


def calibrate(cfg, params, measured: Measured, *, solver: str | None = None, sigma_K: float | None = None,
              max_evaluations: int | None = None, also=(), log_space: bool = True) -> dict:
    """Fit ``params`` (list of :class:`FitParam`) to ``measured``; the report (see the module docstring).

    ``also``: further ``(label, cfg, measured)`` fitted at the same time with the same parameters (several
    configurations of one damper: with and without clamps, two test waves); their residuals join the first's.
    ``log_space``: fit a parameter whose lower bound is >= 0 and whose start is > 0 (a positive coefficient)
    in log x, so that a step is a ratio and the fit cannot cross zero.

    Returns
    -------
    dict
        ``fitted``, ``start``, ``bounds``, ``stderr`` (None where undetermined), ``relative_stderr``,
        ``identified`` (parameter -> bool: inside its bounds and relative standard error <= 50 %),
        ``ratio_to_published`` (fitted / the published correlation value, None for other keys),
        ``correlation``, ``residuals_K`` (probe -> model − measured [K]; for histories the RMS), ``converged``
        (the optimiser stopped on a tolerance and every parameter is identified), ``status``, ``message``,
        ``evaluations``, ``dof``, ``sigma_K``, ``mode``, ``at_bound``, ``log_space``, ``prior``, and for final
        values ``relative_difference`` ((T_meas − T_model)/(T_meas − T_ini)) and ``model_K``; with ``also``
        ``configurations`` (label -> the same per-configuration entries).
    """
    from scipy.optimize import least_squares

    solver_arg = solver
    solver = solver or ("periodic-steady" if measured.final else "periodic")
    if sigma_K is not None and not (math.isfinite(sigma_K) and sigma_K > 0):
        raise ConfigError(f"--sigma = {sigma_K!r} K: allowed a finite number > 0")
    x0 = np.array([parameter_value(cfg, p.key, "--fit") for p in params])
    params = [_inside(cfg, p) for p in params]
    sets = [("", cfg, measured)] + [(lab, c, m) for lab, c, m in also]
    runs = []
    for lab, c, m in sets:
        slv = solver_arg or ("periodic-steady" if m.final else "periodic")
        _check_config(c, params, m, slv, x0 if lab == "" else np.array([parameter_value(c, p.key, "--fit") for p in params]), lab)
        labels, target = _targets(m)
        runs.append((lab, c, m, slv, labels, target, _model_function(c, [p.key for p in params], m, labels, slv)))
    keys = [p.key for p in params]
    n = len(params)
    target = np.concatenate([r[5] for r in runs])
    m_data = len(target)
    priors = [(i, p.prior) for i, p in enumerate(params) if p.prior is not None]
    if m_data + len(priors) < n or m_data == 0:
        raise ConfigError(f"calibrate: {m_data} measured value(s) for {n} parameter(s); allowed: at least as many values "
                          f"as parameters (or a prior on each parameter beyond them)")
    lo = np.array([p.lo for p in params])
    hi = np.array([p.hi for p in params])
    use_log = np.array([bool(log_space and p.lo >= 0 and v > 0) for p, v in zip(params, x0)])
    # the log-space bounds: a lower bound of 0 becomes 1e-6 of the start (a coefficient a millionth of its start)
    lo_eff = np.where(use_log & (lo <= 0), x0 * 1e-6, lo)

    def to_x(u):
        return np.where(use_log, np.exp(np.where(use_log, u, 0.0)), u)

    def to_u(x):
        return np.where(use_log, np.log(np.where(use_log, x, 1.0)), x)

    ulo, uhi = to_u(lo_eff), np.where(use_log & ~np.isfinite(hi), np.inf, to_u(np.where(np.isfinite(hi), hi, 1.0)))
    uhi = np.where(np.isfinite(hi), uhi, np.inf)
    ulo = np.where(np.isfinite(lo_eff), ulo, -np.inf)
    s_noise = sigma_K if sigma_K is not None else 1.0  # the prior's weight: in units of the noise (1 K when not given)
    best = {"cost": math.inf, "x": None}

    def fun(u):
        x = to_x(np.asarray(u, float))
        try:
            r = np.concatenate([mv(x) - tg for *_, tg, mv in runs])
        except ConfigError as exc:
            at = ", ".join(f"{k} = {float(v):.6g}" for k, v in zip(keys, x))
            so_far = ("" if best["x"] is None else "; best point so far: " + ", ".join(
                f"{k} = {float(v):.6g}" for k, v in zip(keys, best["x"])) + f" (RMS {math.sqrt(best['cost'] / m_data):.3g} K)")
            raise ConfigError(f"calibrate: the fit tried {at}, where the model is refused ({exc}); narrow the --fit "
                              f"bounds{so_far}") from None
        c = float(r @ r)
        if c < best["cost"]:
            best["cost"], best["x"] = c, np.array(x, float)
        if priors:
            r = np.concatenate([r, [s_noise * (x[i] - mu) / sg for i, (mu, sg) in priors]])
        return r

    u0 = to_u(x0)
    span = np.where(np.isfinite(uhi - ulo), uhi - ulo, np.abs(u0) + 1.0)
    u0 = np.clip(u0, ulo + 1e-9 * span, uhi - 1e-9 * span)
    scale = np.where(use_log, 1.0, np.where(np.abs(x0) > 0, np.abs(x0), 1.0))
    res = least_squares(fun, u0, bounds=(ulo, uhi), x_scale=scale, diff_step=1e-4, method="trf",
                        max_nfev=max_evaluations or 60 * n, xtol=1e-10, ftol=1e-10, gtol=1e-10)
    rr = np.asarray(res.fun, float)
    r = rr[:m_data]
    J = np.asarray(res.jac, float)
    dof = m_data + len(priors) - n
    ssr = float(r @ r)
    x = to_x(res.x)
    stderr = {k: None for k in keys}
    corr = {k: {k2: None for k2 in keys} for k in keys}
    note = None
    s2 = sigma_K**2 if sigma_K is not None else (float(rr @ rr) / dof if dof > 0 else None)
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
        sd_u = np.sqrt(np.diag(cov))
        sd = np.where(use_log, x * sd_u, sd_u)  # the delta method: d x = x d(log x)
        stderr = dict(zip(keys, (float(v) for v in sd)))
        ok = sd_u > 0  # a perfect fit (zero residual, no --sigma) has zero standard errors and no correlation
        corr = {k: {k2: (float(cov[i, j] / (sd_u[i] * sd_u[j])) if ok[i] and ok[j] else None) for j, k2 in enumerate(keys)}
                for i, k in enumerate(keys)}
    # at a bound: the optimiser's active set, or within 1e-6 of the span of a bound (the trust region stops short)
    near = [(abs(res.x[i] - ulo[i]) <= 1e-6 * span[i]) or (abs(uhi[i] - res.x[i]) <= 1e-6 * span[i]) for i in range(n)]
    at_bound = [k for i, (k, a) in enumerate(zip(keys, res.active_mask)) if a != 0 or near[i]]
    rel_se = {k: (None if stderr[k] is None or x[i] == 0 else float(stderr[k] / abs(x[i]))) for i, k in enumerate(keys)}
    identified = {k: bool(k not in at_bound and rel_se[k] is not None and rel_se[k] <= MAX_RELATIVE_STDERR
                          and identifiable) for k in keys}
    not_id = [k for k in keys if not identified[k]]
    if not_id and note is None:
        why = [f"{k} ({'at a bound' if k in at_bound else f'relative standard error {100 * rel_se[k]:.0f} %' if rel_se[k] is not None else 'no standard error'})"
               for k in not_id]
        note = ("not identified: " + ", ".join(why) + f" (allowed: inside the bounds and a relative standard error "
                f"<= {100 * MAX_RELATIVE_STDERR:.0f} %); fix it, give it a prior (NAME=normal(MU,SIGMA)) or fit fewer parameters")
    # a zero or singular Jacobian, a parameter at a bound or one the data do not determine: no calibration
    converged = bool(res.status > 0) and identifiable and not not_id
    fitted = dict(zip(keys, (float(v) for v in x)))
    report = {
        "mode": "final" if measured.final else "history",
        "solver": solver,
        "measured": measured.path,
        "fitted": fitted,
        "start": dict(zip(keys, (float(v) for v in x0))),
        "bounds": {p.key: [p.lo, p.hi] for p in params},
        "stderr": stderr,
        "relative_stderr": rel_se,
        "identified": identified,
        "ratio_to_published": {k: (fitted[k] / PUBLISHED[k] if k in PUBLISHED else None) for k in keys},
        "stderr_ratio_to_published": {k: (stderr[k] / PUBLISHED[k] if k in PUBLISHED and stderr[k] is not None else None)
                                      for k in keys},
        "log_space": {k: bool(v) for k, v in zip(keys, use_log)},
        "prior": {p.key: (None if p.prior is None else {"mu": p.prior[0], "sigma": p.prior[1]}) for p in params},
        "correlation": corr,
        "converged": converged,
        "status": int(res.status),
        "message": str(res.message),
        "evaluations": int(res.nfev),
        "n_values": m_data,
        "dof": dof,
        "sigma_K": (float(sigma_K) if sigma_K is not None else (math.sqrt(s2) if s2 is not None else None)),
        "rms_K": math.sqrt(ssr / m_data),
        "at_bound": at_bound,
        "note": note,
    }
    parts, k0 = [], 0
    for lab, c, m, slv, labels, tg, _ in runs:
        parts.append((lab, c, m, labels, tg, r[k0:k0 + len(tg)]))
        k0 += len(tg)
    report.update(_per_configuration(*parts[0]))
    if len(parts) > 1:
        report["configurations"] = {(pt[0] or "main"): _per_configuration(*pt) for pt in parts}
    return report


def _per_configuration(label, cfg, measured, labels, target, r) -> dict:
    out = {}
    if measured.final:
        T0 = initial_K(cfg)
        model = dict(zip((p for p, _ in labels), (float(v) for v in r + target)))
        out["residuals_K"] = dict(zip((p for p, _ in labels), (float(v) for v in r)))
        out["model_K"] = model
        out["measured_K"] = dict(zip((p for p, _ in labels), (float(v) for v in target)))
        out["relative_difference"] = {p: (out["measured_K"][p] - model[p]) / (out["measured_K"][p] - T0) for p in model}
        out["T_ini_K"] = T0
    else:
        by = {}
        for (p, _), v in zip(labels, r):
            by.setdefault(p, []).append(v)
        out["residuals_K"] = {p: float(np.sqrt(np.mean(np.square(v)))) for p, v in by.items()}
        out["residuals_max_abs_K"] = {p: float(np.max(np.abs(v))) for p, v in by.items()}
    out["mode"] = "final" if measured.final else "history"
    out["measured"] = measured.path
    return out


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
        ratio = (report.get("ratio_to_published") or {}).get(k)
        lines.append(f"#   {k} = {v:.6g}" + (f" ± {e:.2g} (1 standard error)" if e is not None else " (standard error undetermined)")
                     + (f", {ratio:.4g} x the published value" if ratio is not None else ""))
    lines.append(f"#   RMS residual {report['rms_K']:.3g} K over {report['n_values']} value(s)")
    text = "\n".join(lines) + "\n" + toml_dumps(cal.resolved())
    tmp = p.with_name(p.name + f".tmp{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, p)
    return p


def _probe_lines(rep: dict) -> list:
    out = []
    if rep["mode"] == "final":
        out.append(f"{'probe':<8} {'measured [°C]':>14} {'model [°C]':>11} {'residual [K]':>13} {'rel. diff. of rise':>19}")
        for p, r in rep["residuals_K"].items():
            out.append(f"{p:<8} {rep['measured_K'][p] - 273.15:>14.2f} {rep['model_K'][p] - 273.15:>11.2f} {r:>13.2f} "
                       f"{100 * rep['relative_difference'][p]:>18.1f}%")
    else:
        out.append(f"{'probe':<8} {'RMS residual [K]':>17} {'max |residual| [K]':>19}")
        for p, r in rep["residuals_K"].items():
            out.append(f"{p:<8} {r:>17.3f} {rep['residuals_max_abs_K'][p]:>19.3f}")
    return out


def format_report(report: dict) -> str:
    """The report as text for people (°C for temperatures, K for differences)."""
    out = []
    state = "converged" if report["converged"] else "DID NOT CONVERGE (best point shown; nothing written)"
    out.append(f"calibration on {report['measured']} ({report['mode']} values, {report['n_values']} value(s), "
               f"solver {report['solver']}): {state}")
    out.append(f"  {report['message']} after {report['evaluations']} model evaluations")
    out.append(f"{'parameter':<40} {'start':>10} {'fitted':>12} {'std. error':>11} {'rel.':>6} {'/ published':>12}  identified")
    ident = report.get("identified", {})
    for k, v in report["fitted"].items():
        e = report["stderr"][k]
        rel = report.get("relative_stderr", {}).get(k)
        ratio = report.get("ratio_to_published", {}).get(k)
        prior = (report.get("prior") or {}).get(k)
        out.append(f"{k:<40} {report['start'][k]:>10.5g} {v:>12.6g} {('—' if e is None else f'{e:.3g}'):>11} "
                   f"{('—' if rel is None else f'{100 * rel:.0f}%'):>6} {('—' if ratio is None else f'{ratio:.4g}'):>12}  "
                   f"{'yes' if ident.get(k) else 'NO'}"
                   + ("  (at a bound)" if k in report["at_bound"] else "")
                   + (f"  prior normal({prior['mu']:g}, {prior['sigma']:g})" if prior else ""))
    keys = list(report["fitted"])
    if len(keys) > 1 and any(report["correlation"][a][b] is not None for a in keys for b in keys):
        w = max(len(k) for k in keys)
        out.append("correlation matrix:")
        out.append(" " * (w + 4) + " ".join(f"{'p' + str(j + 1):>7}" for j in range(len(keys))))
        for i, a in enumerate(keys):
            cells = " ".join(("      —" if report["correlation"][a][b] is None else f"{report['correlation'][a][b]:+7.3f}")
                             for b in keys)
            out.append(f"p{i + 1} {a:<{w}} {cells}")
    if report.get("discretisation"):
        d = report["discretisation"]
        out.append(f"discretisation: {d['text']}")
    if report.get("note"):
        out.append(f"note: {report['note']}")
    if "configurations" in report:
        for lab, rep in report["configurations"].items():
            out.append(f"-- configuration {lab} ({rep['measured']}):")
            out.extend(_probe_lines(rep))
    else:
        out.extend(_probe_lines(report))
    return "\n".join(out)
