"""Section 3, recorded signal: resolved against windowed."""

from __future__ import annotations

import numpy as np

from fvthermal import solvers as sv
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model

from .common import BudgetExceeded, _grid, _log, _model, _rows_at, compare, time_budget, window_means


# ---------------------------------------------------------------------------- 3. recorded signal: resolved vs windowed
def recorded_displacement(model, span, dt=1e-3):
    """A non-periodic 1-ms displacement inside the damper's stroke: body (1.2 Hz), an incommensurate one, wheel hop (9.7 Hz)."""
    lo, hi = model.excitation.x_range()
    mid, amp = 0.5 * (lo + hi), 0.45 * (hi - lo)
    phi = (1 + 5**0.5) / 2
    t = np.arange(0.0, span + 10.0 + 1e-9, dt)  # beyond the span: the error estimate resolves a few windows past its time
    x = mid + amp * (0.5 * np.sin(2 * np.pi * 1.2 * t) + 0.3 * np.sin(2 * np.pi * 1.2 * phi * t + 0.5)
                     + 0.2 * np.sin(2 * np.pi * 9.7 * t + 1.0))
    return t, x


def bench_resolved_signal(mode: dict, report: dict):
    """The 17-volume damper driven by a recorded (non-periodic) 1-ms signal: resolved explicit Euler vs windowed averaging."""
    from fvthermal.excitation import RecordedSignal
    from fvthermal.windowed import solve_windowed_averaged, windowed_error_estimate

    span, W = float(mode["signal_span"]), float(mode["signal_window"])
    out = {"span_s": span, "window_s": W, "signal_dt_s": 1e-3, "rows": []}
    try:
        with time_budget(mode["budgets"]["signal"], "recorded signal"):
            base = _model(duration=span)
            t, x = recorded_displacement(base, span + 6 * W)
            model = build_model(load_config().with_overrides(**{"test.duration_s": span}), excitation=RecordedSignal(t, x))
            system = model.compile()
            T0 = model.T_initial
            t_out = _grid(0.0, span, min(W, span / 4))
            dd = 0.01
            _log(f"resolved signal: explicit Euler dt = {dd} s over {span:g} s (the resolved reference)")
            res = sv.solve_explicit(system, (0.0, span + W), T0, dd, _grid(0.0, span + W, dd), save_heat_rates=False)
            _log(f"resolved signal: windowed averaging, window {W:g} s, {int(W / 1e-3)} samples")
            win = solve_windowed_averaged(system, (0.0, span), T0, t_out, window_s=W, samples_per_window=int(round(W / 1e-3)),
                                          save_heat_rates=False)
            times = t_out[t_out >= W - 1e-9]
            ref_c = window_means(res.t, res.T, times, W, "centred")
            c_win = compare(model, times, _rows_at(win.t, win.T, times), ref_c)
            out["rows"].append({"solver": "explicit (resolved)", "wall_s": float(res.stats.wall_s), "steps": int(res.stats.steps),
                                "realtime_factor": (span + W) / float(res.stats.wall_s), "max_dev_K": 0.0, "reference": True})
            out["rows"].append({"solver": "windowed", "wall_s": float(win.stats.wall_s), "steps": int(win.stats.steps),
                                "realtime_factor": span / float(win.stats.wall_s), "max_dev_K": c_win["max_dev_K"],
                                "windows_evaluated": int(win.stats.extra["windows_evaluated"]), "detail": c_win,
                                "speedup_vs_resolved": float(res.stats.wall_s) * span / (span + W) / float(win.stats.wall_s)})
            tk = float(times[len(times) // 2])
            est = windowed_error_estimate(system, tk, win.at(tk), window_s=W, samples_per_window=int(round(W / 1e-3)), dt=dd)
            out["error_estimate"] = {"t_s": tk, "max_abs_K": est["max_abs_K"], "max_volume": est["max_volume"],
                                     "probes_K": model.read_probes(np.abs(est["dT_K"]))}
            out["compared"] = "window means centred on each output time (resolved) against the windowed state"
    except BudgetExceeded as exc:
        out["skipped"] = str(exc)
    report["resolved_signal"] = out
