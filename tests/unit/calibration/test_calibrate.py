"""Calibration: recovering known parameters from synthetic measurements, refusals, and what a failed fit writes.

The synthetic measurements are made by the model itself (with Gaussian noise
of known sigma, fixed seed); a fit must land within its reported uncertainty
(3 standard errors) of the true values. Runs use the periodic-steady solver
(final values) or a short periodic test (histories), a fraction of a second each.
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from fvthermal.calibration import calibrate as cal
from fvthermal.calibration._common import probe_run, set_parameters
from fvthermal.commands import calibrate as cmd
from fvthermal.damper.config import load_config
from fvthermal.errors import ConfigError

PROBES = ["T_top", "T_int", "T_low", "T_rod"]
TRUE = {"heat_transfer.external_C": 8.0, "heat_transfer.scale.internal": 1.5}


@pytest.fixture(scope="module")
def base():
    # the paper's external law without a fan (docs/model.md §7): C and the internal scale both act
    return load_config().with_overrides(**{"heat_transfer.fan_air_speed_m_s": 0.0, "heat_transfer.external_C": 8.0, "heat_transfer.internal_C": 0.023,
                                           "heat_transfer.external_m": 0.5})


def _csv(path, header, rows):
    path.write_text(",".join(header) + "\n" + "\n".join(",".join("" if v is None else repr(float(v)) for v in r) for r in rows) + "\n")
    return path


@pytest.fixture(scope="module")
def truth(base):
    return probe_run(set_parameters(base, TRUE))


def test_final_values_recover_known_parameters_within_their_uncertainty(base, truth, tmp_path):
    sigma = 0.3
    rng = np.random.default_rng(12)
    noisy = {p: truth[p] + sigma * rng.standard_normal() for p in PROBES}
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [noisy[p] for p in PROBES]])
    start = base.with_overrides(**{"heat_transfer.external_C": 4.0})  # internal scale starts at 1
    measured = cal.read_measured(f, PROBES)
    assert measured.final
    rep = cal.calibrate(start, cal.parse_fit("heat_transfer.external_C=0.5:50,heat_transfer.scale.internal=0.1:10"),
                        measured, sigma_K=sigma)
    assert rep["converged"], rep["message"]
    for k, v in TRUE.items():
        se = rep["stderr"][k]
        assert se is not None and 0 < se < 0.5 * v
        assert abs(rep["fitted"][k] - v) < 3 * se, (k, rep["fitted"][k], v, se)
    # the residuals are model - measured at the fitted point, of the size of the noise
    for p in PROBES:
        assert rep["residuals_K"][p] == pytest.approx(rep["model_K"][p] - noisy[p], abs=1e-9)
        assert abs(rep["residuals_K"][p]) < 4 * sigma
    c = rep["correlation"]["heat_transfer.external_C"]
    assert c["heat_transfer.external_C"] == pytest.approx(1.0)
    assert -1 <= c["heat_transfer.scale.internal"] <= 1


def test_histories_recover_a_parameter_and_estimate_the_noise(base, tmp_path):
    short = base.with_overrides(**{"test.duration_s": 1200.0})
    t, hist = probe_run(set_parameters(short, {"heat_transfer.external_C": 8.0}), "periodic", history=True)
    sigma = 0.25
    rng = np.random.default_rng(3)
    times = np.linspace(60.0, 1200.0, 20)
    rows = []
    for tk in times:
        rows.append([tk] + [float(np.interp(tk, t, hist[p])) - 273.15 + sigma * rng.standard_normal() for p in ("T_top", "T_low")])
    f = _csv(tmp_path / "h.csv", ["time_s", "T_top", "T_low_C"], rows)  # °C, with and without the suffix
    measured = cal.read_measured(f, PROBES)
    assert not measured.final and set(measured.T_K) == {"T_top", "T_low"}
    rep = cal.calibrate(short.with_overrides(**{"heat_transfer.external_C": 5.0}), cal.parse_fit("heat_transfer.external_C"), measured)
    assert rep["converged"] and rep["mode"] == "history" and rep["solver"] == "periodic"
    se = rep["stderr"]["heat_transfer.external_C"]
    assert abs(rep["fitted"]["heat_transfer.external_C"] - 8.0) < 3 * se
    assert 0.5 * sigma < rep["sigma_K"] < 2 * sigma  # the noise estimated from 39 degrees of freedom
    assert set(rep["residuals_K"]) == {"T_top", "T_low"}


def test_a_parameter_without_effect_is_not_identifiable_and_writes_nothing(base, truth, tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [truth[p] for p in PROBES]])
    # radiation is off: the rod's emissivity changes nothing
    rep = cal.calibrate(base, cal.parse_fit("heat_transfer.emissivity_rod=0.01:0.99"), cal.read_measured(f, PROBES))
    assert not rep["converged"]
    assert "not identifiable" in rep["note"] and "heat_transfer.emissivity_rod" in rep["note"]
    assert rep["stderr"]["heat_transfer.emissivity_rod"] is None
    with pytest.raises(ConfigError, match="did not converge"):
        cal.write_calibrated(base, rep, tmp_path / "out.toml")
    assert not (tmp_path / "out.toml").exists()


@pytest.mark.parametrize("spec, match", [
    ("heat_transfer.no_such_key", "unknown configuration key"),
    ("heat_transfer.gas_gap", "text value"),
    ("solver.samples_per_period", "whole number"),
    ("heat_transfer.external_C=2:1", "not below the upper bound"),
    ("heat_transfer.external_C=a:1", "not a number"),
    ("heat_transfer.external_C=1", "allowed LO:HI"),
    ("heat_transfer.external_C,heat_transfer.external_C", "given twice"),
    ("heat_transfer.external_C,,heat_transfer.external_m", "empty entry"),
])
def test_bad_fit_specifications_are_refused(spec, match):
    with pytest.raises(ConfigError, match=match) as exc:
        cal.parse_fit(spec)
    assert "--fit" in str(exc.value)


def test_bounds_that_exclude_the_start_are_refused(base, truth, tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top_K"], [[6000.0, truth["T_top"]]])
    with pytest.raises(ConfigError, match="start value 8 .* outside the bounds"):
        cal.calibrate(base, cal.parse_fit("heat_transfer.external_C=10:20"), cal.read_measured(f, PROBES))
    with pytest.raises(ConfigError, match="not an allowed value"):  # outside the key's range
        cal.calibrate(base, cal.parse_fit("heat_transfer.external_C=-1:20"), cal.read_measured(f, PROBES))


def test_measured_probes_the_model_lacks_and_bad_files_are_refused(tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top", "T_oil"], [[6000.0, 80.0, 90.0]])
    with pytest.raises(ConfigError, match="'T_oil' is not a probe of this run; allowed: T_top, T_int"):
        cal.read_measured(f, PROBES)
    with pytest.raises(ConfigError, match="does not exist"):
        cal.read_measured(tmp_path / "none.csv", PROBES)
    g = _csv(tmp_path / "e.csv", ["time_s", "T_top"], [[6000.0, None]])
    with pytest.raises(ConfigError, match="no measured temperature"):
        cal.read_measured(g, PROBES)


def test_history_times_beyond_the_test_and_too_few_values_are_refused(base, tmp_path):
    f = _csv(tmp_path / "h.csv", ["time_s", "T_top"], [[100.0, 40.0], [7000.0, 80.0]])
    with pytest.raises(ConfigError, match="outside the test"):
        cal.calibrate(base, cal.parse_fit("heat_transfer.external_C"), cal.read_measured(f, PROBES))
    g = _csv(tmp_path / "m.csv", ["time_s", "T_top"], [[6000.0, 80.0]])
    with pytest.raises(ConfigError, match="1 measured value.* for 2 parameter"):
        cal.calibrate(base, cal.parse_fit("heat_transfer.external_C,heat_transfer.external_m"), cal.read_measured(g, PROBES))


def _cli(argv):
    p = argparse.ArgumentParser()
    cmd.add_arguments(p)
    return cmd.run(p.parse_args(argv))


def test_cli_json_and_the_calibrated_toml(base, truth, tmp_path, capsys):
    cfg_file = tmp_path / "damper.toml"
    cfg_file.write_text("[heat_transfer]\nfan_air_speed_m_s = 0.0\nexternal_C = 5.0\nexternal_m = 0.5\ninternal_C = 0.023\n")
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top_K", "T_int_K", "T_low_K"], [[6000.0] + [truth[p] for p in ("T_top", "T_int", "T_low")]])
    out = tmp_path / "cal.toml"
    rc = _cli([str(cfg_file), "--measured", str(f), "--fit", "heat_transfer.scale.internal=0.2:5", "--fit",
               "heat_transfer.external_C=0.5:50", "--json", "--out", str(out)])
    rep = json.loads(capsys.readouterr().out)
    assert rc == 0 and rep["converged"] is True
    assert {"fitted", "stderr", "residuals_K", "converged"} <= set(rep)
    assert rep["fitted"]["heat_transfer.external_C"] == pytest.approx(8.0, rel=1e-3)
    assert rep["fitted"]["heat_transfer.scale.internal"] == pytest.approx(1.5, rel=1e-3)
    assert max(abs(v) for v in rep["residuals_K"].values()) < 1e-3
    cal_cfg = load_config(out)
    assert cal_cfg.get("heat_transfer.external_C") == pytest.approx(rep["fitted"]["heat_transfer.external_C"])
    assert cal_cfg.get("heat_transfer.scale")["internal"] == pytest.approx(rep["fitted"]["heat_transfer.scale.internal"])
    assert out.read_text().startswith("# calibrated by 'fvthermal calibrate'")
    # an existing file is not replaced without --force
    with pytest.raises(ConfigError, match="exists"):
        _cli([str(cfg_file), "--measured", str(f), "--fit", "heat_transfer.external_C=0.5:50", "--out", str(out)])


def test_cli_a_fit_that_does_not_converge_exits_1_and_writes_nothing(truth, tmp_path, capsys):
    cfg_file = tmp_path / "damper.toml"
    cfg_file.write_text("[heat_transfer]\nfan_air_speed_m_s = 0.0\nexternal_C = 5.0\n")
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top_K", "T_int_K"], [[6000.0, truth["T_top"], truth["T_int"]]])
    out = tmp_path / "cal.toml"
    rc = _cli([str(cfg_file), "--measured", str(f), "--fit", "heat_transfer.external_C=0.5:50", "--max-evaluations", "1",
               "--out", str(out)])
    text = capsys.readouterr().out
    assert rc == 1 and "DID NOT CONVERGE" in text and "nothing written" in text
    assert not out.exists()


def test_a_trial_point_the_model_refuses_stops_the_fit_with_the_point_named(base, tmp_path):
    # T_top far above anything the model reaches pushes the oil level up until the gas column vanishes
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top", "T_int"], [[6000.0, 20.0, 300.0]])
    with pytest.raises(ConfigError, match=r"the fit tried .*geometry.reserve_oil_level_mid_m = .* narrow the --fit bounds"):
        cal.calibrate(base, cal.parse_fit("geometry.reserve_oil_level_mid_m=0.1:0.4"), cal.read_measured(f, PROBES))


# ---------------------------------------------------------------- issue 23: identification, priors, log space, several configurations
def test_a_parameter_at_a_bound_is_never_converged_or_identified(base, truth, tmp_path):
    # the truth has external_C = 8: bounds that stop the fit at 4 leave it at its upper bound
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [truth[p] for p in PROBES]])
    start = base.with_overrides(**{"heat_transfer.external_C": 2.0})
    rep = cal.calibrate(start, cal.parse_fit("heat_transfer.external_C=0.5:4"), cal.read_measured(f, PROBES))
    assert rep["fitted"]["heat_transfer.external_C"] == pytest.approx(4.0, rel=1e-6)
    assert rep["at_bound"] == ["heat_transfer.external_C"]
    assert rep["identified"] == {"heat_transfer.external_C": False}
    assert rep["converged"] is False and "at a bound" in rep["note"]
    with pytest.raises(ConfigError, match="did not converge"):
        cal.write_calibrated(start, rep, tmp_path / "out.toml")


def test_positive_coefficients_are_fitted_in_log_space_with_the_ratio_to_published(base, truth, tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [truth[p] for p in PROBES]])
    start = base.with_overrides(**{"heat_transfer.external_C": 2.0})
    measured = cal.read_measured(f, PROBES)
    rep = cal.calibrate(start, cal.parse_fit("heat_transfer.external_C,heat_transfer.scale.internal=0.1:10"), measured)
    assert rep["log_space"] == {"heat_transfer.external_C": True, "heat_transfer.scale.internal": True}
    assert rep["converged"] and all(rep["identified"].values())
    C = rep["fitted"]["heat_transfer.external_C"]
    assert C == pytest.approx(8.0, rel=1e-3)
    # the published laminar flat plate is 0.664; a group's scale is its own ratio
    assert rep["ratio_to_published"]["heat_transfer.external_C"] == pytest.approx(C / 0.664)
    assert rep["ratio_to_published"]["heat_transfer.scale.internal"] == pytest.approx(rep["fitted"]["heat_transfer.scale.internal"])
    # a linear-space fit reaches the same point
    lin = cal.calibrate(start, cal.parse_fit("heat_transfer.external_C,heat_transfer.scale.internal=0.1:10"), measured,
                        log_space=False)
    assert lin["log_space"]["heat_transfer.external_C"] is False
    assert lin["fitted"]["heat_transfer.external_C"] == pytest.approx(C, rel=1e-3)


def test_a_large_relative_standard_error_is_not_identified(base, truth, tmp_path):
    # the disc group barely moves the probes: fitted with the external C on noisy data it is not determined
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [truth[p] + d for p, d in
                                                                                       zip(PROBES, (0.4, -0.3, 0.2, -0.4))]])
    rep = cal.calibrate(base.with_overrides(**{"heat_transfer.external_C": 6.0}),
                        cal.parse_fit("heat_transfer.external_C=0.5:50,heat_transfer.scale.disc=0.01:100"),
                        cal.read_measured(f, PROBES), sigma_K=0.5)
    rel = rep["relative_stderr"]["heat_transfer.scale.disc"]
    assert (rel is None or rel > 0.5 or "heat_transfer.scale.disc" in rep["at_bound"])
    assert rep["identified"]["heat_transfer.scale.disc"] is False and rep["converged"] is False


def test_a_gaussian_prior_pulls_an_undetermined_parameter_to_its_mean(base, tmp_path):
    # data made with the disc group at 1; it barely moves the probes, so a tight prior at 2 holds it there
    t = probe_run(set_parameters(base, {"heat_transfer.external_C": 8.0}))
    spec = cal.parse_fit("heat_transfer.external_C=0.5:50,heat_transfer.scale.disc=0.01:100:normal(2,0.1)")
    assert spec[1].prior == (2.0, 0.1) and (spec[1].lo, spec[1].hi) == (0.01, 100.0)
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [t[p] for p in PROBES]])
    rep = cal.calibrate(base.with_overrides(**{"heat_transfer.external_C": 6.0}), spec, cal.read_measured(f, PROBES),
                        sigma_K=0.3)
    assert rep["prior"]["heat_transfer.scale.disc"] == {"mu": 2.0, "sigma": 0.1}
    assert rep["fitted"]["heat_transfer.scale.disc"] == pytest.approx(2.0, abs=0.1)
    assert rep["fitted"]["heat_transfer.external_C"] == pytest.approx(8.0, rel=2e-2)
    # the prior's standard deviation bounds the posterior's
    assert rep["stderr"]["heat_transfer.scale.disc"] <= 0.1 * 1.0001


@pytest.mark.parametrize("spec, match", [
    ("heat_transfer.external_C=normal(1)", "allowed normal"),
    ("heat_transfer.external_C=normal(1,0)", "sigma"),
    ("heat_transfer.external_C=1:2:normal(a,1)", "not a number"),
])
def test_bad_priors_are_refused(spec, match):
    with pytest.raises(ConfigError, match=match):
        cal.parse_fit(spec)


def test_several_configurations_fitted_at_once(base, tmp_path):
    # two configurations of one damper (with and without a fan) share the external C: both sets of probes join the fit
    fan = base.with_overrides(**{"heat_transfer.fan_air_speed_m_s": 2.0})
    t1 = probe_run(set_parameters(base, {"heat_transfer.external_C": 8.0}))
    t2 = probe_run(set_parameters(fan, {"heat_transfer.external_C": 8.0}))
    f1 = _csv(tmp_path / "a.csv", ["time_s", "T_top_K", "T_low_K"], [[6000.0, t1["T_top"], t1["T_low"]]])
    f2 = _csv(tmp_path / "b.csv", ["time_s", "T_int_K"], [[6000.0, t2["T_int"]]])
    start = {"heat_transfer.external_C": 5.0}
    rep = cal.calibrate(set_parameters(base, start), cal.parse_fit("heat_transfer.external_C=0.5:50"),
                        cal.read_measured(f1, PROBES), also=[("fan", set_parameters(fan, start), cal.read_measured(f2, PROBES))])
    assert rep["n_values"] == 3 and set(rep["configurations"]) == {"main", "fan"}
    assert rep["fitted"]["heat_transfer.external_C"] == pytest.approx(8.0, rel=1e-3)
    assert set(rep["configurations"]["fan"]["residuals_K"]) == {"T_int"}
    assert "-- configuration fan" in cal.format_report(rep)


def test_select_probes_keeps_only_the_named_ones(tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top", "T_rod"], [[6000.0, 80.0, 60.0]])
    m = cal.select_probes(cal.read_measured(f, PROBES), "T_top")
    assert list(m.T_K) == ["T_top"]
    with pytest.raises(ConfigError, match="--probes T_low: T_low not measured"):
        cal.select_probes(cal.read_measured(f, PROBES), "T_low")


def test_the_report_prints_the_correlation_matrix_and_identification(base, truth, tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s"] + [f"{p}_K" for p in PROBES], [[6000.0] + [truth[p] for p in PROBES]])
    rep = cal.calibrate(base, cal.parse_fit("heat_transfer.external_C=0.5:50,heat_transfer.scale.internal=0.1:10"),
                        cal.read_measured(f, PROBES), sigma_K=0.2)
    text = cal.format_report(rep)
    assert "correlation matrix:" in text and "p2 heat_transfer.scale.internal" in text
    assert "identified" in text and "/ published" in text


def test_a_scale_bound_outside_its_range_is_refused_before_the_fit(base, truth, tmp_path):
    f = _csv(tmp_path / "m.csv", ["time_s", "T_top_K"], [[6000.0, truth["T_top"]]])
    with pytest.raises(ConfigError, match=r"bound 1000 is not an allowed value \(allowed 0..100\)"):
        cal.calibrate(base, cal.parse_fit("heat_transfer.scale.gas_gap=0.1:1000"), cal.read_measured(f, PROBES))


def test_cli_also_probes_and_the_mesh_error(base, tmp_path, capsys):
    t1 = probe_run(set_parameters(base, {"heat_transfer.external_C": 8.0}))
    fan = base.with_overrides(**{"heat_transfer.fan_air_speed_m_s": 2.0})
    t2 = probe_run(set_parameters(fan, {"heat_transfer.external_C": 8.0}))
    a = tmp_path / "a.toml"
    a.write_text("[heat_transfer]\nfan_air_speed_m_s = 0.0\nexternal_C = 5.0\nexternal_m = 0.5\ninternal_C = 0.023\n")
    b = tmp_path / "b.toml"
    b.write_text("[heat_transfer]\nfan_air_speed_m_s = 2.0\nexternal_C = 5.0\nexternal_m = 0.5\ninternal_C = 0.023\n")
    fa = _csv(tmp_path / "a.csv", ["time_s", "T_top_K", "T_rod_K"], [[6000.0, t1["T_top"], t1["T_rod"]]])
    fb = _csv(tmp_path / "b.csv", ["time_s", "T_top_K"], [[6000.0, t2["T_top"]]])
    rc = _cli([str(a), "--measured", str(fa), "--probes", "T_top", "--also", f"{b}={fb}",
               "--fit", "heat_transfer.external_C=0.5:50", "--json"])
    rep = json.loads(capsys.readouterr().out)
    assert rc == 0 and rep["converged"] and rep["identified"] == {"heat_transfer.external_C": True}
    assert rep["n_values"] == 2 and set(rep["configurations"]) == {"main", str(b)}
    assert rep["fitted"]["heat_transfer.external_C"] == pytest.approx(8.0, rel=1e-3)
    # the 17-volume mesh: one level finer says how far from converged it is
    d = rep["discretisation"]
    assert d["volumes"] == 17 and d["exceeds"] and set(d["error_K"]) == {"T_top"}
    with pytest.raises(ConfigError, match="--also"):
        _cli([str(a), "--measured", str(fa), "--also", "nofile", "--fit", "heat_transfer.external_C"])
