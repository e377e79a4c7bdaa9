"""Drive a damper FMU (`fvthermal fmu --out damper.fmu`) through FMPy with the thermal stability test's wave.

Run: python examples/fmu_drive.py [DAMPER.fmu] [DURATION_S] [STEP_S]   (default damper.fmu, 60 s, 1 ms)

The wave (x, v) is the reference configuration's multi-sine, sampled at the communication step; FMPy's
simulate_fmu sets it as the inputs x_m, v_m_s at every step. Prints the probes at the end, the time the
thermal outputs refer to, the ledger residual and the real-time factor of the whole simulation.
"""

import gc
import os
import sys
import time

import numpy as np

import fmpy
from fvthermal.damper.config import load_config
from fvthermal.damper.model import make_excitation

path = sys.argv[1] if len(sys.argv) > 1 else "damper.fmu"
duration = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
h = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-3
cfg = load_config()
ex = make_excitation(cfg)
t = np.arange(0.0, duration + h / 2, h)
sig = np.zeros(len(t), dtype=[(n, float) for n in ("time", "x_m", "v_m_s", "F_N", "T_amb_K", "air_speed_m_s")])
sig["time"], sig["x_m"], sig["v_m_s"], sig["T_amb_K"] = t, ex.x(t), ex.v(t), cfg.get("test.ambient_K")
wall = time.perf_counter()
r = fmpy.simulate_fmu(path, start_time=0.0, stop_time=duration, output_interval=h, input=sig)
wall = time.perf_counter() - wall
# The freed FMU instance sits in reference cycles until the cyclic collector runs; left to the interpreter's
# shutdown, that collection meets pythonfmu 0.7.0's wrapper half torn down and corrupts the heap (SIGABRT at exit,
# about one run in three here). Collect now, while everything is alive.
gc.collect()
end = r[-1]
probes = [n for n in r.dtype.names if n.endswith("_K") and n not in ("oil_mean_K",)]
print(f"{path}: {duration:g} s at {h * 1e3:g} ms steps in {wall:.1f} s ({duration / wall:.1f}x real time)")
for n in probes + ["oil_mean_K"]:
    print(f"  {n:<12} {end[n] - 273.15:7.2f} °C")
print(f"  thermal outputs at t = {end['thermal_time_s']:g} s; ledger residual {end['ledger_residual']:.1e}; "
      f"mean power {np.mean(r['power_W'][1:]):.1f} W")
# Even after that collection, pythonfmu's library can corrupt the heap while the interpreter shuts down (a run of the
# CI's fresh environment aborted with "corrupted double-linked list" after printing everything above; the same
# teardown fault is NTNU-IHB/PythonFMU#228). Everything is printed: leave without the interpreter's shutdown.
sys.stdout.flush()
sys.stderr.flush()
os._exit(0)
