"""The refined build's bulk paths give what the per-segment definitions give: segment names, radial half resistances,
the compiled paths' ends; and the build's garbage-collector pause leaves the collector as it found it."""

import gc
import math

import numpy as np
import pytest

from fvthermal.damper.compiler import LayoutCompiler, _radial_half
from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model, gc_paused
from fvthermal.network import Source
from geometry.components import _numbered


@pytest.mark.parametrize("pat", ["r{i}", "seg{i}x", "{i}", "a{{b}}{i}", "{i:03d}", "{i}-{i}", "x{i!r}", "plain", "p{i}}}"])
def test_segment_names_equal_format(pat):
    for i0 in (0, 1, -2):
        assert _numbered(pat, i0, 15) == tuple(pat.format(i=i0 + k) for k in range(15))


def test_radial_halves_equal_the_per_segment_resistance():
    model = build_model(load_config().with_overrides(**{"subdivision.rod": 40, "subdivision.pressure_tube": 7}))
    rng = np.random.default_rng(3)
    for part in model.geometry.parts.values():
        idx = rng.integers(0, part.segments.n, size=3 * part.segments.n + 1)
        for side in ("outer", "inner"):
            if side == "inner" and np.any(part.r_in == 0):
                continue
            want = [_radial_half(float(part.r_in[j]), float(part.r_out[j]), part.material.k, side) for j in idx.tolist()]
            got = LayoutCompiler._radial_halves(part, side, idx)
            assert got.tolist() == want  # the same operations on the same radii: equal to the bit
    assert LayoutCompiler._radial_halves(part, "outer", np.zeros(0, dtype=np.int64)).shape == (0,)
    rod = model.geometry.parts["rod"]
    assert math.isclose(LayoutCompiler._radial_halves(rod, "outer", np.array([5]))[0], 1 / (8 * math.pi * rod.material.k))


def test_refined_damper_compiles_its_paths_in_order_with_their_ends_by_name():
    model = build_model(load_config().with_overrides(**{"subdivision.rod": 300}))
    net, system = model.network, model.compile()
    index = {nm: i for i, nm in enumerate([*net.volumes, *net.boundaries])}
    for kind in ("conduction", "convection", "radiation", "advection"):
        paths = [p for p in net.paths.values() if not isinstance(p, Source) and p.kind == kind]
        assert system.path_names[kind] == [p.name for p in paths]
        assert system.a[kind].tolist() == [index[p.a] for p in paths]
        assert system.b[kind].tolist() == [index[p.b] for p in paths]
    rod = model.geometry.parts["rod"]
    assert [v for v in net.volumes if v.startswith("r") and v[1:].isdigit()][:3] == list(rod.names[:3])


def test_gc_pause_restores_the_collector_and_keeps_a_process_own_frozen_objects():
    assert gc.isenabled()
    with gc_paused():
        assert not gc.isenabled()
        kept = [[] for _ in range(100)]  # young objects of the build
    assert gc.isenabled() and gc.get_freeze_count() == 0
    assert all(gc.is_tracked(x) for x in kept[:3])
    gc.freeze()  # a process that keeps frozen objects of its own (e.g. before forking workers)
    try:
        frozen = gc.get_freeze_count()
        with gc_paused():
            more = [[] for _ in range(10)]
        assert gc.isenabled() and gc.get_freeze_count() == frozen and len(more) == 10
    finally:
        gc.unfreeze()
    gc.disable()
    try:
        with gc_paused():
            pass
        assert not gc.isenabled()  # left disabled as found
    finally:
        gc.enable()
