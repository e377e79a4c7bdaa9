"""Section 2, scaling: the rod refined to 1e5 volumes, same physics against solve_ivp, the tridiagonal yardstick."""

from __future__ import annotations

import contextlib
import gc
import time

import numpy as np

from fvthermal import periodic as per, solvers as sv
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.damper.run import periodic_options, run_model

from .common import BudgetExceeded, _counting_bdf, _duration, _grid, _log, _peak_rss_MB, _solve_ivp_damper, compare, solver_defaults, time_budget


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


def averaged_ivp(system, period, span, T0, t_eval, *, rtol, atol, samples=2048, reaverage_dT=1.0, extrapolate=None,
                 coarse_samples=None):
    """solve_ivp BDF on the period-averaged network, with the same averaging as the periodic solver.

    dT/dt = R(T) / (Mbar c(T)), R the energy rate of the period-averaged coefficients (refreshed when T has
    moved by ``reaverage_dT``; with ``extrapolate``, extrapolated between averagings along their secant and
    re-averaged on its error estimate, and with ``coarse_samples`` made mostly by the coarse rule corrected by the
    full one, as the periodic solver does by default: :class:`fvthermal.periodic._Averager`),
    Mbar the period-mean masses; analytic sparse Jacobian from the templates. The wall time counts the same setup
    as the periodic solver's (the sample grid, the mean masses, the first averaging).
    """
    import scipy.sparse as sps
    from scipy.integrate import solve_ivp

    cls, count = _counting_bdf()
    wall0 = time.perf_counter()
    ts = per.period_samples(period, samples)
    T0v = np.broadcast_to(np.asarray(T0, float), (system.n,)).copy()
    # the same setup as the periodic solver's: one averaging gives the first averages and the flows of the mean masses
    coarse = per.coarse_rule(len(ts), coarse_samples) if extrapolate is not None else None
    first = system.coefficients_mean(ts, T0v, want_mdot=True, subset=coarse)
    first, first_coarse = first if coarse is not None else (first, None)
    Mbar = per.mean_masses(system, ts, period, T0v, mdot_samples=first.samples["mdot"])
    avg = per._Averager(system, ts, reaverage_dT, period, Mbar, ripple=False, extrapolate=extrapolate, coarse=coarse)
    avg.seed(T0v, first, first_coarse)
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
            "jacobian_evaluations": int(res.njev), "lu_decompositions": int(res.nlu), "averagings": avg.evaluations,
            "full_averagings": avg.full_evaluations if coarse is not None else avg.evaluations}


#: the tight reference of the same-physics comparison: the averaged network re-averaged whenever a temperature has
#: moved by this much [K] (held averages; their error is about 0.035 x this on the reference damper, measured
#: against 0.02 K and 0.05 K), integrated by solve_ivp BDF at rtol 1e-8 (at 1e-10 the steps resolve every jump of
#: the held averages: 53 000 steps and 240 s at 17 volumes, against 200 steps and 1 s)
REFERENCE_REAVERAGE_DT = 0.01
REFERENCE_RTOL = 1e-8
#: each matched run and ours are timed this many times, alternating; the ratio is of the best walls
SAME_PHYSICS_REPEATS = 3


