"""The text table of a benchmark document, and its JSON form."""

from __future__ import annotations

import math

import numpy as np


# ---------------------------------------------------------------------------- output
def _f(x, fmt="{:.3g}", none="-"):
    if x is None:
        return none
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return fmt.format(x)


def render(doc: dict) -> str:
    L = []
    m = doc.get("machine", {})
    L.append(f"fvthermal benchmarks ({doc.get('mode')}), {m.get('date_utc')}")
    L.append(f"machine: {m.get('cpu')} | {m.get('cpu_count')} CPUs (affinity {m.get('cpu_affinity')}) | {m.get('platform')}")
    L.append(f"python {m.get('python')}, numpy {m.get('numpy')}, scipy {m.get('scipy')} | load {m.get('loadavg_start')} -> "
             f"{m.get('loadavg_end')} | git {str(m.get('git_commit', '?'))[:10]}"
             + (f" + {len(m['git_modified_files'])} modified files" if m.get("git_modified_files") else ""))
    bi = doc.get("baseline_info")
    if bi:
        L.append("")
        ref = doc.get("reference", {})
        L.append(f"1. baseline: reference damper, {bi['volumes']} volumes, {bi['duration_s']:g} s test, period {bi['period_s']:g} s")
        L.append(f"  max_dev_K / end_dev_K: largest probe deviation from the reference ({ref.get('solver')}, dt = {ref.get('dt_s')} s, "
                 f"as period means) over the output times {_f(bi.get('compared_from_s'), '{:g}')}..{bi['duration_s']:g} s "
                 f"every {bi['output_interval_s']:g} s / at the end")
        hdr = f"  {'solver':<28}{'wall_s':>10}{'steps':>10}{'speedup':>10}{'max_dev_K':>11}{'end_dev_K':>11}  notes"
        L.append(hdr)
        for r in doc.get("baseline", []):
            notes = []
            if r.get("baseline"):
                notes.append("baseline of the speed-ups")
            if r.get("default"):
                notes.append("the default solver")
            if r.get("solver") == "periodic-fine":
                notes.append("diagnostic: max_dT = reaverage_dT = 0.1 K")
            if r.get("solver") == "periodic-ripple":
                notes.append("diagnostic: ripple correction on")
            if r.get("solver") == "periodic-error-control":
                notes.append("diagnostic: error_tol_K 0.02 K, reaverage_dT 0.25 K, mean start (proposed defaults)")
            if r.get("solver") == "periodic-fine-mean-start":
                notes.append("diagnostic: as periodic-fine, started from the period mean")
            if r.get("extrapolated"):
                notes.append(f"extrapolated from {r['span_s']:g} s (deviations over that span only)")
            if r.get("solver") == "periodic-steady":
                notes.append("final values only; steps = Newton iterations")
            if r.get("skipped"):
                notes.append("SKIPPED: " + r["skipped"])
            L.append(f"  {r['solver']:<28}{_f(r.get('wall_s'), '{:.3f}'):>10}{_f(r.get('steps'), '{:d}'):>10}"
                     f"{_f(r.get('speedup_vs_explicit'), '{:.1f}'):>10}{_f(r.get('max_dev_K'), '{:.4f}'):>11}"
                     f"{_f(r.get('max_dev_end_K'), '{:.4f}'):>11}  {'; '.join(notes)}")
        sw = doc.get("baseline_samples")
        if sw:
            L.append("  periodic with K samples per period: " + ", ".join(
                f"K = {r['samples']}{' (default)' if r.get('default') else ''}: {r['max_dev_K']:.4f} K / {r['max_dev_end_K']:.4f} K"
                f" in {r['wall_s']:.2f} s" for r in sw))
        parts = [f"reference: {ref.get('solver')} dt = {ref.get('dt_s')} s, {_f(ref.get('wall_s'), '{:.0f}')} s of wall"]
        ee = ref.get("error_estimate")
        if ee:
            parts.append(f"its own error (Richardson against dt = 0.01 s) <= {ee['max_probe_K']:.4f} K")
        ic = ref.get("independent_check")
        if ic:
            parts.append(f"explicit dt = {ic['dt_s']} s differs from it by <= {ic['max_probe_diff_K']:.4f} K over {ic['span_s']:g} s")
        lc = ref.get("last_change_K")
        if lc:
            parts.append(f"probes still moved {lc['max_probe_K']:.3f} K in the last {lc['over_s']:g} s")
        L.append("  " + "; ".join(parts))
    rows = doc.get("scaling")
    if rows:
        si = doc.get("scaling_info", {})
        L.append("")
        L.append(f"2. scaling: rod refined, {si.get('span_s', 0):g} s test")
        L.append(f"  {'n_volumes':>10}  {'solver':<15}{'wall_s':>10}{'build_s':>9}{'steps':>8}{'ns/vol/step':>13}{'averagings':>11}  notes")
        for r in rows:
            notes = []
            if r.get("extrapolated"):
                notes.append(f"extrapolated from {r['span_s']:g} s")
            if r.get("skipped"):
                notes.append("SKIPPED: " + r["skipped"][:150] + ("..." if len(r["skipped"]) > 150 else ""))
            if r.get("solver", "").startswith("periodic") and r.get("averaging_s") is not None and r.get("wall_s"):
                notes.append(f"{r.get('samples')} samples; averaging {100 * r['averaging_s'] / r['wall_s']:.0f}% of wall; "
                             f"process peak RSS {r.get('peak_rss_MB')} MB")
            L.append(f"  {_f(r.get('n_volumes'), '{:d}'):>10}  {r['solver']:<15}{_f(r.get('wall_s'), '{:.3f}'):>10}"
                     f"{_f(r.get('build_s'), '{:.3f}'):>9}{_f(r.get('steps'), '{:d}'):>8}{_f(r.get('ns_per_volume_step'), '{:.0f}'):>13}"
                     f"{_f(r.get('averagings'), '{:d}'):>11}  {'; '.join(notes)}")
        for key in ("growth", "growth_alt"):
            g = doc.get(key) or {}
            if "exponent" in g:
                L.append(f"  growth exponent of wall time ({g.get('series', 'periodic')}), volumes {min(g['n_volumes'])}..{max(g['n_volumes'])}: "
                         f"{g['exponent']:.3f}" + (f" (last decade {g['exponent_last_decade']:.3f})" if "exponent_last_decade" in g else ""))
        tri = doc.get("tridiagonal")
        if tri:
            L.append(f"  tridiagonal, n = {tri['n']}: solve_banded {tri['solve_banded_ns_per_unknown']:.1f} ns/unknown"
                     + (f", numpy Thomas loop {tri['thomas_ns_per_unknown']:.0f} ns/unknown" if "thomas_ns_per_unknown" in tri else ""))
        cb = doc.get("cost_breakdown")
        if cb:
            L.append(f"  one of each at {cb['n_volumes']} volumes: averaging ({cb.get('samples')} samples) {cb['averaging_s']:.3f} s, "
                     f"energy rate {cb['energy_rate_s'] * 1e3:.2f} ms, Jacobian {cb['jacobian_s'] * 1e3:.2f} ms, "
                     f"sparse LU factor {cb['splu_factor_s'] * 1e3:.2f} ms, solve {cb['splu_solve_s'] * 1e3:.2f} ms")
        for sp in doc.get("same_physics", []):
            L.append(f"  same physics (averaged network, {sp['n_volumes']} volumes, {sp['span_s']:g} s):")
            if sp.get("skipped"):
                L.append(f"    SKIPPED: {sp['skipped']}")
                continue
            o = sp["ours"]
            L.append(f"    ours      : wall {o['wall_s']:.3f} s (averaging {o['averaging_s']:.3f} s), {o['steps']} steps, "
                     f"{o['rhs_evaluations']} rhs, {o['lu_decompositions']} LU, {o['averagings']} averagings "
                     f"({o.get('full_averagings', o['averagings'])} full), err {o['max_err_K']:.2e} K")
            for r in sp["solve_ivp"]:
                L.append(f"    solve_ivp ({r.get('averages', 'held')} averages) rtol {r['rtol']:.0e}: wall {r['wall_s']:.3f} s (averaging {r['averaging_s']:.3f} s), "
                         f"{r['steps']} steps, {r['rhs_evaluations']} rhs, {r['lu_decompositions']} LU, "
                         f"{r['averagings']} averagings, err {r['max_err_K']:.2e} K")
            by = sp.get("matched_by_averages") or ({sp["matched"].get("averages", "held"): sp["matched"]} if sp.get("matched") else {})
            for pol, mt in by.items():
                L.append(f"    matched at rtol {mt['rtol']:.0e} ({pol} averages{'' if pol == 'held' else ', for information'}): "
                         f"solve_ivp / ours = {mt['wall_ratio_ivp_over_ours']:.2f} (wall), "
                         f"{mt['stepping_ratio_ivp_over_ours']:.2f} (excluding the averaging)")
            if not sp.get("matched"):
                L.append(f"    {sp.get('note', '')}")
    fl = doc.get("floor")
    if fl:
        L.append("")
        L.append("floor (issue 24), ratios in this process:")
        ev = fl.get("explicit_vs_tuned") or {}
        if ev:
            L.append(f"  explicit Euler, {ev['n_volumes']} volumes: whole step {ev['whole_step_us']:.1f} us, tuned numpy loop "
                     f"{ev['tuned_loop_us']:.2f} us: {ev['ratio']:.1f}x")
        sp = fl.get("same_physics_17") or {}
        if sp.get("ours"):
            mt = sp.get("matched")
            L.append(f"  same physics, averaged {sp['n_volumes']}-volume network: ours {sp['ours']['wall_s']:.3f} s, err "
                     f"{sp['ours']['max_err_K']:.2e} K; " + (f"solve_ivp / ours = {mt['wall_ratio_ivp_over_ours']:.2f} at rtol "
                                                            f"{mt['rtol']:.0e} (held averages)" if mt else sp.get("note", ""))
                     + "".join(f"; {m['wall_ratio_ivp_over_ours']:.2f} with {p} averages" for p, m in
                               (sp.get("matched_by_averages") or {}).items() if p != "held"))
        for r in fl.get("end_to_end", []):
            if "total_s" in r:
                L.append(f"  end to end --rod {r['n_rod']}: {r['total_s']:.2f} s (build {r['build_s']:.2f}, solve {r['solve_s']:.2f}, "
                         f"write {r['write_s']:.2f} s, {r['folder_MB']:.1f} MB, history {r['history']})")
            else:
                L.append(f"  end to end --rod {r['n_rod']}: SKIPPED: {r.get('skipped')}")
        nb = fl.get("newton_vs_banded")
        if nb:
            L.append(f"  Newton iteration at {nb['n_volumes']} volumes ({nb['path']}, border {nb['border_volumes']}): "
                     f"{nb['iteration_ratio']:.2f}x a tridiagonal solve (the solve alone {nb['solve_ratio']:.2f}x)")
    rs = doc.get("resolved_signal")
    if rs:
        L.append("")
        L.append(f"recorded signal (17 volumes, {rs['span_s']:g} s of a 1-ms signal, window {rs['window_s']:g} s):")
        if rs.get("skipped"):
            L.append(f"  SKIPPED: {rs['skipped']}")
        for r in rs.get("rows", []):
            L.append(f"  {r['solver']:<20} wall {r['wall_s']:.3f} s, {r['steps']} steps, {r['realtime_factor']:.0f}x real time, "
                     f"max probe dev {r['max_dev_K']:.3f} K")
        if rs.get("error_estimate"):
            e = rs["error_estimate"]
            L.append(f"  windowed error estimate at t = {e['t_s']:g} s: max {e['max_abs_K']:.3f} K ({e['max_volume']})")
    pc = doc.get("pyrc_chain")
    if pc:
        L.append("")
        L.append(f"rod chain (engine network, N = {pc['n_volumes']}, {pc['span_s']:g} s; setup = build + compile, shared):")
        if pc.get("skipped"):
            L.append(f"  SKIPPED: {pc['skipped']}")
        for o in pc.get("ours", []) + pc.get("ours_bdf2", []):
            L.append(f"  ours {o.get('method', 'bdf2'):8s} tol {o['error_tol_K']:.0e} K: stepping {_f(o.get('stepping_s'), '{:.4f}')} s, "
                     f"wall {o['wall_s']:.4f} s, {o['steps']} steps, {o['lu_decompositions']} LU, err {o['max_err_K']:.2e} K")
        for r in pc.get("solve_ivp", []):
            L.append(f"  solve_ivp BDF rtol {r['rtol']:.0e}: stepping {_f(r.get('stepping_s'), '{:.4f}')} s, wall {r['wall_s']:.4f} s, "
                     f"{r['rhs_evaluations']} rhs, {r['lu_decompositions']} LU, err {r['max_err_K']:.2e} K")
        m = pc.get("matched")
        if m:
            L.append(f"  matched: scipy / ours = {_f(m.get('stepping_ratio_ivp_over_ours'), '{:.2f}')} (stepping), "
                     f"{m['wall_ratio_ivp_over_ours']:.2f} (setup included)")
        pr = pc.get("pyrc")
        if pr:
            if pr.get("status") != "measured":
                L.append(f"  PyRC: {pr.get('status')}")
            else:
                L.append(f"  PyRC {pr.get('version') or ''} ({pr['settings']['method']}, rtol {pr['settings']['rtol']:g}; {pr['where']}): "
                         f"wall {pr['wall_s']:.2f} s (setup {pr['setup_s']:.2f} s), err {_f(pr.get('max_err_K'), '{:.2e}')} K; "
                         f"PyRC / ours = {_f(pr.get('wall_ratio_pyrc_over_ours'), '{:.0f}')}")
    ee = doc.get("explicit_engine")
    if ee:
        L.append("")
        L.append(f"explicit Euler engine share ({ee['n_volumes']} volumes, synthetic signal): {ee['us_per_step']:.1f} us/step "
                 f"(signal {ee['signal_us_per_call']:.1f} us; reference loop {ee['us_per_step_reference_loop']:.1f} us/step)")
    tg = doc.get("targets")
    if tg:
        L.append("")
        L.append("targets (printed, not asserted" + ("" if doc.get("mode") == "full" else "; this is not the full benchmark") + "):")
        for t in tg:
            L.append(f"  [{'met   ' if t['met'] else 'MISSED'}] {t['target']}: {_f(t['value'], '{:.4g}')} (limit {_f(t['limit'], '{:g}') if not isinstance(t['limit'], str) else t['limit']})"
                     + (f" -- {t['detail']}" if t.get("detail") else ""))
    return "\n".join(L)


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    return x
