"""Arithmetic expressions in layout files, evaluated safely.

A layout (``geometry.components``) writes its dimensions, areas and moving
bounds as short expressions over the configuration's values, e.g.
``"pi * rod.d_m**2 / 4"`` or ``"z_rod0_mid + x"``. Only arithmetic, comparisons,
``a if c else b``, attribute access into the parameter tables and calls of the
functions given to the evaluator are allowed: a layout file is data, never
code that runs.

The evaluation is bounded, so that no expression hangs or exhausts memory: at most
:data:`MAX_LENGTH` characters and :data:`MAX_DEPTH` levels of nesting; integer powers beyond
:data:`MAX_INT_BITS` bits are computed in floating point (``9**9**9`` overflows at once instead of
computing a number of 370 million digits); a string may only be compared or joined (``+``) up to
:data:`MAX_LENGTH` characters (``'a' * 10**10`` is refused). Each limit gives one :class:`ExpressionError`.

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

__all__ = ["evaluate", "affine", "names_used", "ExpressionError", "CONSTANTS", "MAX_LENGTH", "MAX_DEPTH", "MAX_INT_BITS"]

#: The longest expression text [characters] (and the longest string an expression may build).
MAX_LENGTH = 10_000
#: The deepest nesting of an expression's syntax tree (operators, calls, parentheses).
MAX_DEPTH = 100
#: The largest integer an expression computes exactly [bits]; beyond, arithmetic goes to floating point.
MAX_INT_BITS = 1024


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


def _short(text: str) -> str:
    return repr(text) if len(text) <= 80 else f"{text[:60]!r}... ({len(text)} characters)"


def _depth(tree) -> int:
    """The depth of a syntax tree, without recursion."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, d = stack.pop()
        if d > deepest:
            deepest = d
            if d > MAX_DEPTH:
                return d
        stack.extend((c, d + 1) for c in ast.iter_child_nodes(node))
    return deepest


def _parse(text: str, where: str):
    tree = _CACHE.get(text)
    if tree is None:
        if len(text) > MAX_LENGTH:
            raise ExpressionError(f"{where}: {_short(text)} is too long; allowed: at most {MAX_LENGTH} characters")
        try:
            tree = ast.parse(text.strip(), mode="eval").body
        except SyntaxError as exc:
            raise ExpressionError(f"{where}: {_short(text)} is not a valid expression ({exc.msg})") from None
        except (RecursionError, MemoryError, ValueError):
            raise ExpressionError(f"{where}: {_short(text)} is nested too deeply; allowed: at most {MAX_DEPTH} "
                                  "levels") from None
        if _depth(tree) > MAX_DEPTH:
            raise ExpressionError(f"{where}: {_short(text)} is nested too deeply; allowed: at most {MAX_DEPTH} levels")
        _CACHE[text] = tree
    return tree


def _bounded(v, where, text):
    """``v`` within the limits: an integer of more than MAX_INT_BITS bits as a float, a string of <= MAX_LENGTH."""
    if isinstance(v, int) and not isinstance(v, bool) and v.bit_length() > MAX_INT_BITS:
        return float(v)  # OverflowError beyond a double: reported as cannot be evaluated
    if isinstance(v, float) and not math.isfinite(v):
        raise ExpressionError(f"{where}: {_short(text)} gives {v!r}; allowed: a finite number (below 1.8e308)")
    if isinstance(v, str) and len(v) > MAX_LENGTH:
        raise ExpressionError(f"{where}: {_short(text)} builds a string of {len(v)} characters; allowed: at most "
                              f"{MAX_LENGTH}")
    return v


def _binop(op, a, b, where, text):
    if isinstance(a, str) or isinstance(b, str):
        if op is not ast.Add or not (isinstance(a, str) and isinstance(b, str)):
            raise ExpressionError(f"{where}: {_short(text)}: a string may only be compared or joined with '+' to a "
                                  "string")
        if len(a) + len(b) > MAX_LENGTH:
            raise ExpressionError(f"{where}: {_short(text)} builds a string of {len(a) + len(b)} characters; "
                                  f"allowed: at most {MAX_LENGTH}")
    if op is ast.Pow and isinstance(a, int) and isinstance(b, int) and not isinstance(a, bool) and not isinstance(b, bool):
        if abs(a) > 1 and b > 0 and b * max(1, a.bit_length()) > MAX_INT_BITS:
            a, b = float(a), float(b)  # 9**9**9: a float overflow now, not 370 million digits later
    if op is ast.Mult and isinstance(a, int) and isinstance(b, int) and a.bit_length() + b.bit_length() > MAX_INT_BITS:
        a, b = float(a), float(b)
    return _bounded(_BIN[op](a, b), where, text)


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
        return _binop(type(node.op), _eval(node.left, ns, where, text), _eval(node.right, ns, where, text), where, text)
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
        return _bounded(fn(*[_eval(a, ns, where, text) for a in node.args]), where, text)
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
    except OverflowError:
        raise ExpressionError(f"{where}: {_short(text)} overflows; allowed: finite numbers (below 1.8e308)") from None
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ExpressionError(f"{where}: {_short(text)} cannot be evaluated: {exc}") from None
    except (RecursionError, MemoryError):
        raise ExpressionError(f"{where}: {_short(text)} is nested too deeply; allowed: at most {MAX_DEPTH} "
                              "levels") from None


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