def same_physics(model, system, span, rtols, budget):
    """Our periodic solver vs solve_ivp BDF on the same averaged network, at matched accuracy.

    * the network: the period means of the damper's coefficients at the configuration's samples per period;
      their dependence on the temperatures is the averaged network's own, so the reference re-averages it
      whenever a temperature has moved by :data:`REFERENCE_REAVERAGE_DT` (the converged averaged network);
    * the error: the max over all volumes and output times of ``|T - T_ref|`` [K];
    * scipy's BDF runs with two coefficient policies, each at decreasing rtol until it reaches our error: the
      held averages of the configuration's ``reaverage_dT_K`` (its own ``averaged_ivp``: the averaged network as
      the configuration defines it, the comparator issue 24 names, so ``matched`` and the target are this one) and
      the periodic solver's own averager (extrapolated along the secant, re-averaged on its error estimate: part of
      our solver's method, lent to scipy; reported in ``matched_by_averages`` for information, the ratio scipy
      would reach with our averaging);
    * both wall times count the same setup (sample grid, mean masses, first averaging) and run after this
      process has warmed the model's caches of time-only quantities: our solver runs twice, the first run unused;
      the matched runs and ours are then timed again, alternating, and the ratio is of the best of
      :data:`SAME_PHYSICS_REPEATS` walls each.
    """
    P = float(model.excitation.period)
    T0 = model.T_initial
    out = {"n_volumes": system.n, "span_s": span, "ours": {}, "solve_ivp": [], "matched": None,
           "error_metric": f"max over the output times and all volumes of |T - T_ref| [K], T_ref: solve_ivp BDF rtol {REFERENCE_RTOL:g} "
                           f"on the same averaged network re-averaged every {REFERENCE_REAVERAGE_DT:g} K (converged)"}
    try:
        with time_budget(budget, f"same-physics comparison at {system.n} volumes"):
            _log(f"same physics, {system.n} volumes: our periodic solver (warm caches)")
            dflt = solver_defaults(model)
            # the same averaged network from the same T0 for both: our default step control, without the mean start
            kw = dict(periodic_options(model.config, P), mean_start=False)
            t_eval = _grid(0.0, span, float(model.config.get("solver.output_interval_s")))
            per.solve_periodic_averaged(system, P, (0.0, span), T0, t_eval, save_heat_rates=False, **kw)  # warm
            avg_timer = _TimedMean(system)
            with avg_timer:
                psol = per.solve_periodic_averaged(system, P, (0.0, span), T0, t_eval, save_heat_rates=False, **kw)
            _log(f"same physics, {system.n} volumes: tight solve_ivp reference of the averaged network (rtol {REFERENCE_RTOL:g})")
            out["settings"] = dflt
            tight = averaged_ivp(system, P, (0.0, span), T0, t_eval, rtol=REFERENCE_RTOL, atol=1e-8, samples=dflt["samples"],
                                 reaverage_dT=REFERENCE_REAVERAGE_DT)

            def err(T):
                return float(np.max(np.abs(np.asarray(T) - tight["T"])))

            def probe_err(T):
                return compare(model, t_eval, np.asarray(T), tight["T"])["max_dev_K"]

            e_ours = err(psol.T)
            st = psol.stats
            out["tight_reference"] = {k: tight[k] for k in ("wall_s", "steps", "rhs_evaluations", "averagings")}
            out["ours"] = {"solver": "periodic (BDF2, Newton from the quadratic predictor, one rate evaluation a step; dense LU "
                                     "below 65 volumes, bordered below 2000; secant-extrapolated averages, mostly by the "
                                     "coarse rule corrected by the full one)",
                           "remainder_evaluations": int(st.extra.get("remainder_evaluations", 0)),
                           "wall_s": float(st.wall_s),
                           "steps": int(st.steps), "rhs_evaluations": int(st.rhs_evaluations),
                           "lu_decompositions": int(st.factorizations), "averagings": int(st.extra.get("averagings", 0)),
                           "full_averagings": int(st.extra.get("full_averagings", st.extra.get("averagings", 0))),
                           "averaging_s": avg_timer.s, "stepping_s": float(st.wall_s) - avg_timer.s, "max_err_K": e_ours,
                           "max_probe_err_K": probe_err(psol.T)}
            policies = {"held": dict(samples=dflt["samples"], reaverage_dT=dflt["reaverage_dT"]),
                        "extrapolated": dict(samples=dflt["samples"], reaverage_dT=dflt["reaverage_dT"],
                                             extrapolate=per.EXTRAPOLATE_TOL, coarse_samples=kw.get("coarse_samples", per.COARSE_SAMPLES))}
            matched = []
            for name, pol in policies.items():
                for rtol in rtols:
                    _log(f"same physics, {system.n} volumes: solve_ivp BDF on the averaged network ({name} averages), rtol {rtol:g}")
                    sys_t = _TimedMean(system)
                    with sys_t:
                        r = averaged_ivp(system, P, (0.0, span), T0, t_eval, rtol=rtol, atol=1e-6, **pol)
                    e = err(r["T"])
                    row = {"averages": name, "rtol": rtol, "atol": 1e-6,
                           **{k: r[k] for k in ("wall_s", "steps", "rhs_evaluations", "jacobian_evaluations",
                                                "lu_decompositions", "averagings", "full_averagings")},
                           "averaging_s": sys_t.s, "stepping_s": r["wall_s"] - sys_t.s, "max_err_K": e,
                           "max_probe_err_K": probe_err(r["T"])}
                    out["solve_ivp"].append(row)
                    if e <= e_ours:
                        matched.append(dict(row, wall_ratio_ivp_over_ours=r["wall_s"] / float(st.wall_s),
                                            stepping_ratio_ivp_over_ours=(r["wall_s"] - sys_t.s) / max(1e-12, float(st.wall_s) - avg_timer.s)))
                        break
            if matched:
                # the walls of the matched runs and of ours again, alternating, best of REPEATS each (a shared machine)
                walls = {"ours": [float(st.wall_s)]}
                for mt in matched:
                    walls[mt["averages"]] = [mt["wall_s"]]
                for _ in range(SAME_PHYSICS_REPEATS - 1):
                    walls["ours"].append(float(per.solve_periodic_averaged(system, P, (0.0, span), T0, t_eval,
                                                                           save_heat_rates=False, **kw).stats.wall_s))
                    for mt in matched:
                        walls[mt["averages"]].append(averaged_ivp(system, P, (0.0, span), T0, t_eval, rtol=mt["rtol"], atol=1e-6,
                                                                  **policies[mt["averages"]])["wall_s"])
                best = {k: min(v) for k, v in walls.items()}
                for mt in matched:
                    mt["best_wall_s"] = best[mt["averages"]]
                    mt["wall_ratio_ivp_over_ours"] = best[mt["averages"]] / best["ours"]
                out["ours"]["best_wall_s"] = best["ours"]
                out["walls_s"] = walls
                out["matched_by_averages"] = {mt["averages"]: mt for mt in matched}
                out["matched"] = out["matched_by_averages"].get("held")
                if out["matched"] is None:
                    out["note"] = "scipy with the held averages reached our accuracy at no tolerance tried"
            else:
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
