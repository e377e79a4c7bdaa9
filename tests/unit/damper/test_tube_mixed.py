"""Issue 23: the reserve tube's external convection with forced and free convection combined by Churchill–Usagi
(n = 3) and the stroke's boundary-layer restart length, as a registered method: its h against the rule computed by
hand, smooth where the paper's max() is flat (a non-zero derivative in C at the free-convection floor), and the
length option."""

from importlib import resources

import numpy as np
import pytest

import correlations as cr
from fvthermal.damper.config import load_config
from fvthermal.damper.methods.tube_mixed import half_cycle_travel
from fvthermal.damper.model import build_model
from fvthermal.errors import ConfigError


def _layout(tmp_path):
    text = resources.files("fvthermal").joinpath("data/layouts/twintube.toml").read_text(encoding="utf-8")
    text = text.replace('name = "twintube"', 'name = "twintube_mixed"', 1).replace('method = "tube_ext"', 'method = "tube_mixed"')
    f = tmp_path / "mixed.toml"
    f.write_text(text)
    return str(f)


def _h(cfg, v, T=330.0):
    """h of the tube's outside paths at speed v [m/s] (K = 1) and uniform temperature T."""
    model = build_model(cfg)
    sig = model.compiler.signal
    rec = sig.rec
    m = "tube_mixed" if "tube_mixed" in rec.method_paths else "tube_ext"
    i = rec.method_paths[m]
    Tv = np.full(len(model.volume_names), T)
    ctx = sig.context(1, np.array([[v]]), Tv)
    return rec.classes.class_h(m, ctx)[0], rec, model


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    f = _layout(tmp_path_factory.mktemp("mixed"))
    return load_config().with_overrides(layout=f, **{"heat_transfer.external_C": 0.664, "heat_transfer.external_m": 0.5})


def test_h_is_the_churchill_usagi_sum_of_the_flat_plate_and_free_convection(base):
    v, T = 0.2, 330.0
    h, rec, model = _h(base, v, T)
    p = rec.classes.arr["tube_mixed"]
    L, D = float(p["L"][0]), float(p["D"][0])
    Tf = 0.5 * (T + rec.T_amb)
    nu, k, Pr = cr.air_kinematic_viscosity(Tf), cr.air_conductivity(Tf), cr.air_prandtl(Tf)
    h_F = cr.nusselt_flat_plate_laminar(v * L / nu, Pr) * k / L  # the published flat plate, 0.664 Re^1/2 Pr^1/3
    Ra = 9.80665 / Tf * (T - rec.T_amb) * L**3 / nu**2 * Pr
    h_N = cr.nusselt_vertical_cylinder_popiel_churchill(Ra, Pr, L, D) * k / L
    np.testing.assert_allclose(h, (h_F**3 + h_N**3) ** (1 / 3), rtol=1e-12)
    assert max(h_F, h_N) < h[0] <= 2 ** (1 / 3) * max(h_F, h_N)


def test_the_combination_has_a_derivative_in_C_where_the_max_floor_is_flat(base):
    """At a slow stroke the free convection is larger than the published forced law: tube_ext's max() does not move
    with C, tube_mixed does."""
    v, dC = 0.02, 1e-3
    dh = {}
    for method_cfg, key in ((base, "mixed"), (base.with_overrides(layout="twintube"), "max")):
        h0 = _h(method_cfg, v)[0]
        h1 = _h(method_cfg.with_overrides(**{"heat_transfer.external_C": 0.664 + dC}), v)[0]
        dh[key] = (h1 - h0) / dC
    assert np.all(dh["max"] == 0.0)
    assert np.all(dh["mixed"] > 0.0)


def test_the_stroke_length_option_restarts_the_boundary_layer(base):
    """external_length = "stroke": the forced law on min(L, s), s the peak-to-peak travel of one period; with a
    laminar law (m = 1/2) h_F scales as L^-1/2."""
    v, T = 2.0, 302.0  # fast and nearly isothermal: the forced term dominates
    stroke = base.with_overrides(**{"heat_transfer.external_mixed_n": 10.0})  # n large: h -> the larger term
    h_tube, rec, model = _h(stroke, v, T)
    h_str, _, _ = _h(stroke.with_overrides(**{"heat_transfer.external_length": "stroke"}), v, T)
    s = half_cycle_travel(model.excitation)
    L = float(rec.classes.arr["tube_mixed"]["L"][0])
    assert 0 < s < L
    np.testing.assert_allclose(h_str / h_tube, np.sqrt(L / s), rtol=2e-2)
    with pytest.raises(ConfigError, match="external_length"):
        load_config().with_overrides(**{"heat_transfer.external_length": "tubes"})


def test_the_paper_preset_is_unchanged_by_the_new_method():
    cfg = load_config()
    rec = build_model(cfg).compiler.signal.rec
    assert "tube_mixed" not in rec.method_paths and "tube_ext" in rec.method_paths
