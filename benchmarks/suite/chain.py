"""Section 4, a rod chain built as an engine network (scipy, PyRC) and the explicit engine share."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from fvthermal import solvers as sv

from .common import BudgetExceeded, time_budget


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

    here = Path(__file__).resolve().parents[1]  # benchmarks/, where pyrc_chain.py is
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


#: the engine share's runs are repeated this many times, alternating, and the best of each is kept
ENGINE_REPEATS = 3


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
    sig_us = np.inf
    res = {"kernel": np.inf, "reference": np.inf}
    for _ in range(ENGINE_REPEATS):  # alternated, the best of each: one measurement doubles when the machine is busy
        t0 = time.perf_counter()
        for _ in range(nsteps):
            f(0.1, None)
        sig_us = min(sig_us, (time.perf_counter() - t0) / nsteps * 1e6)
        for path in ("kernel", "reference"):
            r = sv.solve_explicit(s, (0.0, span), 300.0, 0.01, np.linspace(0.0, span, 11), save_heat_rates=False, _path=path)
            res[path] = min(res[path], r.stats.wall_s / nsteps * 1e6)
    report["explicit_engine"] = {"n_volumes": s.n, "n_paths": s.n_exchange, "steps": nsteps, "us_per_step": res["kernel"],
                                 "us_per_step_reference_loop": res["reference"], "signal_us_per_call": sig_us,
                                 "engine_us_per_step": res["kernel"] - sig_us,
                                 "repeats": ENGINE_REPEATS,
                                 "note": "stability checked at every step; the damper's own signal function comes on top; "
                                         "best of the repeats, alternating"}
