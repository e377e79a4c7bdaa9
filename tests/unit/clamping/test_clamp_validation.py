"""Every bad input is refused with a message naming the clamp, the field and the value."""

import dataclasses
import math

import pytest

from clamping import (
    Clamp,
    ClampError,
    FixturePath,
    MachineBoundary,
    MachineMass,
    reference_clamps,
    validate_clamps,
)

FIX = FixturePath(0.1, 1e-3, 45.0)
GOOD = dict(position=0.3875, contact_length=0.025, fixture=FIX)


def make(target="rod", **changes):
    kw = {**GOOD, **changes}
    return Clamp("c1", target, **kw)


BAD_CLAMPS = [
    # (target, changes, field, value shown)
    ("rod", dict(contact_conductance=-1.0), "contact_conductance", "-1.0"),
    ("rod", dict(contact_conductance=math.nan), "contact_conductance", "nan"),
    ("rod", dict(contact_conductance=math.inf), "contact_conductance", "inf"),
    ("rod", dict(contact_conductance="3000"), "contact_conductance", "'3000'"),
    ("rod", dict(contact_conductance=True), "contact_conductance", "True"),
    ("rod", dict(contact_length=0.0), "contact_length", "0.0"),
    ("rod", dict(contact_length=-0.01), "contact_length", "-0.01"),
    ("rod", dict(contact_length=None), "contact_length", ""),
    ("rod", dict(position=None), "position", ""),
    ("rod", dict(position=math.nan), "position", "nan"),
    ("rod", dict(position=0.001), "position", "0.001"),
    ("reserve_tube", dict(position=-0.2), "position", "-0.2"),
    ("rod guide", {}, "target", "'rod guide'"),
    ("rod", dict(contact_perimeter=0.0), "contact_perimeter", "0.0"),
    ("rod", dict(contact_perimeter=-0.03), "contact_perimeter", "-0.03"),
    ("rod", dict(contact_area_override=0.0), "contact_area_override", "0.0"),
    ("rod", dict(contact_perimeter=0.03, contact_area_override=1e-3), "contact_perimeter", "0.03"),
    ("rod", dict(fixture="steel"), "fixture", "'steel'"),
    ("rod", dict(machine="boundary"), "machine", "'boundary'"),
    ("base", dict(position=0.1, contact_length=None), "position", "0.1"),
    ("base", dict(position=None, contact_length=0.02), "contact_length", "0.02"),
    ("base", dict(position=None, contact_length=None, contact_perimeter=0.1), "contact_perimeter", "0.1"),
    ("base", dict(position=None, contact_length=None, contact_area_override=-1.0), "contact_area_override", "-1.0"),
]


@pytest.mark.parametrize("target, changes, field, shown", BAD_CLAMPS)
def test_bad_clamp_is_refused_naming_clamp_field_and_value(target, changes, field, shown):
    with pytest.raises(ClampError) as err:
        make(target, **changes)
    msg = str(err.value)
    assert isinstance(err.value, ValueError)
    assert "'c1'" in msg
    assert field in msg
    assert shown in msg


def test_bad_conductance_message_gives_the_allowed_range():
    with pytest.raises(ClampError, match=r">= 0.*500.*20000"):
        make(contact_conductance=-5.0)


def test_a_target_that_is_not_a_name_lists_examples():
    """Any part of a layout can be gripped (validate_clamps checks it against the damper's parts)."""
    with pytest.raises(ClampError, match="allowed: the name of a part .*'rod', 'reserve_tube', 'base'"):
        make("rod guide")
    assert make("pressure_tube").is_axial and not make("base", position=None, contact_length=None).is_axial


@pytest.mark.parametrize("name", ["", "   ", None, 3])
def test_bad_name_is_refused(name):
    with pytest.raises(ClampError, match="name"):
        Clamp(name, "rod", **GOOD)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(length=-0.1, area=1e-3, conductivity=45.0), "length"),
        (dict(length=0.0, area=1e-3, conductivity=45.0), "length"),
        (dict(length=math.nan, area=1e-3, conductivity=45.0), "length"),
        (dict(length=0.1, area=-1e-3, conductivity=45.0), "area"),
        (dict(length=0.1, area=0.0, conductivity=45.0), "area"),
        (dict(length=0.1, area=1e-3, conductivity=-45.0), "conductivity"),
        (dict(length=0.1, area=1e-3, conductivity=math.inf), "conductivity"),
        (dict(length=0.1, area=1e-3, conductivity="45"), "conductivity"),
    ],
)
def test_bad_fixture_is_refused(kwargs, field):
    with pytest.raises(ClampError, match=field) as err:
        FixturePath(name="adapter", **kwargs)
    assert "'adapter'" in str(err.value)
    assert repr(kwargs[field]) in str(err.value)


