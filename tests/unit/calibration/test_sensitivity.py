"""The sensitivity study: the paper's group doubling and local derivatives (periodic-steady runs, ~0.1 s each)."""

from __future__ import annotations

import argparse
import json

import pytest

from fvthermal.calibration import sensitivity as sens
from fvthermal.calibration._common import initial_K, probe_run, set_parameters
from fvthermal.commands import sensitivity as cmd
from fvthermal.damper.config import load_config
from fvthermal.errors import ConfigError


@pytest.fixture(scope="module")
def paper_like():
    return load_config().with_overrides(**{"heat_transfer.fan_air_speed_m_s": 0.0, "heat_transfer.external_C": 8.0})


@pytest.fixture(scope="module")
def study(paper_like):
    return sens.group_study(paper_like, 2.0)


def test_group_study_is_the_relative_change_of_the_rise(paper_like, study):
    T0 = initial_K(paper_like)
    base = probe_run(paper_like)
    doubled = probe_run(set_parameters(paper_like, {"heat_transfer.scale.external": 2.0}))
    for p in base:
        expect = ((doubled[p] - T0) - (base[p] - T0)) / (base[p] - T0)
        assert study["groups"]["external"]["relative_change"][p] == pytest.approx(expect, rel=1e-12)
    # more cooling outside lowers every probe
    assert all(v < 0 for v in study["groups"]["external"]["relative_change"].values())


def test_group_ranking_is_by_the_largest_effect(study):
    m = [study["groups"][g]["max_abs"] for g in study["ranking"]]
    assert m == sorted(m, reverse=True)
    assert set(study["ranking"]) == set(sens.SCALE_GROUPS)
    # as in the paper, the external air flow dominates the disc correlations
    assert study["ranking"].index("external") < study["ranking"].index("disc")


def test_a_parameter_without_effect_has_zero_sensitivity(paper_like):
    # radiation is off: the emissivities enter no equation
    d = sens.local_derivatives(paper_like, ["heat_transfer.emissivity_rod", "heat_transfer.emissivity_gap"])
    for key, v in d.items():
        assert v["scheme"] == "central"
        assert all(x == 0.0 for x in v["dT_dp"].values()), key
    # and one with an effect does not
    d = sens.local_derivatives(paper_like, ["heat_transfer.external_C"])
    assert all(x < 0 for x in d["heat_transfer.external_C"]["dT_dp"].values())


def test_central_difference_and_one_sided_at_a_range_limit(paper_like):
    d = sens.local_derivatives(paper_like, ["heat_transfer.external_C", "dissipation.beta"], rel_step=0.01)
    c = d["heat_transfer.external_C"]
    assert c["step"] == pytest.approx(0.08) and c["scheme"] == "central"
    up = probe_run(set_parameters(paper_like, {"heat_transfer.external_C": 8.08}))
    dn = probe_run(set_parameters(paper_like, {"heat_transfer.external_C": 7.92}))
    for p in up:
        assert c["dT_dp"][p] == pytest.approx((up[p] - dn[p]) / 0.16, rel=1e-12)
    # beta = 0 is the lower end of [0, 1]: a forward difference with the step 0.01
    b = d["dissipation.beta"]
    assert b["scheme"] == "forward" and b["step"] == 0.01


@pytest.mark.parametrize("kwargs, match", [
    (dict(factor=1.0), "other than 1"),
    (dict(factor=-2.0), "other than 1"),
    (dict(groups=("oil",)), "allowed internal, disc"),
])
def test_bad_study_arguments_are_refused(paper_like, kwargs, match):
    with pytest.raises(ConfigError, match=match):
        sens.group_study(paper_like, **{"factor": 2.0, **kwargs})


def test_bad_param_names_are_refused_before_any_run(paper_like):
    with pytest.raises(ConfigError, match="unknown configuration key"):
        sens.sensitivity_report(paper_like, params=["heat_transfer.no_such"])
    with pytest.raises(ConfigError, match="text value"):
        sens.sensitivity_report(paper_like, params=["heat_transfer.gas_gap"])


def _cli(argv):
    p = argparse.ArgumentParser()
    cmd.add_arguments(p)
    return cmd.run(p.parse_args(argv))


def test_cli_json_and_text(tmp_path, capsys):
    f = tmp_path / "d.toml"
    f.write_text("[heat_transfer]\nfan_air_speed_m_s = 0.0\nexternal_C = 8.0\n")
    assert _cli([str(f), "--json", "--param", "heat_transfer.external_m", "heat_transfer.emissivity_rod"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert {"base_K", "groups", "ranking", "derivatives", "factor"} <= set(rep)
    assert set(rep["derivatives"]) == {"heat_transfer.external_m", "heat_transfer.emissivity_rod"}
    assert _cli([str(f), "--factor", "0.5"]) == 0
    text = capsys.readouterr().out
    assert "x 0.5" in text and all(g in text for g in sens.SCALE_GROUPS)
