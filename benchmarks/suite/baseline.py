"""Section 1, baseline: the 17-volume reference damper's full test with every solver."""

from __future__ import annotations

import gc

import numpy as np

from fvthermal import periodic as per, solvers as sv
from fvthermal.damper.run import periodic_options, run_model

from .common import BudgetExceeded, _duration, _grid, _log, _model, _row, _rows_at, _solve_ivp_damper, compare, solver_defaults, time_budget, window_means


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
