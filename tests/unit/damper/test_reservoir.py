"""The oil's volume, the free surface and the gas (issue 23): reservoir.csv and the summary's ``reservoir``.

The oil's mass is fixed, so at a uniform temperature T its volume is m/rho(T) exactly; the free surface rises by
the excess over the reserve area and the gas loses that volume; the pressure is the ideal gas's m R T / V and the
gas force (p - p_atm) A_r (docs/model.md §3, §5).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from fvthermal.damper.expansion import RESERVOIR_COLUMNS, reservoir_state
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.damper.signal import P_ATM
from fvthermal.results import write_damper_result

SMALL = {"subdivision.rod": 3, "subdivision.pressure_tube": 1, "subdivision.reserve_tube": 3, "subdivision.rod_guide": 2}


@pytest.fixture(scope="module")
def expanding(ref_cfg):
    return build_model(ref_cfg.with_overrides(**{"oil.thermal_expansion": True, **SMALL}))


def _uniform(model, T):
    return np.full((1, len(model.volume_names)), float(T))


def _oil_mass(model):
    return sum(model.network.volumes[f.name].mass0 for f in model.compiler.liquids)


@pytest.mark.parametrize("T", [300.0, 350.0, 420.0])
def test_the_oil_volume_is_its_mass_over_rho_of_T(expanding, T):
    st = reservoir_state(expanding, _uniform(expanding, T))
    rho = float(expanding.oil.density(T, check=False))
    assert st["oil_volume_m3"][0] == pytest.approx(_oil_mass(expanding) / rho, rel=1e-12)


def test_the_level_rises_and_the_gas_shrinks_by_the_expansion(expanding):
    c = expanding.compiler
    T0 = c.T_ini
    a, b = reservoir_state(expanding, _uniform(expanding, T0)), reservoir_state(expanding, _uniform(expanding, T0 + 60.0))
    dV = b["oil_volume_m3"][0] - a["oil_volume_m3"][0]
    assert dV > 0
    area = c.expansion["area"]
    assert b["oil_level_m"][0] - a["oil_level_m"][0] == pytest.approx(dV / area, rel=1e-9)
    assert a["gas_volume_m3"][0] - b["gas_volume_m3"][0] == pytest.approx(dV * c.gas.area / area, rel=1e-9)
    # the ideal gas of the fill mass, and its force on the rod
    _, R, _, m = c.gas_props
    p = m * R * (T0 + 60.0) / b["gas_volume_m3"][0]
    assert b["gas_pressure_Pa"][0] == pytest.approx(p, rel=1e-12)
    A_r = math.pi * expanding.config.get("geometry.rod.d_m") ** 2 / 4
    assert b["gas_force_N"][0] == pytest.approx((p - P_ATM) * A_r, rel=1e-12)
    # over the stroke the rod in raises the level and compresses the gas further
    assert b["oil_level_max_m"][0] > b["oil_level_m"][0] and b["gas_pressure_max_Pa"][0] > b["gas_pressure_Pa"][0]


def test_without_expansion_the_level_and_the_gas_volume_stay(ref_cfg):
    m = build_model(ref_cfg.with_overrides(**SMALL))
    a, b = reservoir_state(m, _uniform(m, 300.0)), reservoir_state(m, _uniform(m, 380.0))
    assert b["oil_level_m"][0] == a["oil_level_m"][0] and b["gas_volume_m3"][0] == a["gas_volume_m3"][0]
    assert b["oil_volume_m3"][0] > a["oil_volume_m3"][0]  # m/rho(T): reported even where the paper fixes the level
    assert b["gas_pressure_Pa"][0] / a["gas_pressure_Pa"][0] == pytest.approx(380.0 / 300.0, rel=1e-12)


def test_the_result_folder_has_the_reservoir_history_and_the_summary(short_cfg, tmp_path):
    res = run_model(build_model(short_cfg(120.0, 30.0, **{"oil.thermal_expansion": True})))
    out = write_damper_result(tmp_path / "r", res)
    head, *rows = (out / "reservoir.csv").read_text().splitlines()
    assert head.split(",") == ["time_s", *[c for c in RESERVOIR_COLUMNS if c in head]]
    assert set(RESERVOIR_COLUMNS) <= set(head.split(","))
    assert len(rows) == len(res.solution.t)
    s = json.loads((out / "summary.json").read_text())["reservoir"]
    hist = res.reservoir_history()
    assert s["final"]["oil_level_m"] == pytest.approx(float(hist["oil_level_m"][-1]))
    assert s["peak"]["gas_pressure_max_Pa"] == pytest.approx(float(np.max(hist["gas_pressure_max_Pa"])))
    assert s["peak"]["gas_volume_min_m3"] == pytest.approx(float(np.min(hist["gas_volume_min_m3"])))
    # heating: the level ends above where it started
    assert hist["oil_level_m"][-1] > hist["oil_level_m"][0]


def test_a_monotube_reports_its_floating_piston_moving_down(ref_cfg):
    m = build_model(ref_cfg.with_overrides(layout="monotube", **{"oil.thermal_expansion": True, "subdivision.rod": 3}))
    c = m.compiler
    a, b = reservoir_state(m, _uniform(m, c.T_ini)), reservoir_state(m, _uniform(m, c.T_ini + 60.0))
    dV = b["oil_volume_m3"][0] - a["oil_volume_m3"][0]
    assert c.expansion["sign"] < 0  # the oil lies above the gas, behind the floating piston
    assert b["oil_level_m"][0] - a["oil_level_m"][0] == pytest.approx(-dV / c.expansion["area"], rel=1e-9)
    assert a["gas_volume_m3"][0] - b["gas_volume_m3"][0] == pytest.approx(dV * c.gas.area / c.expansion["area"], rel=1e-9)