@pytest.mark.parametrize(
    "factory, field",
    [
        (lambda: MachineBoundary(T=-5.0), "T"),
        (lambda: MachineBoundary(T=0.0), "T"),
        (lambda: MachineBoundary(T=math.nan), "T"),
        (lambda: MachineMass(heat_capacity=0.0, hA_room=0.5), "heat_capacity"),
        (lambda: MachineMass(heat_capacity=-1.0, hA_room=0.5), "heat_capacity"),
        (lambda: MachineMass(heat_capacity=2000.0, hA_room=-0.5), "hA_room"),
        (lambda: MachineMass(heat_capacity=2000.0, hA_room=0.5, T_initial=math.nan), "T_initial"),
    ],
)
def test_bad_machine_is_refused(factory, field):
    with pytest.raises(ClampError, match=field):
        factory()


def test_values_are_stored_as_floats_and_base_position_zero_as_none():
    c = Clamp("c", "rod", 1, 1, contact_conductance=3000, fixture=FixturePath(1, 1, 45))
    assert type(c.position) is float and type(c.contact_conductance) is float
    assert type(c.fixture.length) is float
    assert Clamp("b", "base", position=0, fixture=FIX).position is None
    assert Clamp("b", "base", position=0, fixture=FIX) == Clamp("b", "base", fixture=FIX)


def test_frozen_and_copies_are_revalidated():
    c = make()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.contact_conductance = 1.0  # type: ignore[misc]
    assert c.with_(contact_conductance=500.0).contact_conductance == 500.0
    assert dataclasses.replace(c, contact_length=0.02).contact_length == 0.02
    assert c.with_(contact_conductance=3000.0) == c
    with pytest.raises(ClampError, match="contact_length"):
        c.with_(contact_length=-1.0)
    with pytest.raises(ClampError, match="length"):
        FIX.with_(length=-1.0)
    assert hash(c) == hash(make())


# -- validate_clamps -----------------------------------------------------------

EXTENTS = {"rod": (0.0, 0.4), "reserve_tube": (0.0, 0.38), "base": None}


def test_reference_clamps_pass():
    clamps = reference_clamps(0.4)
    assert validate_clamps(clamps, EXTENTS) == clamps


def test_touching_clamps_are_allowed():
    a = Clamp("a", "rod", 0.39, 0.02, fixture=FIX)
    b = Clamp("b", "rod", 0.37, 0.02, fixture=FIX)  # [0.36, 0.38] touches [0.38, 0.40]
    validate_clamps([a, b], EXTENTS)


def test_overlapping_clamps_are_refused_naming_both():
    a = Clamp("upper", "reserve_tube", 0.10, 0.04, fixture=FIX)
    b = Clamp("lower", "reserve_tube", 0.08, 0.04, fixture=FIX)
    with pytest.raises(ClampError, match="same surface twice") as err:
        validate_clamps([a, b], EXTENTS)
    assert "'upper'" in str(err.value) and "'lower'" in str(err.value)


def test_same_interval_on_different_targets_is_fine():
    a = Clamp("a", "rod", 0.1, 0.04, fixture=FIX)
    b = Clamp("b", "reserve_tube", 0.1, 0.04, fixture=FIX)
    validate_clamps([a, b], EXTENTS)


def test_two_base_clamps_are_refused():
    with pytest.raises(ClampError, match="same surface twice"):
        validate_clamps([Clamp("b1", "base", fixture=FIX), Clamp("b2", "base", fixture=FIX)], EXTENTS)


def test_clamp_outside_its_part_is_refused():
    c = Clamp("rod_top", "rod", 0.4, 0.025, fixture=FIX)  # [0.3875, 0.4125] on a 0.4 m rod
    with pytest.raises(ClampError, match="outside") as err:
        validate_clamps([c], EXTENTS)
    assert "'rod_top'" in str(err.value) and "0.4125" in str(err.value)


def test_clamp_on_a_missing_part_is_refused():
    with pytest.raises(ClampError, match="not a part of this damper") as err:
        validate_clamps([Clamp("b", "base", fixture=FIX)], {"rod": (0.0, 0.4)})
    assert "'b'" in str(err.value) and "'rod'" in str(err.value)


def test_duplicate_names_are_refused():
    a = Clamp("x", "rod", 0.1, 0.02, fixture=FIX)
    b = Clamp("x", "reserve_tube", 0.1, 0.02, fixture=FIX)
    with pytest.raises(ClampError, match="'x' is used 2 times"):
        validate_clamps([a, b], EXTENTS)


def test_every_problem_is_listed():
    a = Clamp("a", "rod", 0.5, 0.02, fixture=FIX)
    b = Clamp("b", "base", fixture=FIX)
    with pytest.raises(ClampError) as err:
        validate_clamps([a, b], {"rod": (0.0, 0.4)})
    assert "'a'" in str(err.value) and "'b'" in str(err.value)


@pytest.mark.parametrize("ext", [(0.4, 0.0), (0.0, math.nan), None, "rod"])
def test_bad_part_extent_is_refused(ext):
    with pytest.raises(ClampError, match="part_extents"):
        validate_clamps([Clamp("a", "rod", 0.1, 0.02, fixture=FIX)], {"rod": ext})


def test_validate_refuses_non_clamps():
    with pytest.raises(ClampError, match="not a Clamp"):
        validate_clamps(["rod_top"], EXTENTS)
