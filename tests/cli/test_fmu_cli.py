"""`fvthermal fmu`: bad output names are refused before anything is built (exit 2, one line); with the extra
it writes the FMU and lists its variables."""

import pytest

from fvthermal.cli import main


def test_fmu_refuses_a_bad_out_in_one_line(tmp_path, capsys):
    assert main(["fmu", "--out", str(tmp_path / "damper.zip")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and ".fmu" in err
    existing = tmp_path / "old.fmu"
    existing.write_bytes(b"x")
    assert main(["fmu", "--out", str(existing)]) == 2
    assert "--force" in capsys.readouterr().err and existing.read_bytes() == b"x"


def test_fmu_writes_the_fmu_and_lists_its_variables(tmp_path, capsys):
    pytest.importorskip("pythonfmu")
    out = tmp_path / "d.fmu"
    assert main(["fmu", "--rod", "6", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert out.is_file() and "FMI 2.0 co-simulation FMU written" in text
    for name in ("x_m [m]", "v_m_s [m/s]", "F_N [N]", "T_amb_K [K]", "air_speed_m_s [m/s]", "T_top_K [K]",
                 "oil_mean_K [K]", "power_W [W]", "force_factor [1]", "gas_pressure_Pa [Pa]", "ledger_residual [1]",
                 "T_initial_K [K]", "window_s [s]"):
        assert name in text
    import json
    import zipfile

    with zipfile.ZipFile(out) as z:
        tree = json.loads(z.read("resources/fvthermal_config.json"))["tree"]
    assert tree["subdivision"]["rod"] == 6  # the options travel into the FMU
