"""The FMU's model without the FMI layer (fvthermal.fmu.DamperCoSim; no extra needed): the work of the
communication steps reaches the thermal model exactly, the ledger closes, the inputs T_amb and air speed act,
any layout works."""

import numpy as np
import pytest

from fvthermal.damper.config import load_config
from fvthermal.damper.model import make_excitation
from fvthermal.errors import ConfigError
from fvthermal.fmu import DamperCoSim


@pytest.fixture(scope="module")
def wave():
    ex = make_excitation(load_config(None))
    t = np.arange(1500) * 0.01
    return ex.x(t).tolist(), ex.v(t).tolist()


def test_a_prescribed_force_delivers_exactly_its_work(wave):
    """force_input: the heat the damper receives over the advanced thermal steps is sum(F v h) of the
    communication steps they cover (the road's coupling keeps each step's work), to round-off."""
    x, v = wave
    s = DamperCoSim(load_config(None), 0.01, window_s=2.0, force_input=True)
    c = 800.0  # N s/m: a linear host damper
    for xk, vk in zip(x, v):
        s.step(xk, vk, c * vk)
    k = s.corner.k  # thermal steps advanced (m = 1 at 10 ms: one per communication step)
    assert s.m == 1 and k > 1000
    expected = c * float(np.sum(np.asarray(v[:k]) ** 2)) * 0.01  # left-point F v h of those steps
    received = sum(val for name, val in s.corner.sources.items() if name.startswith("power:"))
    assert received == pytest.approx(expected, rel=1e-9)
    assert abs(s.out["ledger_residual"]) < 1e-12
    assert s.out["oil_mean_K"] > 298.15 + 0.3


def test_a_warm_ambient_heats_a_damper_at_rest_and_the_air_speed_switches_the_network():
    s = DamperCoSim(load_config(None), 0.01, window_s=2.0)
    for k in range(3000):
        s.step(0.0, 0.0, 0.0, 330.0, 3.0 if k >= 1000 else 0.0)
    assert s.power == 0.0
    assert all(298.15 < s.out[f"{p}_K"] < 330.0 for p in ("T_top", "T_int", "T_low", "T_rod"))
    assert abs(s.out["ledger_residual"]) < 1e-12  # the heat from the ambient is stored, nothing else
    assert sorted(s._models) == [0.0, 3.0] and s._air_q == 3.0
    with pytest.raises(ConfigError, match="air_speed_m_s"):
        s.step(0.0, 0.0, 0.0, 330.0, -1.0)
        for _ in range(400):
            s.step(0.0, 0.0, 0.0, 330.0, -1.0)


def test_a_monotube_runs_through_the_same_coupling(wave):
    x, v = wave
    cfg = load_config(None).with_overrides(layout="monotube")
    s = DamperCoSim(cfg, 0.01, window_s=2.0)
    for xk, vk in zip(x, v):
        s.step(0.5 * xk, 0.5 * vk)
    assert set(s.out) >= {"T_top_K", "T_rod_K", "oil_mean_K", "force_factor", "ledger_residual"}
    assert s.out["oil_mean_K"] > 298.15 and abs(s.out["ledger_residual"]) < 1e-12
    assert 0.5 < s.out["force_factor"] < 1.0  # warmer oil: less force (the fade)
    assert s.gas_pressure() > 1e5


def test_the_outputs_lag_the_host_by_at_most_a_window_and_two_seconds(wave):
    x, v = wave
    s = DamperCoSim(load_config(None), 0.01)  # the default 5-s window
    lags = []
    for k, (xk, vk) in enumerate(zip(x, v)):
        s.step(xk, vk)
        lags.append((k + 1) * 0.01 - s.thermal_time)
    assert s.thermal_time > 0 and max(lags) <= s.window_s + 2.0 + 1e-9
