"""Heat through a clamp whose machine is a mass (``kind = "mass"``) is reported like any other clamp's: in
``clamps_J``, in the run's ``Energy:`` lines and in ``compare-clamps``; the damper's stored energy apart from the
machine's. And ``--error-estimate`` names the volume of its maximum and the probes' errors."""

import json
import re

import pytest

from fvthermal import cli

ROD_TOP = """
[[clamp]]
name = "rod_top"
target = "rod"
position_m = 0.3875
contact_length_m = 0.025
contact_conductance_W_m2K = 3000.0
fixture = {{length_m = 0.1, area_m2 = 1e-3, conductivity_W_mK = 45.0}}
machine = {machine}
"""


def _cfg(tmp_path, machine, name="c.toml"):
    p = tmp_path / name
    p.write_text(ROD_TOP.format(machine=machine))
    return p


def _json(capsys, *argv):
    rc = cli.main(list(argv))
    cap = capsys.readouterr()
    assert rc == 0, cap.err
    return json.loads(cap.out)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The same 1200 s test with the rod-top clamp to three machines (computed once)."""
    tmp = tmp_path_factory.mktemp("clampE")
    out = {}
    mp = pytest.MonkeyPatch()
    import io
    import sys

    for key, machine in (("boundary", '{kind = "boundary"}'),
                         ("mass_store", '{kind = "mass", heat_capacity_J_K = 2000.0, hA_room_W_K = 0.0}'),
                         # 1e9 J/K stays at ambient (1e-6 K); 1e12 made C T ~ 3e14 J, whose round-off broke the 1e-6 ledger
                         ("mass_huge", '{kind = "mass", heat_capacity_J_K = 1e9, hA_room_W_K = 0.0}'),
                         ("mass_room", '{kind = "mass", heat_capacity_J_K = 2000.0, hA_room_W_K = 2.0}')):
        buf = io.StringIO()
        mp.setattr(sys, "stdout", buf)
        try:
            rc = cli.main(["run", str(_cfg(tmp, machine, f"{key}.toml")), "--json", "--quiet", "--duration", "1200",
                           "--out", str(tmp / key)])
        finally:
            mp.undo()
        assert rc == 0
        out[key] = json.loads(buf.getvalue())
    return out


def test_mass_machine_heat_is_in_clamps_J(runs):
    e = runs["mass_store"]["energy"]
    assert set(e["clamps_J"]) == {"clamp.rod_top"}
    q = e["clamps_J"]["clamp.rod_top"]
    assert q > 100.0  # a warm rod gives heat to the clamp
    # nothing leaves the machine (hA_room = 0): all of it is stored there (trapezoidal rule over 60 s outputs)
    assert e["machines_stored_J"]["clamp.rod_top.machine"] == pytest.approx(q, rel=2e-3)
    assert e["damper_stored_J"] + e["machines_stored_J"]["clamp.rod_top.machine"] == pytest.approx(e["stored_J"], rel=1e-12)


def test_a_huge_mass_machine_takes_the_heat_a_boundary_machine_takes(runs):
    """A machine of enormous heat capacity stays at ambient: the same heat as a sink at ambient."""
    q_b = runs["boundary"]["energy"]["clamps_J"]["clamp.rod_top"]
    q_m = runs["mass_huge"]["energy"]["clamps_J"]["clamp.rod_top"]
    assert q_b == pytest.approx(runs["boundary"]["energy"]["boundaries_J"]["clamp.rod_top"], rel=1e-15)
    assert q_m == pytest.approx(q_b, rel=2e-3)


def test_mass_machine_with_room_loss_balances(runs):
    """Heat through the clamp = heat the machine stored + heat it gave the room (a part of 'amb')."""
    e = runs["mass_room"]["energy"]
    q = e["clamps_J"]["clamp.rod_top"]
    stored = e["machines_stored_J"]["clamp.rod_top.machine"]
    assert 0 < stored < q
    e0 = runs["mass_store"]["energy"]
    assert e["boundaries_J"]["amb"] > e0["boundaries_J"]["amb"]  # the room's share is in amb


def test_run_energy_line_shows_the_mass_clamp_and_the_machine_apart(tmp_path, capsys):
    cfg = _cfg(tmp_path, '{kind = "mass", heat_capacity_J_K = 2000.0, hA_room_W_K = 0.0}')
    rc = cli.main(["run", str(cfg), "--quiet", "--duration", "600", "--out", str(tmp_path / "r")])
    out = capsys.readouterr().out
    assert rc == 0
    m = re.search(r"^Energy: input [\d.]+ kJ, stored ([\d.]+) kJ \(damper ([\d.]+) kJ, test machine ([\d.]+) kJ\)", out, re.M)
    assert m, out
    assert float(m.group(2)) + float(m.group(3)) == pytest.approx(float(m.group(1)), abs=0.11)
    assert re.search(r"^Heat through the clamps: clamp\.rod_top [\d.]+ kJ$", out, re.M), out


def test_compare_clamps_reports_the_mass_clamp(tmp_path, capsys):
    cfg = _cfg(tmp_path, '{kind = "mass", heat_capacity_J_K = 2000.0, hA_room_W_K = 0.0}')
    rep = _json(capsys, "compare-clamps", str(cfg), "--json", "--duration", "600")
    assert set(rep["clamps_J"]) == {"clamp.rod_top"}
    assert rep["clamps_J"]["clamp.rod_top"] > 0
    assert rep["clamps_mean_W"]["clamp.rod_top"] == pytest.approx(rep["clamps_J"]["clamp.rod_top"] / 600.0)
    rc = cli.main(["compare-clamps", str(cfg), "--duration", "600", "--quiet"])
    out = capsys.readouterr().out
    assert rc == 0 and re.search(r"heat through clamp\.rod_top: [\d.]+ kJ \(mean [\d.]+ W\)", out), out


# ------------------------------------------------------------------------------------------ --error-estimate
def test_error_estimate_names_the_volume_and_the_probes(tmp_path, capsys):
    rc = cli.main(["run", "--quiet", "--duration", "600", "--error-estimate", "--out", str(tmp_path / "b")])
    out = capsys.readouterr().out
    assert rc == 0
    s = json.loads((tmp_path / "b" / "summary.json").read_text())  # the same summary as --json
    est = s["averaging_error_K"]
    assert est["max_volume"] in s["volumes"]
    assert set(est["probes"]) == set(s["probes_K"])
    assert all(0 <= v <= est["max_abs"] + 1e-12 for v in est["probes"].values())
    line = next(ln for ln in out.splitlines() if ln.startswith("Averaging error estimate"))
    assert f"max {est['max_abs']:.3f} K in volume {est['max_volume']}" in line
    for p, v in est["probes"].items():
        assert f"{p} {v:.3f} K" in line, line


@pytest.mark.parametrize("solver", ["explicit", "implicit", "bdf", "periodic-steady"])
def test_error_estimate_is_refused_on_other_solvers(tmp_path, capsys, solver):
    rc = cli.main(["run", "--solver", solver, "--error-estimate", "--out", str(tmp_path / "x")])
    cap = capsys.readouterr()
    assert rc == 2 and cap.out == ""
    assert "--error-estimate" in cap.err and "periodic" in cap.err and len(cap.err.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()
