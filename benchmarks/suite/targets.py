"""The targets: each measured number against its limit."""

from __future__ import annotations

from .settings import TARGETS


def evaluate_targets(report: dict, mode_name: str) -> list:
    out = []
    full = mode_name == "full"
    base = {r["solver"]: r for r in report.get("baseline", [])}
    p = base.get("periodic")
    if p and p.get("speedup_vs_explicit"):
        row = {"target": "default solver >= 300x faster than explicit (full test)", "value": p["speedup_vs_explicit"],
               "limit": TARGETS["default_speedup_min"], "met": p["speedup_vs_explicit"] >= TARGETS["default_speedup_min"],
               "binding": full}
        ev = (report.get("floor") or {}).get("explicit_vs_tuned") or {}
        ex = base.get("explicit") or {}
        if ev.get("numpy_step_us") and ex.get("steps") and p.get("wall_s"):
            # the explicit baseline is compiled (numba) where it can be; the plain numpy step is what the target was set against
            numpy_s = ev["numpy_step_us"] * 1e-6 * ex["steps"]
            row["detail"] = (f"explicit Euler as run ({ev.get('path', 'numpy')}): {ex['wall_s']:.1f} s; with its numpy step "
                             f"({ev['numpy_step_us']:.0f} us x {ex['steps']} steps = {numpy_s:.0f} s) the default is "
                             f"{numpy_s / p['wall_s']:.0f}x faster")
        out.append(row)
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
    out += floor_targets(report, full)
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


def floor_targets(report: dict, full: bool) -> list:
    """Issue 24's targets from the ``floor`` section and the scaling section's same-physics comparison."""
    out = []
    fl = report.get("floor") or {}
    ev = fl.get("explicit_vs_tuned")
    if ev:
        out.append({"target": "explicit Euler, 17 volumes: whole damper step / tuned 17-node numpy loop <= 8", "value": ev["ratio"],
                    "limit": TARGETS["explicit_vs_tuned_max"], "met": ev["ratio"] <= TARGETS["explicit_vs_tuned_max"],
                    "binding": full, "detail": f"{ev['whole_step_us']:.1f} us vs {ev['tuned_loop_us']:.2f} us per step"})
    for sp in [fl.get("same_physics_17")] + list(report.get("same_physics") or []):
        if not sp:
            continue
        mt = sp.get("matched")
        v = mt["wall_ratio_ivp_over_ours"] if mt else None
        lent = (sp.get("matched_by_averages") or {}).get("extrapolated")
        lent_s = (f"; scipy given our averager: {lent['wall_ratio_ivp_over_ours']:.2f} at rtol {lent['rtol']:g}"
                  if lent else "; scipy given our averager: no tolerance tried matched")
        out.append({"target": f"averaged damper network, {sp['n_volumes']} volumes: scipy BDF / ours at matched accuracy >= 2",
                    "value": v, "limit": TARGETS["averaged_ivp_over_ours_min"],
                    "met": v is not None and v >= TARGETS["averaged_ivp_over_ours_min"], "binding": full,
                    "detail": (f"matched at rtol {mt['rtol']:g} ({mt.get('averages', 'held')} averages); excluding the averaging "
                               f"{mt['stepping_ratio_ivp_over_ours']:.2f}{lent_s}"
                               if mt else sp.get("note") or sp.get("skipped", ""))})
    rows = [r for r in fl.get("end_to_end", []) if "total_s" in r]
    big = next((r for r in rows if r["n_rod"] == 100_000), None)
    if big:
        ratio = fl.get("end_to_end_ratio", {}).get("ratio")
        out.append({"target": "fvthermal run --rod 100000 end to end (build, solve, write) <= 10 s", "value": big["total_s"],
                    "limit": TARGETS["e2e_1e5_s_max"], "met": big["total_s"] <= TARGETS["e2e_1e5_s_max"], "binding": full,
                    "detail": f"build {big['build_s']:.2f} s, solve {big['solve_s']:.2f} s, write {big['write_s']:.2f} s "
                              f"({big['folder_MB']:.0f} MB); " + (f"{ratio:.1f}x the 1e4 run" if ratio else "")})
    out += estimate_targets(report, full)
    nb = fl.get("newton_vs_banded")
    if nb:
        out.append({"target": f"one Newton iteration at {nb['n_volumes']} volumes / one tridiagonal solve <= 3",
                    "value": nb["iteration_ratio"], "limit": TARGETS["newton_vs_banded_max"],
                    "met": nb["iteration_ratio"] <= TARGETS["newton_vs_banded_max"], "binding": full and nb["n_volumes"] > 50_000,
                    "detail": f"{nb['path']} solve alone {nb['solve_ratio']:.2f}x; energy rates ({nb.get('rates_path', 'numpy')}) "
                              f"{nb['energy_rate_s'] * 1e3:.2f} ms, "
                              f"balance {nb.get('balance_s', 0) * 1e3:.2f} ms, solve {nb['solve_s'] * 1e3:.2f} ms, "
                              f"tridiagonal (gttrs) {nb['tridiagonal_solve_s'] * 1e3:.2f} ms"
                              + (f"; rates + balance + solve, each at its best, {nb['parts_ratio']:.2f}x; against "
                                 f"scipy's solve_banded ({nb['solve_banded_s'] * 1e3:.2f} ms, factor and solve) "
                                 f"{nb['iteration_vs_solve_banded']:.2f}x" if nb.get("solve_banded_s") else "")
                              + (f"; with the Jacobian and its factorisation ({nb['iterations_per_factorization']:.1f} "
                                 f"iterations each in the run) {nb['with_factorization_ratio']:.1f}x"
                                 if nb.get("with_factorization_ratio") else "")})
    return out


def estimate_targets(report: dict, full: bool) -> list:
    """The size guard's estimate / measured (memory and time) of every solver, from the ``estimate`` section."""
    out = []
    est = report.get("estimate") or {}
    lo, hi = TARGETS["estimate_ratio_range"]
    for solver, r in (est.get("rows") or {}).items():
        if "error" in r:
            out.append({"target": f"size estimate / measured, {solver} within {lo:g}-{hi:g}", "value": None,
                        "limit": f"{lo:g}-{hi:g}", "met": False, "binding": full, "detail": "the run failed: " + r["error"]})
            continue
        for what, key, unit in (("memory", "B", 1e6), ("time", "s", 1.0)):
            v = r[f"{what}_ratio"]
            wall = (f"; against its wall time {r['wall_time_ratio']:.2f} ({r['wall_s']:.3g} s)"
                    if what == "time" and r.get("wall_time_ratio") else "")
            out.append({"target": f"size estimate / measured {what}, {solver} ({r['volumes']} volumes) within {lo:g}-{hi:g}",
                        "value": v, "limit": f"{lo:g}-{hi:g}", "met": lo <= v <= hi, "binding": full,
                        "detail": f"estimated {r[f'estimated_{key}'] / unit:.3g} vs measured {r[f'measured_{key}'] / unit:.3g} "
                                  f"{'MB' if key == 'B' else 's'}, end to end in a fresh process"
                                  + (" (peak RSS)" if key == "B" else " (its CPU time)") + wall})
    return out
