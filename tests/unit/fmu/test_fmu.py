"""The damper FMU (issue 21) through a real FMI client, FMPy: validation, the match with ``fvthermal run`` on a
recorded signal of the same motion, two instances in one process. Skipped without the ``fmu`` extra."""

import gc
import math
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from fvthermal.fmu import INPUTS, OUTPUTS, PARAMETERS, variable_table

CONTRACT_INPUTS = ["x_m", "v_m_s", "F_N", "T_amb_K", "air_speed_m_s"]
CONTRACT_OUTPUTS = ["oil_mean_K", "power_W", "force_factor", "gas_pressure_Pa", "ledger_residual"]
CONTRACT_PARAMETERS = ["T_initial_K", "window_s"]


def test_the_variable_names_are_the_issue_contract():
    assert list(INPUTS) == CONTRACT_INPUTS
    assert set(CONTRACT_OUTPUTS) <= set(OUTPUTS)
    assert set(CONTRACT_PARAMETERS) <= set(PARAMETERS)
    names = [r[0] for r in variable_table(["T_top", "T_rod"])]
    assert "T_top_K" in names and "T_rod_K" in names
    assert all(r[2] and r[3] for r in variable_table(["T_top"]))  # a unit and a description each


@pytest.fixture(autouse=True)
def _collect_freed_instances():
    """Collect each test's freed FMU instances while the process is alive: left to the interpreter's shutdown,
    that collection meets pythonfmu 0.7.0's wrapper half torn down and corrupts the heap (examples/fmu_drive.py)."""
    yield
    gc.collect()


@pytest.fixture(scope="module")
def fmu_file(tmp_path_factory):
    pytest.importorskip("pythonfmu")
    pytest.importorskip("fmpy")
    from fvthermal.damper.config import load_config
    from fvthermal.fmu import build_fmu

    return str(build_fmu(load_config(None), tmp_path_factory.mktemp("fmu") / "damper.fmu"))


def test_fmpy_validates_it_and_every_variable_has_a_unit_and_a_description(fmu_file):
    from fmpy.validation import validate_fmu

    assert validate_fmu(fmu_file) == []
    with zipfile.ZipFile(fmu_file) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
        names = set(z.namelist())
    assert "resources/fvthermal_config.json" in names
    units = {u.get("name") for u in root.iter("Unit")}
    seen = {}
    for v in root.iter("ScalarVariable"):
        assert v.get("description"), v.get("name")
        real = v.find("Real")
        if real is not None:
            assert real.get("unit") in units, v.get("name")
        seen[v.get("name")] = v.get("causality")
    for n in CONTRACT_INPUTS:
        assert seen[n] == "input"
    for n in CONTRACT_OUTPUTS + ["T_top_K", "T_int_K", "T_low_K", "T_rod_K"]:
        assert seen[n] == "output"
    for n in CONTRACT_PARAMETERS:
        assert seen[n] == "parameter"


def _wave(cfg, t):
    from fvthermal.damper.model import make_excitation

    ex = make_excitation(cfg)
    return ex.x(t), ex.v(t)


