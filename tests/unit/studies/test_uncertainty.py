"""Uncertainty bands (issue 15): the linearised band agrees with the sampled band for a small, near-linear spread."""

import numpy as np
import pytest

from fvthermal.errors import ConfigError
from fvthermal.studies.params import parse_params
from fvthermal.studies.uncertainty import Z95, as_json, propagate, write_bands_csv


def _compare(a, b, tol):
    """Largest deviation of a's band (and mean) from b's, as a fraction of b's band width, over the history."""
    worst = 0.0
    for p in b["probes"]:
        w = np.asarray(b["probes"][p]["p95_K"]) - np.asarray(b["probes"][p]["p05_K"])
        ok = w > 0.2 * w.max()  # leave out t = 0, where every sample starts at the same temperature
        assert ok.sum() >= 5
        for q in ("p05_K", "p95_K", "mean_K"):
            d = np.abs(np.asarray(a["probes"][p][q]) - np.asarray(b["probes"][p][q]))[ok] / w[ok]
            worst = max(worst, float(d.max()))
    assert worst < tol, worst
    return worst


# The sampled 5 % and 95 % quantiles carry a sampling error: in the normal's tail a stratum of a 32-point
# Latin hypercube spans ~0.3 sigma, so the sampled band is expected within ~10 % of its width.
@pytest.mark.parametrize("spec, samples", [("oil.nu40_cSt=normal(15,0.3)", 32),                    # normal: the analytic band
                                           ("heat_transfer.fan_air_speed_m_s=uniform(2.9,3.1)", 16)])  # uniform: sampled linear model
def test_linearised_band_agrees_with_the_sampled_band(short_cfg, spec, samples):
    ps = parse_params([spec])
    lin = propagate(short_cfg, ps, method="linear", jobs=1)
    lhs = propagate(short_cfg, ps, method="lhs", samples=samples, seed=1, jobs=1)
    assert lin["runs"] == 3 and lhs["samples"] == samples and not lhs["failed"]
    _compare(lhs, lin, tol=0.1)
    for p, f in lin["final"].items():
        assert f["p05_K"] < f["mean_K"] < f["p95_K"]
        if ps[0].dist == "normal":  # the linearised normal band is mean -/+ 1.645 sigma
            assert np.isclose(f["p95_K"] - f["mean_K"], Z95 * f["std_K"], rtol=1e-12)
        # the sampled standard deviation agrees with sum (S sigma)^2 within the sampling error
        assert abs(lhs["final"][p]["std_K"] - f["std_K"]) < 0.1 * f["std_K"]


def test_the_ranking_names_the_input_that_drives_the_band(short_cfg):
    ps = parse_params(["heat_transfer.fan_air_speed_m_s=uniform(2.95,3.05)", "oil.nu40_cSt=normal(15,0.3)"])
    lin = propagate(short_cfg, ps, method="linear", jobs=1)
    lhs = propagate(short_cfg, ps, method="lhs", samples=16, seed=2, jobs=1)
    for res in (lin, lhs):
        assert res["ranking_overall"][0]["key"] == "oil.nu40_cSt"
        for p, rows in res["ranking"].items():
            assert rows[0]["key"] == "oil.nu40_cSt" and abs(sum(r["share"] for r in rows) - 1.0) < 1e-12
    # the linear model's shares are its variance fractions; the regression's R^2 says the response is linear
    assert min(lhs["regression_r2"].values()) > 0.95
    for p in lin["ranking"]:
        share = {r["key"]: r["share"] for r in lin["ranking"][p]}
        assert abs(share["oil.nu40_cSt"] - {r["key"]: r["share"] for r in lhs["ranking"][p]}["oil.nu40_cSt"]) < 0.1


def test_outputs_and_bad_input(short_cfg, tmp_path):
    ps = parse_params(["oil.nu40_cSt=normal(15,0.3)"])
    res = propagate(short_cfg, ps, method="linear", jobs=1)
    write_bands_csv(res, tmp_path / "bands.csv")
    lines = (tmp_path / "bands.csv").read_text().splitlines()
    assert lines[0].startswith("time_s,T_top_mean_K,T_top_p05_K,T_top_p95_K") and len(lines) == len(res["t_s"]) + 1
    assert isinstance(as_json(res)["probes"]["T_top"]["mean_K"], list)
    with pytest.raises(ConfigError, match="distributions"):
        propagate(short_cfg, parse_params(["oil.nu40_cSt=10,20"]))
    with pytest.raises(ConfigError, match="--method"):
        propagate(short_cfg, ps, method="mc")
    with pytest.raises(ConfigError, match="--samples"):
        propagate(short_cfg, ps, samples=1)


def test_the_same_band_on_a_dask_cluster(short_cfg):
    distributed = pytest.importorskip("dask.distributed")
    ps = parse_params(["oil.nu40_cSt=normal(15,0.3)"])
    local = propagate(short_cfg, ps, method="linear", jobs=1)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        remote = propagate(short_cfg, ps, method="linear", scheduler=cluster.scheduler_address)
    for p in local["probes"]:
        for q in ("mean_K", "p05_K", "p95_K"):
            assert np.array_equal(local["probes"][p][q], remote["probes"][p][q])
