"""KEY=SPEC parsing, designs and how a point's values enter the configuration (fvthermal.studies.params)."""

import math

import numpy as np
import pytest

from fvthermal.errors import ConfigError
from fvthermal.studies.params import apply_values, design_points, key_kind, parse_param, parse_params


def test_lists_ranges_and_log_ranges():
    assert parse_param("geometry.rod.d_m=0.02, 0.022,0.024").values == (0.02, 0.022, 0.024)
    r = parse_param("heat_transfer.fan_air_speed_m_s=1:3:5")
    assert r.kind == "range" and r.values == (1.0, 1.5, 2.0, 2.5, 3.0)
    g = parse_param("oil.nu40_cSt=1:100:3:log")
    assert g.values[0] == 1.0 and g.values[-1] == 100.0 and math.isclose(g.values[1], 10.0, rel_tol=1e-12)
    # a count: range values rounded to whole numbers, duplicates dropped
    assert parse_param("subdivision.rod=3:6:7").values == (3, 4, 5, 6)
    assert parse_param("heat_transfer.radiation=true,false").values == (True, False)
    assert parse_param("heat_transfer.gas_gap=conduction,raithby_hollands").values == ("conduction", "raithby_hollands")
    assert parse_param("layout=twintube").values == ("twintube",)


def test_distribution_moments():
    n = parse_param("heat_transfer.internal_C=normal(0.023,0.002)")
    assert (n.mean(), n.std()) == (0.023, 0.002)
    u = parse_param("heat_transfer.external_C=uniform(0.5,0.8)")
    assert math.isclose(u.mean(), 0.65) and math.isclose(u.std(), 0.3 / math.sqrt(12))
    # the inverse CDF: the median of the normal is its mean, the ends of the uniform its bounds
    assert math.isclose(n.ppf(0.5), 0.023) and math.isclose(u.ppf(0.0), 0.5) and math.isclose(u.ppf(1.0), 0.8)


@pytest.mark.parametrize("text, words", [
    ("geometry.rod.diameter=1,2", "geometry.rod.diameter"),             # a key that does not exist
    ("heat_transfer.nope=1", "heat_transfer.nope"),
    ("heat_transfer.fan_air_speed_m_s=0:10:0", "no values"),            # a range with no values
    ("heat_transfer.fan_air_speed_m_s=", "no values"),
    ("heat_transfer.fan_air_speed_m_s=1,,2", "empty item"),
    ("heat_transfer.fan_air_speed_m_s=1:2:1", "n = 1"),
    ("oil.nu40_cSt=0:10:3:log", "log range"),
    ("heat_transfer.internal_C=normal(0.023,0)", "sigma"),              # invalid distribution parameters
    ("heat_transfer.internal_C=normal(0.023,-1)", "sigma"),
    ("heat_transfer.internal_C=uniform(2,1)", "lo < hi"),
    ("heat_transfer.internal_C=normal(1)", "2 parameters"),
    ("heat_transfer.internal_C=gamma(1,2)", "unknown distribution"),
    ("subdivision.rod=normal(6,1)", "count"),                           # no distribution of a count
    ("subdivision.rod=3.5,6", "whole number"),
    ("heat_transfer.gas_gap=conduction,foo", "'foo'"),
    ("geometry.rod.d_m=abc", "not a number"),
    ("test.segment=1,2", "name an element"),
    ("force.rebound_N[1][2]=1", "force.rebound_N"),
    ("justtext", "KEY=SPEC"),
])
def test_bad_specs_name_the_key_or_the_problem(text, words):
    with pytest.raises(ConfigError) as err:
        parse_param(text)
    assert words in str(err.value)