def test_simulate_fmu_reproduces_fvthermal_run_on_the_recorded_wave(fmu_file, tmp_path):
    """FMPy drives the FMU with the thermal stability test wave (x, v at 10 ms communication steps); `fvthermal
    run` (run_model, the command's solver dispatch) gets the same motion as a recorded signal (test.signal_csv,
    2 ms samples). Every probe agrees within 0.05 K at every time the FMU reports (thermal_time_s), over 120 s
    in which the probes rise by 2-7 K; the FMU's energy ledger closes."""
    import fmpy

    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model
    from fvthermal.damper.run import run_model

    cfg = load_config(None)
    T, h = 120.0, 0.01
    ts = np.arange(0.0, T + 1e-9, 0.002)
    csv = tmp_path / "wave.csv"
    csv.write_text("time_s,x_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(ts, _wave(cfg, ts)[0])))
    res = run_model(build_model(cfg.with_overrides(**{"test.signal_csv": str(csv), "test.duration_s": T})),
                    output_interval=0.5)
    assert res.solver == "windowed"
    t = np.arange(0.0, T + h / 2, h)
    x, v = _wave(cfg, t)
    sig = np.zeros(len(t), dtype=[("time", float), ("x_m", float), ("v_m_s", float), ("F_N", float),
                                  ("T_amb_K", float), ("air_speed_m_s", float)])
    sig["time"], sig["x_m"], sig["v_m_s"], sig["T_amb_K"] = t, x, v, cfg.get("test.ambient_K")
    probes = list(res.probe_history_K)
    r = fmpy.simulate_fmu(fmu_file, start_time=0.0, stop_time=T, output_interval=h, input=sig,
                          start_values={"window_s": 2.0},
                          output=["thermal_time_s", "ledger_residual", "power_W"] + [p + "_K" for p in probes])
    tt = r["thermal_time_s"]
    assert tt[-1] > T - 5.0
    assert abs(np.mean(r["power_W"][1:]) - res.summary()["energy"]["input_J"] / T) < 0.01 * res.summary()["energy"]["input_J"] / T
    for p in probes:
        hist = res.probe_history_K[p]
        assert hist[-1] - hist[0] > 1.0, p  # a comparison that means something
        ref = np.interp(tt, res.solution.t, hist)
        assert np.max(np.abs(r[p + "_K"] - ref)) < 0.05, p
    assert np.max(np.abs(r["ledger_residual"])) < 1e-9


def test_two_instances_in_one_process_run_independently(fmu_file):
    """Two instances of the FMU side by side, stepped alternately: one driven with the wave heats up, the other
    at rest stays at its own initial temperature exactly; a third with the same input as the first gives the
    first's outputs exactly (no shared state)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    from fvthermal.damper.config import load_config

    md = read_model_description(fmu_file)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    d = extract(fmu_file)
    h, n = 0.01, 1500
    x, v = _wave(load_config(None), np.arange(n) * h)
    insts = []
    for name, T0 in (("a", 298.15), ("b", 310.0), ("c", 298.15)):
        f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.setReal([vr["T_initial_K"], vr["window_s"]], [T0, 2.0])
        f.exitInitializationMode()
        insts.append(f)
    outs = [vr[k] for k in ("T_top_K", "T_rod_K", "oil_mean_K", "ledger_residual")]
    try:
        for k in range(n):
            for f, moving in zip(insts, (True, False, True)):
                f.setReal([vr["x_m"], vr["v_m_s"]], [float(x[k]), float(v[k])] if moving else [0.0, 0.0])
                f.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)  # raises on an error status
        a, b, c = (f.getReal(outs) for f in insts)
    finally:
        for f in insts:
            f.terminate()
            f.freeInstance()
    assert a[2] > 298.15 + 1.0  # the driven oil heats
    assert a == c
    # at rest the damper only exchanges heat with the 298.15 K ambient: it cools from 310 K, slowly
    assert 300.0 < b[2] < 310.0 and 300.0 < b[1] < 310.0
    assert b[2] < 310.0 and b[0] != a[0]
    assert all(math.isfinite(q) for q in a + b)


def test_thermal_time_follows_the_hosts_clock(fmu_file):
    """An experiment that starts at t = 100 s: thermal_time_s is on the host's clock (the model's own starts at 0)."""
    import fmpy

    from fvthermal.damper.config import load_config

    t = np.arange(100.0, 108.0 + 1e-9, 0.01)
    x, v = _wave(load_config(None), t - 100.0)
    sig = np.zeros(len(t), dtype=[("time", float), ("x_m", float), ("v_m_s", float), ("F_N", float),
                                  ("T_amb_K", float), ("air_speed_m_s", float)])
    sig["time"], sig["x_m"], sig["v_m_s"], sig["T_amb_K"] = t, x, v, 298.15
    r = fmpy.simulate_fmu(fmu_file, start_time=100.0, stop_time=108.0, output_interval=0.01, input=sig,
                          start_values={"window_s": 2.0}, output=["thermal_time_s"])
    tt = r["thermal_time_s"]
    assert 104.0 < tt[-1] <= 108.0 and np.all(np.diff(tt[tt > 0]) >= 0)
