#!/usr/bin/env python
"""Benchmark section ``fmu``: the damper FMU's real-time factor at 1 ms communication steps, driven by FMPy.

    python benchmarks/fmu.py [--duration S] [--step S] [--json] [--out FILE] [--smoke]

The reference damper is exported (``fvthermal fmu``) and driven with the thermal stability test wave
(x, v from the configuration's multi-sine) by FMPy in two ways, in one process:

``fmpy_loop``
    FMPy's :class:`fmpy.fmi2.FMU2Slave`, the way a host steps a co-simulation FMU: per communication step one
    ``setReal`` (x, v), one ``doStep``, one ``getReal`` (every output). This is the number the target
    (>= 50x real time for the reference damper at 1 ms) is about.
``raw_fmi_calls``
    the same three calls made on FMPy's loaded ``fmi2SetReal``/``fmi2DoStep``/``fmi2GetReal`` through ctypes with
    arrays allocated once: FMPy's own list-to-array conversions left out, closer to what a compiled host pays.
``simulate_fmu``
    :func:`fmpy.simulate_fmu` end to end (its input interpolation and recorder add their own Python per step).

Reported per way: the wall time of the simulated span after the first averaging window (the first window
builds and compiles the thermal network once, ~2 s, reported apart as ``first_window_s``), the real-time factor
(simulated seconds per wall second), the microseconds per communication step, and the share of it that is
the thermal model (the windowed solves) and the FMI calls' floor (``getReal`` + ``setReal`` alone, measured
here). The machine's load is recorded with the numbers: on a shared machine the wall-clock factor drops with the
load, so the factor per CPU second of this process (``real_time_factor_cpu``: what an idle core gives) is
reported with it.

Hooking it into ``benchmarks/run.py``: ``import`` this file (``importlib`` by path, like the CI test does) and
call :func:`section` with ``quick=True`` for ``--quick`` (15 s simulated); its dict is the ``fmu`` section of
the JSON, :func:`targets` gives the target line. Needs the ``fmu`` extra (pythonfmu, fmpy); without it the
section is ``{"skipped": "..."}``.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

__all__ = ["section", "targets", "main"]

TARGET_RTF = 50.0


def _wave(cfg, n, h):
    import numpy as np

    from fvthermal.damper.model import make_excitation

    ex = make_excitation(cfg)
    t = np.arange(n + 1) * h
    return t, ex.x(t), ex.v(t)


def _fmpy_loop(fmu_path, duration, h, warm_s, raw: bool = False):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from fvthermal.damper.config import load_config
    import fvthermal.fmu as fmu_mod

    md = read_model_description(fmu_path)
    d = extract(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    ins = [vr["x_m"], vr["v_m_s"]]
    n = int(round(duration / h))
    k_warm = int(round(warm_s / h))
    t, X, V = _wave(load_config(None), n, h)
    X, V = X.tolist(), V.tolist()
    thermal = [0.0]
    orig = fmu_mod.DamperCoSim._advance

    def timed(self, final):
        w = time.perf_counter()
        orig(self, final)
        thermal[0] += time.perf_counter() - w

    fmu_mod.DamperCoSim._advance = timed
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bench")
    try:
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        w0 = time.perf_counter()
        if raw:  # the library's fmi2 functions through ctypes with arrays allocated once (a compiled host's calls)
            from ctypes import c_double, c_uint32

            f = fmu._functions
            set_r, do_step, get_r, comp = f["fmi2SetReal"], f["fmi2DoStep"], f["fmi2GetReal"], fmu.component
            vr_in, val_in = (c_uint32 * 2)(*ins), (c_double * 2)()
            vr_out, val_out = (c_uint32 * len(outs))(*outs), (c_double * len(outs))()
            n_out = len(outs)
        for k in range(n):
            if k == k_warm:
                w1 = time.perf_counter()
                c1 = time.process_time()
                thermal[0] = 0.0
            if raw:
                val_in[0], val_in[1] = X[k], V[k]
                if set_r(comp, vr_in, 2, val_in) or do_step(comp, k * h, h, 1) or get_r(comp, vr_out, n_out, val_out):
                    raise RuntimeError(f"FMI call failed at step {k}")
                continue
            fmu.setReal(ins, [X[k], V[k]])
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            fmu.getReal(outs)
        wall = time.perf_counter() - w1
        cpu = time.process_time() - c1
        first = w1 - w0
        m = 5000
        w = time.perf_counter()
        for _ in range(m):
            fmu.getReal(outs)
        get_us = (time.perf_counter() - w) / m * 1e6
        w = time.perf_counter()
        for _ in range(m):
            fmu.setReal(ins, [0.0, 0.0])
        set_us = (time.perf_counter() - w) / m * 1e6
        fmu.terminate()
    finally:
        fmu_mod.DamperCoSim._advance = orig
        fmu.freeInstance()
        shutil.rmtree(d, ignore_errors=True)
    sim = (n - k_warm) * h
    return {"simulated_s": sim, "wall_s": wall, "real_time_factor": sim / wall, "us_per_step": wall / (n - k_warm) * 1e6,
            "cpu_s": cpu, "real_time_factor_cpu": sim / cpu,
            "thermal_share": thermal[0] / wall, "get_set_floor_us": get_us + set_us, "first_window_s": first,
            "outputs_read": len(outs)}


def _simulate_fmu(fmu_path, duration, h):
    import numpy as np
    import fmpy

    from fvthermal.damper.config import load_config

    n = int(round(duration / h))
    t, X, V = _wave(load_config(None), n, h)
    sig = np.zeros(n + 1, dtype=[("time", float), ("x_m", float), ("v_m_s", float), ("F_N", float),
                                 ("T_amb_K", float), ("air_speed_m_s", float)])
    sig["time"], sig["x_m"], sig["v_m_s"], sig["T_amb_K"] = t, X, V, 298.15
    w = time.perf_counter()
    c = time.process_time()
    fmpy.simulate_fmu(fmu_path, start_time=0.0, stop_time=duration, output_interval=h, input=sig)
    wall = time.perf_counter() - w
    cpu = time.process_time() - c
    return {"simulated_s": duration, "wall_s": wall, "real_time_factor": duration / wall,
            "real_time_factor_cpu": duration / cpu,
            "us_per_step": wall / n * 1e6, "note": "includes the first window's build (~2 s)"}


def section(quick: bool = False, smoke: bool = False, duration: float | None = None, step: float = 1e-3) -> dict:
    """The ``fmu`` section: ``fmpy_loop`` and ``simulate_fmu`` at ``step`` communication steps."""
    try:
        import fmpy  # noqa: F401
        import pythonfmu  # noqa: F401
    except ImportError as exc:
        return {"skipped": f"the fmu extra is not installed ({exc.name}): pip install 'fvthermal[fmu]'"}
    from fvthermal.damper.config import load_config
    from fvthermal.fmu import build_fmu

    dur = duration if duration is not None else (3.0 if smoke else 15.0 if quick else 60.0)
    warm = min(6.5, 0.4 * dur)  # past the first window (5 s + the closure search)
    td = Path(tempfile.mkdtemp(prefix="fvthermal_bench_fmu_"))
    try:
        p = str(build_fmu(load_config(None), td / "damper.fmu", step_s=step))
        out = {"step_s": step, "duration_s": dur, "load_average": list(os.getloadavg()), "cpus": os.cpu_count(),
               "fmpy_loop": _fmpy_loop(p, dur, step, warm)}
        out["raw_fmi_calls"] = _fmpy_loop(p, dur, step, warm, raw=True)
        if not smoke:
            out["simulate_fmu"] = _simulate_fmu(p, min(dur, 15.0), step)
    finally:
        gc.collect()  # the freed instances, while pythonfmu's wrapper is alive (examples/fmu_drive.py)
        shutil.rmtree(td, ignore_errors=True)
    out["target"] = targets(out)
    return out


def targets(sec: dict) -> dict:
    if "fmpy_loop" not in sec:
        return {}
    rtf = sec["fmpy_loop"]["real_time_factor"]
    cpu = sec["fmpy_loop"]["real_time_factor_cpu"]
    return {"fmu_real_time_factor": {"target": f">= {TARGET_RTF:g}x real time at {sec['step_s'] * 1e3:g} ms (FMPy)",
                                     "measured": rtf, "measured_per_cpu_second": cpu, "met": rtf >= TARGET_RTF,
                                     "met_per_cpu_second": cpu >= TARGET_RTF}}


def _print(sec):
    if "skipped" in sec:
        print("fmu: skipped:", sec["skipped"])
        return
    print(f"fmu: reference damper, {sec['step_s'] * 1e3:g} ms communication steps, load {sec['load_average'][0]:.1f} "
          f"on {sec['cpus']} cpus")
    lp = sec["fmpy_loop"]
    print(f"  FMPy FMU2Slave loop: {lp['real_time_factor']:.1f}x real time, {lp['real_time_factor_cpu']:.1f}x per CPU "
          f"second of this process ({lp['us_per_step']:.1f} us/step; thermal "
          f"{100 * lp['thermal_share']:.0f} %; FMI get+set floor {lp['get_set_floor_us']:.1f} us); first window "
          f"{lp['first_window_s']:.2f} s")
    if "raw_fmi_calls" in sec:
        r = sec["raw_fmi_calls"]
        print(f"  raw fmi2 calls:      {r['real_time_factor']:.1f}x real time, {r['real_time_factor_cpu']:.1f}x per CPU "
              f"second ({r['us_per_step']:.1f} us/step; thermal {100 * r['thermal_share']:.0f} %)")
    if "simulate_fmu" in sec:
        s = sec["simulate_fmu"]
        print(f"  fmpy.simulate_fmu:   {s['real_time_factor']:.1f}x real time, {s['real_time_factor_cpu']:.1f}x per CPU "
              f"second ({s['us_per_step']:.1f} us/step, {s['note']})")
    for name, t in sec["target"].items():
        print(f"  target {name}: {t['target']}: measured {t['measured']:.1f}x ({'met' if t['met'] else 'MISSED'}); "
              f"per CPU second {t['measured_per_cpu_second']:.1f}x ({'met' if t['met_per_cpu_second'] else 'missed'})")


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, help="simulated seconds (default 60; --quick 15)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--out", metavar="FILE")
    a = ap.parse_args(argv)
    sec = section(quick=a.quick, smoke=a.smoke, duration=a.duration, step=a.step)
    if a.json:
        print(json.dumps(sec, indent=2))
    else:
        _print(sec)
    if a.out:
        Path(a.out).write_text(json.dumps(sec, indent=2))
    return sec


if __name__ == "__main__":
    main()