def test_key_kinds(short_cfg):
    from fvthermal.commands import reference_clamp_dicts

    assert key_kind("test.segment[1].amplitudes_m[0]") == ("number", None)
    clamped = short_cfg.with_overrides(clamp=reference_clamp_dicts(short_cfg))
    assert key_kind("clamp[0].fixture.conductivity_W_mK", clamped) == ("number", None)
    with pytest.raises(ConfigError, match="clamp"):  # the reference damper has no clamps
        key_kind("clamp[0].fixture.conductivity_W_mK", short_cfg)
    assert key_kind("heat_transfer.scale.internal") == ("number", None)
    assert key_kind("test.amplitude_scale") == ("number", None)
    with pytest.raises(ConfigError, match="heat_transfer.scale.<group>"):
        key_kind("heat_transfer.scale.nope")


def test_a_key_given_twice_and_no_param():
    with pytest.raises(ConfigError, match="given 2 times"):
        parse_params(["geometry.rod.d_m=0.02", "geometry.rod.d_m=0.03"])
    with pytest.raises(ConfigError, match="no --param"):
        parse_params([])


def test_grid_is_the_cartesian_product_and_refuses_distributions():
    ps = parse_params(["heat_transfer.fan_air_speed_m_s=0,1,2", "subdivision.rod=3,6"])
    pts = design_points(ps)
    assert len(pts) == 6 and len({tuple(p.values()) for p in pts}) == 6
    with pytest.raises(ConfigError, match="--lhs"):
        design_points(parse_params(["heat_transfer.internal_C=normal(0.023,0.002)"]), "grid")


def test_latin_hypercube_has_one_point_per_stratum_and_is_seeded():
    ps = parse_params(["heat_transfer.external_C=uniform(0,1)", "oil.nu40_cSt=uniform(10,20)"])
    a = design_points(ps, "lhs", 20, seed=4)
    b = design_points(ps, "lhs", 20, seed=4)
    assert a == b and a != design_points(ps, "lhs", 20, seed=5)
    for key, lo, hi in (("heat_transfer.external_C", 0, 1), ("oil.nu40_cSt", 10, 20)):
        strata = sorted(int((p[key] - lo) / (hi - lo) * 20) for p in a)
        assert strata == list(range(20))  # every one of the 20 strata holds exactly one point


def test_apply_values_indexed_keys_and_aliases(short_cfg):
    c = apply_values(short_cfg, {"test.segment[0].amplitudes_m[1]": 0.002, "force.rebound_N[2]": 123.0})
    assert c.get("test.segment")[0]["amplitudes_m"][1] == 0.002 and c.get("force.rebound_N")[2] == 123.0
    assert short_cfg.get("test.segment")[0]["amplitudes_m"][1] != 0.002  # the original is not changed
    s = apply_values(short_cfg, {"test.frequency_scale": 2.0})
    for seg0, seg in zip(short_cfg.get("test.segment"), s.get("test.segment")):
        assert seg["frequencies_Hz"] == [2 * f for f in seg0["frequencies_Hz"]]
        assert seg["duration_s"] == seg0["duration_s"] / 2  # the same number of cycles
    f = apply_values(short_cfg, {"force.scale": 1.5})
    assert np.allclose(f.get("force.rebound_N"), 1.5 * np.asarray(short_cfg.get("force.rebound_N")))


def test_apply_values_validates(short_cfg):
    with pytest.raises(ConfigError, match="heat_transfer.fan_air_speed_m_s"):
        apply_values(short_cfg, {"heat_transfer.fan_air_speed_m_s": -1.0})
    with pytest.raises(ConfigError, match="index 9 out of range"):
        apply_values(short_cfg, {"test.segment[9].duration_s": 10.0})
    with pytest.raises(ConfigError, match="test.amplitude_scale"):
        apply_values(short_cfg, {"test.amplitude_scale": 0.0})


def test_power_alias_scales_the_force_at_equal_temperature(short_cfg):
    from fvthermal.damper.model import build_model

    m1 = build_model(short_cfg)
    m2 = build_model(apply_values(short_cfg, {"force.scale": 1.7}))
    v = np.array([-0.5, -0.1, 0.05, 0.3, 1.0])
    for T in (300.0, 350.0):
        assert np.allclose(m2.force.force(v, T), 1.7 * np.asarray(m1.force.force(v, T)), rtol=1e-12)
