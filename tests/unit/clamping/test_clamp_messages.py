"""Clamp messages read in the terms of the ``[[clamp]]`` table: one line, the key as written, its value, the range."""

import pytest

from clamping import ClampError, clamp_from_dict, clamps_from_dicts, validate_clamps


def _table(**over):
    t = {"name": "rod_top", "target": "rod", "position_m": 0.3875, "contact_length_m": 0.025,
         "fixture": {"length_m": 0.1, "area_m2": 1e-3, "conductivity_W_mK": 45.0}, "machine": {"kind": "boundary"}}
    for k, v in over.items():
        if "." in k:
            a, b = k.split(".")
            t[a] = {**t[a], b: v}
        else:
            t[k] = v
    return t


@pytest.mark.parametrize("over,expected", [
    ({"fixture.length_m": -0.1}, "clamp 'rod_top': fixture.length_m = -0.1 m; allowed: finite and > 0 m"),
    ({"fixture.area_m2": 0.0}, "clamp 'rod_top': fixture.area_m2 = 0.0 m²; allowed: finite and > 0 m²"),
    ({"fixture.conductivity_W_mK": -1.0}, "clamp 'rod_top': fixture.conductivity_W_mK = -1.0 W/m K; allowed"),
    ({"machine": {"kind": "mass", "heat_capacity_J_K": -1, "hA_room_W_K": 1.0}},
     "clamp 'rod_top': machine.heat_capacity_J_K = -1 J/K; allowed: finite and > 0 J/K"),
    ({"machine": {"kind": "mass", "heat_capacity_J_K": 10.0, "hA_room_W_K": -2.0}},
     "clamp 'rod_top': machine.hA_room_W_K = -2.0 W/K; allowed: finite and >= 0 W/K"),
    ({"contact_length_m": 0.0}, "clamp 'rod_top': contact_length_m = 0.0 m; allowed: finite and > 0 m"),
    ({"contact_conductance_W_m2K": -5.0}, "clamp 'rod_top': contact_conductance_W_m2K = -5.0 W/m²K; allowed"),
    ({"position_m": 0.001}, "clamp 'rod_top': position_m = 0.001 m with contact_length_m = 0.025 m"),
])
def test_value_errors_name_the_table_key(over, expected):
    with pytest.raises(ClampError) as err:
        clamp_from_dict(_table(**over))
    msg = str(err.value)
    assert msg.startswith(expected), msg
    assert "\n" not in msg
    assert "fixture: fixture" not in msg and "clamp 'rod_top': clamp" not in msg


def test_a_contact_outside_its_part_states_the_allowed_positions():
    clamps = clamps_from_dicts([_table(position_m=5.0)])
    with pytest.raises(ClampError) as err:
        validate_clamps(clamps, {"rod": (0.0, 0.4)})
    msg = str(err.value)
    assert msg == ("clamp 'rod_top': position_m = 5 m with contact_length_m = 0.025 m puts the contact at "
                   "[4.9875, 5.0125] m, outside the 'rod' part's extent [0, 0.4] m; "
                   "allowed: 0.0125 <= position_m <= 0.3875 m")


def test_several_problems_are_one_line_without_a_header():
    clamps = clamps_from_dicts([_table(position_m=5.0), _table(name="b", position_m=0.3875)])
    with pytest.raises(ClampError) as err:
        validate_clamps(clamps + clamps[1:], {"rod": (0.0, 0.4)})
    msg = str(err.value)
    assert "\n" not in msg and "invalid clamps" not in msg
    assert "'b' is used 2 times" in msg and "clamp 'rod_top': position_m = 5 m" in msg
