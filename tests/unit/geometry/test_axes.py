"""Parts on their own axis (geometry.components, docs/model.md §11.5): overlaps are computed on one axis only, parts
on two axes are checked for clearance, and bad axes are refused with the field named."""

import math

import pytest

from geometry.components import MAIN_AXIS, layout_from_dict, resolve
from geometry.materials import MATERIALS
from geometry.subdivision import GeometryError


def _tree(offset="0.05", axis_b="side", r_b="0.02", zb=("0.0", "0.1")):
    tree = {
        "layout": {"name": "two_axes"},
        "axis": [{"name": "side", "offset": offset, "angle_deg": "90"}],
        "part": [
            {"name": "a", "extent": ["0", "0.2"], "r_in": "0.01", "r_out": "0.02", "material": "'AISI1010'"},
            {"name": "b", "extent": list(zb), "r_out": r_b, "material": "'AISI1010'", "axis": axis_b},
        ],
        "fluid": [{"name": "amb", "kind": "ambient"}],
        "kinematics": {"stroke": "0.1"},
    }
    return tree


def _resolve(tree):
    return resolve(layout_from_dict(tree), {}, {}, MATERIALS)


def test_parts_on_two_axes_do_not_overlap_when_the_axes_are_far_enough():
    R = _resolve(_tree())
    R._check_overlaps()
    assert R.parts["a"].axis == MAIN_AXIS and R.parts["b"].axis == "side"
    X, Y = R.axes["side"]
    assert X == pytest.approx(0.0, abs=1e-15) and Y == pytest.approx(0.05, rel=1e-15)  # angle 90 degrees
    assert R.axis_distance("side", MAIN_AXIS) == pytest.approx(0.05, rel=1e-15)


def test_on_one_axis_the_same_parts_overlap():
    R = _resolve(_tree(axis_b=MAIN_AXIS))
    with pytest.raises(GeometryError, match=r"parts 'a' \(a1\) and 'b' \(b1\) overlap in space"):
        R._check_overlaps()


@pytest.mark.parametrize("offset,ok", [("0.0399", False), ("0.0401", True)])
def test_clearance_is_the_sum_of_the_outer_radii(offset, ok):
    R = _resolve(_tree(offset=offset))
    if ok:
        R._check_overlaps()
    else:
        with pytest.raises(GeometryError, match=r"axes are 0\.0399 m apart, their outer radii add up to 0\.04 m"):
            R._check_overlaps()


def test_parts_on_two_axes_at_different_heights_need_no_clearance():
    R = _resolve(_tree(offset="0.001", zb=("0.25", "0.3")))
    R._check_overlaps()
    assert math.isclose(R.axis_distance("side", MAIN_AXIS), 0.001)


@pytest.mark.parametrize("edit,pattern", [
    (lambda t: t["part"][1].update(axis="nowhere"), r"part 'b': axis = 'nowhere': no such axis; axes: main, side"),
    (lambda t: t["axis"][0].pop("offset"), r"axis 'side': offset .* is required"),
    (lambda t: t["axis"].append({"name": "main", "offset": "1"}), r"axis\[1\]\.name = 'main': allowed: a new identifier"),
    (lambda t: t["axis"][0].update(shift="1"), r"axis\[0\]: unknown key 'shift'"),
    (lambda t: t["fluid"][0].update(axis="side"), r"fluid 'amb': the ambient surrounds every axis"),
])
def test_bad_axes_are_refused(edit, pattern):
    tree = _tree()
    edit(tree)
    with pytest.raises(GeometryError, match=pattern):
        layout_from_dict(tree)
