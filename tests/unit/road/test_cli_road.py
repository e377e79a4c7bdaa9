"""``fvthermal road``: the JSON contract, the table, the result folder, and one-line refusals of bad input."""

import json

import pytest

from fvthermal.cli import main


def test_road_json_contract(capsys, tmp_path):
    rc = main(["road", "--speed", "15", "--load", "0.75", "--mileage", "100000", "--duration", "4", "--road", "paper",
               "--seed", "3", "--json", "--quiet"])
    assert rc == 0
    s = json.loads(capsys.readouterr().out)
    assert [d["corner"] for d in s["dampers"]] == ["fl", "fr", "rl", "rr"]
    for d in s["dampers"]:
        assert set(d) >= {"corner", "mean_power_W", "work_J", "probes_K", "peak_probes_K"}
        assert set(d["probes_K"]) == {"T_top", "T_int", "T_low", "T_rod"}
        assert d["mean_power_W"] > 0
    for e in list(s["energy"]["dampers"].values()) + [s["energy"]["total"]]:
        assert set(e) >= {"work_J", "stored_body_J", "stored_fluid_J", "environment_J", "residual"}
        assert abs(e["residual"]) < 1e-9
    assert s["vehicle"]["k_percent"] == pytest.approx(91.5)
    assert s["vehicle"]["sprung_mass_kg"] == pytest.approx(1125.0)
    assert s["road"]["class"] == "paper" and s["road"]["harmonics"] == 100


def test_road_table_and_folder(capsys, tmp_path):
    out = tmp_path / "drive"
    rc = main(["road", "--duration", "2", "--road", "B", "--out", str(out), "--quiet"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "power [W]" in text and "rr" in text and "residual" in text
    assert (out / "COMPLETE").exists() and (out / "summary.json").exists()
    header = (out / "power.csv").read_text().splitlines()[0]
    assert header == "time_s,P_fl_W,P_fr_W,P_rl_W,P_rr_W"
    assert main(["road", "--duration", "2", "--out", str(out), "--quiet"]) == 2  # never replaced without --force
    assert "exists" in capsys.readouterr().err


@pytest.mark.parametrize("argv, needle", [
    (["--speed", "-5"], "--speed -5.0 m/s: allowed: a finite speed > 0"),
    (["--duration", "-1"], "--duration -1.0 s: allowed"),
    (["--load", "0"], "--load 0.0: allowed: 0 < load <= 1.5"),
    (["--load", "1.6"], "--load 1.6"),
    (["--mileage", "1.2e6"], "--mileage 1200000.0 km makes the degradation factor k"),
    (["--road", "Q"], "--road 'Q': unknown road class; allowed: A, B, C, D, E, F, G, H, paper"),
    (["--speed", "fast"], "--speed 'fast': allowed: a number"),
    (["--seed", "-1"], "--seed -1"),
    (["--corner", "xx=a.toml"], "--corner 'xx=a.toml'"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, needle):
    assert main(["road", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and len(err.splitlines()) == 1 and "Traceback" not in err


def test_bad_vehicle_file_refused(capsys, tmp_path):
    f = tmp_path / "car.toml"
    f.write_text("[vehicle]\nsprung_mass_kg = -1.0\n")
    assert main(["road", "--vehicle", str(f), "--duration", "1"]) == 2
    assert "vehicle.sprung_mass_kg = -1.0" in capsys.readouterr().err


def test_plot_and_vtk(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "drive"
    assert main(["road", "--duration", "2", "--plot", "--vtk", "--out", str(out), "--quiet"]) == 0
    for f in ("road.png", "power.png", "probes.png", "paraview/fl/damper.pvd", "paraview/rr/damper.pvd"):
        assert (out / f).stat().st_size > 0, f
