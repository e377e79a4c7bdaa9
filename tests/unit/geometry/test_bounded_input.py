"""Issue 20 in the leaf geometry library: bounded layout expressions and gradings with physical segments."""

import math

import numpy as np
import pytest

from geometry.expressions import MAX_DEPTH, ExpressionError, evaluate
from geometry.subdivision import MIN_SEGMENT_M, Edges, Graded, GeometryError, Uniform, parse_subdivision


@pytest.mark.parametrize("text, needle", [
    ("9**9**9", "overflows"),
    ("'a' * 10**10", "a string may only be compared or joined"),
    ("'ab' + 'c' * 3", "a string may only"),
    ("-" * 200_000 + "1", "at most 10000 characters"),
    ("-" * 5000 + "1", f"at most {MAX_DEPTH} levels"),
    ("1+" * 3000 + "1", f"at most {MAX_DEPTH} levels"),
    ("2**1023 * 2**1023", "finite number"),
    ("exp(1e300)", "overflows"),
    ("10**400", "overflows"),
])
def test_unbounded_expressions_give_one_error_at_once(text, needle):
    with pytest.raises(ExpressionError, match=needle) as exc:
        evaluate(text, {}, "part rod.r_out")
    assert str(exc.value).startswith("part rod.r_out") and "\n" not in str(exc.value)


def test_bounded_evaluation_keeps_ordinary_arithmetic():
    assert evaluate("(-2)**3", {}) == -8 and evaluate("2**-3", {}) == 0.125 and evaluate("7 % 3", {}) == 1
    assert evaluate("2**64", {}) == 2**64  # integers stay exact within the limit
    assert evaluate("'N2' == g", {"g": "N2"}) is True
    assert math.isclose(evaluate("sqrt(" * 50 + "16" + ")" * 50, {}), 16 ** (0.5 ** 50))


def test_a_degenerate_grading_is_refused_with_the_allowed_ratio_range():
    with pytest.raises(GeometryError, match=r"subdivision\.rod: ratio = 1e\+30 \(n = 50\) makes segment 1 of 50 "
                                            r"[0-9.e+-]+ m .*allowed: segments >= 1e-06 m \(here: ratio within \[") as exc:
        parse_subdivision({"n": 50, "ratio": 1e30}, "subdivision.rod").edges(0.0, 0.4, field="subdivision.rod")
    lo, hi = (float(v) for v in str(exc.value).split("ratio within [")[1].rstrip("])").split(", "))
    assert lo == pytest.approx(1 / hi, rel=1e-2)
    e = Graded(50, hi * 0.99).edges(0.0, 0.4)  # just inside: accepted, every segment >= the minimum
    assert np.diff(e).min() >= MIN_SEGMENT_M
    with pytest.raises(GeometryError, match="allowed: segments >= 1e-06 m"):
        Graded(50, 1e300).edges(0.0, 0.4, field="subdivision.rod")
    with pytest.raises(GeometryError, match=r"fractions = \[0.0, 1e-09, 1.0\]"):
        Edges((0.0, 1e-9, 1.0)).edges(0.0, 0.4, field="subdivision.rod")
    with pytest.raises(GeometryError, match="n = 1000000"):
        Uniform(1_000_000).edges(0.0, 0.4, field="subdivision.rod")
