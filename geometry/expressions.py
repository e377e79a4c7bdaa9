"""Arithmetic expressions in layout files, evaluated safely.

A layout (``geometry.components``) writes its dimensions, areas and moving
bounds as short expressions over the configuration's values, e.g.
``"pi * rod.d_m**2 / 4"`` or ``"z_rod0_mid + x"``. Only arithmetic, comparisons,
``a if c else b``, attribute access into the parameter tables and calls of the
functions given to the evaluator are allowed: a layout file is data, never
code that runs.

>>> ns = {"rod": {"d_m": 0.02}, "x": 0.0}
>>> round(evaluate("pi * rod.d_m**2 / 4", ns), 10)
0.0003141593
>>> affine("0.3 - 2 * x", {})
(0.3, -2.0)
"""

from __future__ import annotations

import ast
import math
import operator

from .subdivision import GeometryError

__all__ = ["evaluate", "affine", "names_used", "ExpressionError", "CONSTANTS"]


class ExpressionError(GeometryError):
    """An expression of a layout that cannot be evaluated (unknown name, bad syntax, not affine)."""


#: Names every expression may use.
CONSTANTS = {"pi": math.pi, "far": 1.0e3, "sqrt": math.sqrt, "log": math.log, "exp": math.exp,
             "min": min, "max": max, "abs": abs}

_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
        ast.Pow: operator.pow, ast.Mod: operator.mod}
_CMP = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge,
        ast.Eq: operator.eq, ast.NotEq: operator.ne}
_CACHE: dict = {}


def _parse(text: str, where: str):
    tree = _CACHE.get(text)
    if tree is None:
        try:
            tree = ast.parse(text.strip(), mode="eval").body
        except SyntaxError as exc:
            raise ExpressionError(f"{where}: {text!r} is not a valid expression ({exc.msg})") from None
        _CACHE[text] = tree
    return tree


def _eval(node, ns, where, text):
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float, str)) and not isinstance(node.value, bool):
        return node.value
    if isinstance(node, ast.Name):
        if node.id in ns:
            return ns[node.id]
        if node.id in CONSTANTS:
            return CONSTANTS[node.id]
        known = sorted(k for k in ns if not k.startswith("_"))
        raise ExpressionError(f"{where}: {text!r} uses the unknown name {node.id!r}; known: {', '.join(known)}")
    if isinstance(node, ast.Attribute):
        base = _eval(node.value, ns, where, text)
        if isinstance(base, dict) and node.attr in base:
            return base[node.attr]
        raise ExpressionError(f"{where}: {text!r}: {ast.unparse(node)!r} is not a value of the configuration")
    if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
        return _BIN[type(node.op)](_eval(node.left, ns, where, text), _eval(node.right, ns, where, text))
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval(node.operand, ns, where, text)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.Compare) and len(node.ops) == 1 and type(node.ops[0]) in _CMP:
        return _CMP[type(node.ops[0])](_eval(node.left, ns, where, text), _eval(node.comparators[0], ns, where, text))
    if isinstance(node, ast.BoolOp):
        vals = [_eval(v, ns, where, text) for v in node.values]
        return all(vals) if isinstance(node.op, ast.And) else any(vals)
    if isinstance(node, ast.IfExp):
        return _eval(node.body if _eval(node.test, ns, where, text) else node.orelse, ns, where, text)
    if isinstance(node, ast.Call) and not node.keywords:
        fn = _eval(node.func, ns, where, text)
        if not callable(fn):
            raise ExpressionError(f"{where}: {text!r}: {ast.unparse(node.func)!r} is not a function")
        return fn(*[_eval(a, ns, where, text) for a in node.args])
    raise ExpressionError(f"{where}: {text!r}: {ast.unparse(node)!r} is not allowed in a layout expression")


def evaluate(text, ns: dict, where: str = "expression"):
    """Value of ``text`` (a number passes through) with the names of ``ns`` and :data:`CONSTANTS`."""
    if isinstance(text, bool):
        raise ExpressionError(f"{where}: {text!r} is not a number or an expression")
    if isinstance(text, (int, float)):
        return float(text)
    if not isinstance(text, str):
        raise ExpressionError(f"{where}: {text!r} is not a number or an expression")
    try:
        return _eval(_parse(text, where), ns, where, text)
    except ExpressionError:
        raise
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ExpressionError(f"{where}: {text!r} cannot be evaluated: {exc}") from None


def affine(text, ns: dict, where: str = "expression", var: str = "x") -> tuple:
    """``(c0, c1)`` with ``text == c0 + c1 * var`` for every ``var``; refused if the expression is not affine."""
    vals = [float(evaluate(text, {**ns, var: v}, where)) for v in (0.0, 1.0, 0.37)]
    c0, c1 = vals[0], vals[1] - vals[0]
    if not math.isclose(vals[2], c0 + 0.37 * c1, rel_tol=1e-9, abs_tol=1e-12):
        raise ExpressionError(f"{where}: {text!r} is not affine in {var} (a bound must move linearly with the stroke)")
    return c0, c1


def names_used(text, where: str = "expression") -> set:
    """The top-level names an expression reads (for documentation and validation)."""
    if not isinstance(text, str):
        return set()
    return {n.id for n in ast.walk(_parse(text, where)) if isinstance(n, ast.Name)}
