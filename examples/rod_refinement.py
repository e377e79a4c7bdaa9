"""How fine must the rod be? A rod-refinement study of the reference damper in a few lines.

Run: python examples/rod_refinement.py [DURATION_S]   (default: the full 6000 s thermal stability test)

Each level divides the rod into more segments (every level contains the paper's 3-part rod, so the coarsest
one is the 17-volume baseline); the observed order and the Richardson-extrapolated T_rod say how far each level
is from the mesh-independent answer (Celik et al. 2008).
"""

import sys

from fvthermal.damper import build_model, load_config, run_model
from fvthermal.refinement import convergence

duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6000.0
base = load_config().with_overrides(**{"test.duration_s": duration})
levels = [3, 6, 12, 24]
T_rod = []
for n in levels:
    res = run_model(build_model(base.with_overrides(**{"subdivision.rod": n})))
    T_rod.append(res.probes_K["T_rod"])
    print(f"rod N = {n:3d}: T_rod = {T_rod[-1] - 273.15:7.3f} °C")
conv = convergence(T_rod, [1.0 / n for n in levels], reference=float(base.get("test.ambient_K")))
if conv.extrapolated is not None:
    print(f"observed order {conv.observed_order:.2f}, extrapolated T_rod = {conv.extrapolated - 273.15:.3f} °C")
else:
    print(f"no extrapolation: {conv.note}")
