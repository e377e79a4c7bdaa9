"""Clamps from and to plain dicts (TOML [[clamp]] tables)."""

import tomllib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from clamping import (
    CLAMP_KEYS,
    Clamp,
    ClampError,
    FixturePath,
    MachineBoundary,
    MachineMass,
    clamp_from_dict,
    clamp_to_dict,
    clamps_from_dicts,
    reference_clamps,
)

FAST = settings(database=None, max_examples=100, deadline=None)

TOML = """
[[clamp]]
name = "rod_top"
target = "rod"
position_m = 0.3875
contact_length_m = 0.025
contact_conductance_W_m2K = 3000.0
fixture = {length_m = 0.1, area_m2 = 1e-3, conductivity_W_mK = 45.0, name = "load_cell_adapter"}
machine = {kind = "boundary"}

[[clamp]]
name = "base"
target = "base"
fixture = {length_m = 0.08, area_m2 = 1.5e-3, conductivity_W_mK = 45.0, name = "actuator_bracket"}
machine = {kind = "mass", heat_capacity_J_K = 2170.0, hA_room_W_K = 0.52}
"""

ROD = {
    "name": "rod_top",
    "target": "rod",
    "position_m": 0.3875,
    "contact_length_m": 0.025,
    "fixture": {"length_m": 0.1, "area_m2": 1e-3, "conductivity_W_mK": 45.0},
}


def test_toml_clamp_tables():
    rod_top, base = clamps_from_dicts(tomllib.loads(TOML)["clamp"])
    assert rod_top == reference_clamps(0.4)[0]
    assert base == reference_clamps(0.4, base_machine="mass")[1]


def test_defaults_from_dict():
    c = clamp_from_dict(ROD)
    assert c.contact_conductance == 3000.0
    assert c.machine == MachineBoundary()


@pytest.mark.parametrize("clamp", reference_clamps(0.4) + reference_clamps(0.3, base_machine="mass"))
def test_reference_round_trip(clamp):
    assert clamp_from_dict(clamp_to_dict(clamp)) == clamp


finite = st.floats(1e-3, 1e3)
machines = st.one_of(
    st.builds(MachineBoundary, T=st.none() | st.floats(200.0, 500.0)),
    st.builds(MachineMass, heat_capacity=finite, hA_room=st.floats(0.0, 10.0),
              T_initial=st.none() | st.floats(200.0, 500.0)),
)
fixtures = st.builds(FixturePath, length=finite, area=finite, conductivity=st.floats(0.0, 400.0),
                     name=st.sampled_from(["", "adapter"]))


@st.composite
def clamps(draw):
    target = draw(st.sampled_from(["rod", "reserve_tube", "base"]))
    kw = dict(
        fixture=draw(fixtures),
        machine=draw(machines),
        contact_conductance=draw(st.floats(0.0, 1e5)),
    )
    area_kind = draw(st.sampled_from(["diameter", "perimeter", "area"]))
    if area_kind == "area" or (area_kind == "perimeter" and target == "base"):
        kw["contact_area_override"] = draw(finite)
    elif area_kind == "perimeter":
        kw["contact_perimeter"] = draw(finite)
    if target != "base":
        length = draw(st.floats(1e-3, 0.1))
        kw["contact_length"] = length
        kw["position"] = length / 2 + draw(st.floats(0.0, 1.0))
    return Clamp(draw(st.sampled_from(["a", "rod_top", "tube clamp"])), target, **kw)


@FAST
@given(clamps())
def test_round_trip_dict(clamp):
    d = clamp_to_dict(clamp)
    assert all(v is not None for v in d.values())  # TOML has no null
    assert set(d) <= set(CLAMP_KEYS)
    assert clamp_from_dict(d) == clamp


@pytest.mark.parametrize(
    "changes, where, key",
    [
        ({"lenght_m": 1.0}, "'rod_top'", "'lenght_m'"),
        ({"fixture": {**ROD["fixture"], "k": 45.0}}, "fixture", "'k'"),
        ({"machine": {"kind": "boundary", "T": 300.0}}, "machine", "'T'"),
        ({"machine": {"kind": "mass", "heat_capacity_J_K": 1.0, "hA_room_W_K": 1.0, "T_K": 3.0}},
         "machine", "'T_K'"),
    ],
)
def test_unknown_keys_are_refused_and_allowed_keys_listed(changes, where, key):
    with pytest.raises(ClampError, match="unknown key") as err:
        clamp_from_dict({**ROD, **changes})
    msg = str(err.value)
    assert where in msg and key in msg and "allowed keys" in msg


def test_unknown_key_message_lists_all_clamp_keys():
    with pytest.raises(ClampError) as err:
        clamp_from_dict({**ROD, "colour": "red"})
    assert all(k in str(err.value) for k in CLAMP_KEYS)


@pytest.mark.parametrize("key", ["name", "target", "fixture", "position_m", "contact_length_m"])
def test_missing_required_key_is_refused_by_name(key):
    d = {k: v for k, v in ROD.items() if k != key}
    with pytest.raises(ClampError, match=f"missing required key.*'{key}'"):
        clamp_from_dict(d)


@pytest.mark.parametrize("key", ["length_m", "area_m2", "conductivity_W_mK"])
def test_missing_fixture_key_is_refused_by_name(key):
    fixture = {k: v for k, v in ROD["fixture"].items() if k != key}
    with pytest.raises(ClampError, match=f"fixture: missing required key.*'{key}'"):
        clamp_from_dict({**ROD, "fixture": fixture})


@pytest.mark.parametrize(
    "machine, word",
    [({}, "'kind'"), ({"kind": "sink"}, "'sink'"), ({"kind": "mass", "hA_room_W_K": 1.0}, "'heat_capacity_J_K'"),
     ("boundary", "table")],
)
def test_bad_machine_table_is_refused(machine, word):
    with pytest.raises(ClampError, match=word):
        clamp_from_dict({**ROD, "machine": machine})


def test_base_needs_no_position():
    d = {"name": "b", "target": "base", "fixture": ROD["fixture"]}
    assert clamp_from_dict(d).target == "base"


def test_bad_values_are_refused_with_the_clamp_named():
    with pytest.raises(ClampError, match="'rod_top'.*contact_conductance"):
        clamp_from_dict({**ROD, "contact_conductance_W_m2K": -3.0})
    with pytest.raises(ClampError, match="'rod_top'.*fixture.*length"):
        clamp_from_dict({**ROD, "fixture": {**ROD["fixture"], "length_m": -0.1}})
    with pytest.raises(ClampError, match="target"):
        clamp_from_dict({**ROD, "target": "piston rod"})


@pytest.mark.parametrize("bad", [None, "rod_top", 3])
def test_non_tables_are_refused(bad):
    with pytest.raises(ClampError):
        clamp_from_dict(bad)  # type: ignore[arg-type]
    with pytest.raises(ClampError):
        clamp_to_dict(bad)  # type: ignore[arg-type]


def test_clamps_from_dicts_refuses_a_single_table():
    with pytest.raises(ClampError, match="list of tables"):
        clamps_from_dicts(ROD)
