"""Adding a clamp heat path to the test machine: the rod's top gripped by a load-cell adapter.

Run: python examples/add_clamp.py [DURATION_S]   (default: the full 6000 s thermal stability test)

A clamp only adds ordinary conduction paths (contact conductance in series with the fixture) from the gripped
segments of a part to the machine; here the machine is a boundary at the ambient temperature.
"""

import sys

from fvthermal.damper import build_model, load_config, run_model

duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6000.0
cfg = load_config().with_overrides(**{"test.duration_s": duration})
clamp = {"name": "rod_top", "target": "rod", "position_m": 0.3875, "contact_length_m": 0.025,
         "contact_conductance_W_m2K": 3000.0,
         "fixture": {"name": "load_cell_adapter", "length_m": 0.1, "area_m2": 1e-3, "conductivity_W_mK": 45.0},
         "machine": {"kind": "boundary"}}
without = run_model(build_model(cfg))
with_ = run_model(build_model(cfg.with_overrides(clamp=[clamp])))
for p in without.probes_K:
    print(f"{p:6s} without {without.probes_K[p] - 273.15:7.2f} °C   with {with_.probes_K[p] - 273.15:7.2f} °C")
heat = with_.solution.ledger.boundaries_J["clamp.rod_top"]
print(f"heat through the clamp: {heat / 1e3:.2f} kJ ({heat / duration:.2f} W mean)")
