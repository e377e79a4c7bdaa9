"""A new damper layout from a file, with no Python written for it: a twin-tube without a base valve.

Run: python examples/new_layout.py [DURATION_S [LAYOUT.toml]]   (default: the full 6000 s thermal stability test)

A layout is data (docs/model.md §11): parts, fluid spaces and the rules that join them. Here the built-in
twin-tube file is copied and edited: the base valve's part and its rules are dropped, the bump chamber reaches
the base, and the stream to the reserve chamber passes through ports in the pressure tube's foot. The file is
written into a new temporary folder (or to LAYOUT.toml), never into the checkout; the script prints its path, and
`fvthermal run --layout THAT_PATH` runs it too.
"""

import sys
import tempfile
from importlib import resources
from pathlib import Path

from fvthermal.damper import build_model, load_config, run_model

duration = float(sys.argv[1]) if len(sys.argv) > 1 else 6000.0
text = resources.files("fvthermal").joinpath("data/layouts/twintube.toml").read_text(encoding="utf-8")
text = text.replace('name = "twintube"', 'name = "twintube_no_base_valve"', 1)
blocks = text.split("\n[[")
keep = [b for b in blocks if not (b.startswith(("part]]", "wets]]", "contact]]")) and "base_valve" in b)]
text = "\n[[".join(keep).replace('z = ["z_bv_hi", "z_rod0_mid', 'z = ["base_t", "z_rod0_mid')
if len(sys.argv) > 2:
    path = Path(sys.argv[2])
else:
    path = Path(tempfile.mkdtemp(prefix="fvthermal_layout_")) / "twintube_no_base_valve.toml"
path.write_text(text, encoding="utf-8")
print(f"layout file: {path}")

model = build_model(load_config().with_overrides(layout=str(path), **{"test.duration_s": duration}))
print(f"{model.geometry.name}: {len(model.volume_names)} volumes: {', '.join(model.volume_names)}")
res = run_model(model)
for p, T in res.probes_K.items():
    print(f"{p:6s} {T - 273.15:7.2f} °C")
print(f"energy ledger residual {res.solution.ledger.residual:.1e}")
