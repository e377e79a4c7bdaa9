"""The study commands through the CLI: sweep, uncertainty, limit; bad input exits 2 with one line."""

import json

import pytest

from fvthermal.cli import main

SHORT = ["--duration", "300"]


def _err_line(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fvthermal: error:"), err
    return err[0]


def test_sweep_cli_json_and_resume(tmp_path, capsys):
    out = tmp_path / "sw"
    args = ["sweep", "--param", "heat_transfer.fan_air_speed_m_s=0:6:2", *SHORT, "--jobs", "1", "--out", str(out), "--json"]
    assert main(args + ["--stop-after", "1"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert (s["ok"], s["pending"]) == (1, 1)
    assert main(args + ["--resume"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["complete"] and s["ok"] == 2 and (out / "sweep.csv").is_file()
    assert main(["sweep", "--param", "heat_transfer.fan_air_speed_m_s=0:6:2", *SHORT, "--jobs", "1", "--out", str(out)]) == 2
    assert "--resume" in _err_line(capsys)


def test_sweep_cli_table_and_a_failed_point(tmp_path, capsys):
    rc = main(["sweep", "--param", "geometry.rod.d_m=0.022,0.05", *SHORT, "--jobs", "1", "--out", str(tmp_path / "f")])
    text = capsys.readouterr().out
    assert rc == 1  # a point failed; the others are in the table
    assert "1 of 2 points ok, 1 failed" in text and "geometry.rod.d_m" in text and "T_top [°C]" in text


@pytest.mark.parametrize("param, words", [
    ("geometry.rod.diameter=0.02", "geometry.rod.diameter"),
    ("heat_transfer.fan_air_speed_m_s=0:5:0", "no values"),
    ("heat_transfer.internal_C=normal(0.023,-0.1)", "sigma"),
    ("heat_transfer.internal_C=uniform(1,1)", "lo < hi"),
])
def test_bad_params_exit_2_with_one_line(param, words, tmp_path, capsys):
    out = tmp_path / "bad"
    assert main(["sweep", "--param", param, "--lhs", "2", "--out", str(out)]) == 2
    assert words in _err_line(capsys)
    assert not out.exists()


def test_unreachable_scheduler_exits_2_and_starts_nothing(tmp_path, capsys):
    pytest.importorskip("dask.distributed")
    out = tmp_path / "s"
    assert main(["sweep", "--param", "heat_transfer.fan_air_speed_m_s=0,1", "--scheduler", "tcp://127.0.0.1:9",
                 "--connect-timeout", "1", "--out", str(out)]) == 2
    assert "unreachable" in _err_line(capsys) and not out.exists()


def test_uncertainty_cli_writes_bands_and_plot(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    out = tmp_path / "u"
    assert main(["uncertainty", "--param", "oil.nu40_cSt=normal(15,0.5)", "--method", "linear", *SHORT, "--jobs", "1",
                 "--out", str(out), "--plot", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["method"] == "linear" and doc["ranking_overall"][0]["key"] == "oil.nu40_cSt"
    assert (out / "uncertainty.png").stat().st_size > 1000 and (out / "bands.csv").is_file()
    assert main(["uncertainty", "--param", "oil.nu40_cSt=15,16", "--out", str(tmp_path / "u2")]) == 2
    assert "distributions" in _err_line(capsys)


def test_limit_cli(capsys):
    assert main(["limit", "--limit", "seal=rod_guide:373.15", "--scale", "amplitude", "--no-crossing", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["binding"] == "seal" and 0 <= doc["margin_K"] <= doc["tol_K"]
    assert main(["limit", "--limit", "seal=seal_lip:373.15"]) == 2
    assert "seal_lip" in _err_line(capsys)
    assert main(["limit", "--limit", "seal=rod_guide"]) == 2
    assert "NAME=PART:MAX_K" in _err_line(capsys)
