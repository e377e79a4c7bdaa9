"""Symbolic energy equations: the source of truth of the numerics.

One sympy *template* per path type gives the heat rate ``Q`` from end ``a`` to
end ``b`` in terms of the path's coefficients and the end temperatures. The
numerics use exactly these templates: they are lambdified once (at import,
never in the time loop) with their derivatives, and evaluated vectorised over
every path of the type. The per-volume equations a person reads are the same
templates summed over a volume's paths, so the printed equation and the
computed one cannot drift apart (``tests/unit/test_symbolic.py`` checks the
symbolic residual against the assembled numeric one on random states).

Templates (sign: positive from a to b; docs/model.md §5)

============  ==========================================================
conduction    ``Q = G (T_a - T_b)``
convection    ``Q = h A (T_a - T_b)``
radiation     ``Q = sigma F A (T_a^4 - T_b^4)``
advection     ``Q = mdot+ u(T_a) - mdot- u(T_b)``, ``u(T) = c0 (T-T_r) + c1/2 (T-T_r)^2``
source        ``Q`` into the volume
gas work      ``Q = -m R T dV/dt / V`` into the gas (eq. 20)
============  ==========================================================
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import sympy as sp

__all__ = ["TEMPLATES", "Template", "Equations", "network_equations", "latex_width_pt", "ARTICLE_TEXTWIDTH_PT"]

Ta, Tb = sp.symbols("T_a T_b")


@dataclass(frozen=True)
class Template:
    """A path type's heat-rate expression and its lambdified value and derivatives."""

    kind: str
    coefficients: tuple  # sympy symbols, in the order the numerics pass them
    expr: sp.Expr

    def __post_init__(self):
        args = list(self.coefficients) + [Ta, Tb]
        object.__setattr__(self, "_q", sp.lambdify(args, self.expr, "numpy"))
        object.__setattr__(self, "_da", sp.lambdify(args, sp.diff(self.expr, Ta), "numpy"))
        object.__setattr__(self, "_db", sp.lambdify(args, sp.diff(self.expr, Tb), "numpy"))

    @staticmethod
    def _shape(coefs, Ta_):
        shape = np.shape(Ta_)
        for c in coefs:
            if np.ndim(c) > len(shape):
                shape = np.broadcast_shapes(shape, np.shape(c))
        return shape

    @staticmethod
    def _fits(r, coefs, Ta_):
        """Whether a result already has the broadcast shape (the common case: every argument is a path array)."""
        sh = getattr(r, "shape", None)
        if sh is None or sh != (Ta_.shape if type(Ta_) is np.ndarray else np.shape(Ta_)):
            return False
        n = len(sh)
        for c in coefs:  # (a loop, not all() over a generator: this runs at every rate evaluation)
            if (c.ndim if type(c) is np.ndarray else np.ndim(c)) > n:
                return False
        return True

    def q(self, coefs, Ta_, Tb_):
        """Heat rate, broadcast over the coefficient arrays (paths, or samples x paths)."""
        r = self._q(*coefs, Ta_, Tb_)
        if self._fits(r, coefs, Ta_):
            return r
        return np.broadcast_to(r, self._shape(coefs, Ta_))

    def dq(self, coefs, Ta_, Tb_):
        """(dQ/dT_a, dQ/dT_b), broadcast like :meth:`q`."""
        da, db = self._da(*coefs, Ta_, Tb_), self._db(*coefs, Ta_, Tb_)
        if self._fits(da, coefs, Ta_) and self._fits(db, coefs, Ta_):
            return da, db
        shape = self._shape(coefs, Ta_)
        return np.broadcast_to(da, shape), np.broadcast_to(db, shape)

    def _remainder_fn(self):
        """The lambdified Taylor remainder (None when it is 0: a template linear in the temperatures), built once."""
        try:
            return self.__dict__["_rem"]
        except KeyError:
            pass
        da_, db_ = sp.symbols("dT_a dT_b")
        moved = self.expr.subs({Ta: Ta + da_, Tb: Tb + db_}, simultaneous=True)
        r = sp.expand(moved - self.expr - da_ * sp.diff(self.expr, Ta) - db_ * sp.diff(self.expr, Tb))
        fn = None if r == 0 else sp.lambdify(list(self.coefficients) + [Ta, Tb, da_, db_], r, "numpy")
        object.__setattr__(self, "_rem", fn)
        return fn

    @property
    def linear(self) -> bool:
        """Whether ``Q`` is linear in ``(T_a, T_b)`` (its Taylor remainder is identically 0)."""
        return self._remainder_fn() is None

    def remainder(self, coefs, Ta_, Tb_, dTa, dTb):
        """``Q(T_a + dT_a, T_b + dT_b) - Q(T_a, T_b) - dQ/dT_a dT_a - dQ/dT_b dT_b``: the template's Taylor remainder
        past first order, expanded symbolically (no cancellation of the large terms: radiation's
        ``6 T_a^2 dT_a^2 + 4 T_a dT_a^3 + dT_a^4``, advection's ``c1/2 dT^2`` per side), broadcast like :meth:`q`.
        A Newton correction by the exact Jacobian at ``T`` leaves this as the new state's residual (up to round-off)."""
        fn = self._remainder_fn()
        shape = self._shape(coefs, Ta_)
        if fn is None:
            return np.zeros(shape)
        r = fn(*coefs, Ta_, Tb_, dTa, dTb)
        return r if getattr(r, "shape", None) == shape else np.broadcast_to(r, shape)


_G, _h, _A, _F, _mp, _mn, _c0, _c1, _Tr, _Q, _m, _R, _V, _Vd = sp.symbols(
    "G h A F mdot_p mdot_n c_0 c_1 T_r Q m R V Vdot"
)
_sigma = sp.Symbol("sigma")
SIGMA_VALUE = 5.670374419e-8


def _u(T):
    return _c0 * (T - _Tr) + _c1 / 2 * (T - _Tr) ** 2


TEMPLATES = {
    "conduction": Template("conduction", (_G,), _G * (Ta - Tb)),
    "convection": Template("convection", (_h, _A), _h * _A * (Ta - Tb)),
    "radiation": Template("radiation", (_F, _A), (SIGMA_VALUE * _F * _A * (Ta**4 - Tb**4))),
    "advection": Template("advection", (_mp, _mn, _c0, _c1, _Tr), _mp * _u(Ta) - _mn * _u(Tb)),
    "source": Template("source", (_Q,), _Q + 0 * Ta),
    # into the gas at T_a (T_b unused): -p dV/dt with p = m R T / V
    "gaswork": Template("gaswork", (_m, _R, _V, _Vd), -_m * _R * Ta * _Vd / _V + 0 * Tb),
}


# ---------------------------------------------------------------- readable equations
def _tex_name(name: str) -> str:
    return name.replace("_", r"\_")


def _Tsym(name: str):
    return sp.Symbol(f"T_{{{_tex_name(name)}}}")


#: The text width of LaTeX's article class at 10 pt on its default paper [pt].
ARTICLE_TEXTWIDTH_PT = 345.0
_CMD = re.compile(r"\\[a-zA-Z]+")
_SCRIPT = re.compile(r"[_^]\{([^{}]*)\}")


def latex_width_pt(tex: str, size_pt: float = 10.0) -> float:
    """A generous estimate of the printed width [pt] of an inline math string at ``size_pt``: every visible
    character 0.65 em (a subscript's 0.5 em), a command one character; ``\\left``/``\\right`` and braces nothing.
    Calibrated on the damper equations (their widths in pdflatex's overfull-box reports lie below it), so lines
    packed to a width by it do not overrun; it is an estimate, not a typesetter."""
    t = tex.replace(r"\left", "").replace(r"\right", "").replace(r"\frac{d}{d t}", "dd")
    sub = 0
    for m in _SCRIPT.finditer(t):
        sub += len(_CMD.sub("x", m.group(1)).replace(" ", "").replace("{", "").replace("}", ""))
    t = _SCRIPT.sub("", t)
    main = len(_CMD.sub("x", t).replace(" ", "").replace("{", "").replace("}", ""))
    return size_pt * (0.65 * main + 0.5 * sub)


@dataclass
class Equations:
    """The energy equation of every volume, as sympy objects.

    ``lhs[name]`` is the storage term and ``rhs[name]`` the sum of its heat
    rates; ``coefficient_symbols[path]`` maps a path's template coefficients to
    the readable symbols used here.
    """

    volumes: list
    lhs: dict
    rhs: dict
    symbols: dict  # name -> temperature symbol
    coefficient_symbols: dict
    u: sp.Function

    def latex(self, name: str) -> str:
        return sp.latex(self.lhs[name]) + " = " + (sp.latex(self.rhs[name]) if self.rhs[name] != 0 else "0")

    def latex_lines(self, name: str, width_pt: float = 345.0, indent_pt: float = 0.0) -> list:
        """The equation of ``name`` broken between the terms of its right-hand side: a list of lines, the first
        ``lhs = t1 + t2 ...``, the others ``+ t_k ...`` (the same terms, signs and order as :meth:`latex`), each
        estimated to fit ``width_pt`` [pt] (:func:`latex_width_pt`). A term is never split; one longer than the
        width gets a line of its own. Lines after the first start ``indent_pt`` in (and get that much less room)."""
        head = sp.latex(self.lhs[name]) + " = "
        rhs = self.rhs[name]
        if rhs == 0:
            return [head + "0"]
        terms = []
        for k, term in enumerate(rhs.as_ordered_terms() if isinstance(rhs, sp.Add) else [rhs]):
            tex = sp.latex(term)
            neg = tex.startswith("-")
            tex = tex[1:].lstrip() if neg else tex
            terms.append(("- " if neg else ("" if k == 0 else "+ ")) + tex)
        lines, cur, used, n = [], head, latex_width_pt(head), 0  # n: terms on the current line
        for t in terms:
            w = latex_width_pt(t)
            if n and used + w > width_pt:
                lines.append(cur.rstrip())
                cur, used, n = "", indent_pt, 0
            cur, used, n = cur + ("" if not cur or cur.endswith(" ") else " ") + t, used + w, n + 1
        lines.append(cur.rstrip())
        return lines

    def latex_aligned(self, name: str, width_pt: float = 345.0) -> str:
        r"""The body of an ``align*`` or ``aligned`` environment: :meth:`latex_lines` aligned after the ``=``, continuation lines
        indented (``\\`` between lines; with ``\allowdisplaybreaks`` a long equation may also break across pages)."""
        lhs = sp.latex(self.lhs[name])
        lines = self.latex_lines(name, width_pt, indent_pt=latex_width_pt(lhs + " =") + 10.0)  # the lhs and the \quad
        first = lhs + " ={}& " + lines[0][len(lhs) + 3:]
        return " \\\\\n".join([first] + [r"&\quad " + ln for ln in lines[1:]])

    def as_latex(self) -> dict:
        return {v: self.latex(v) for v in self.volumes}

    def to_markdown(self) -> str:
        lines = ["| volume | energy equation |", "|---|---|"]
        for v in self.volumes:
            lines.append(f"| `{v}` | ${self.latex(v)}$ |")
        return "\n".join(lines)

    def to_latex_document(self) -> str:
        """A compilable article: each volume's equation numbered (one ``equation`` each), an ``aligned`` block broken
        between terms to fit the text width (345 pt, the article's default, less the equation number)."""
        body = "\n".join(f"% {v}\n\\begin{{equation}}\n\\begin{{aligned}}\n{self.latex_aligned(v, 0.8 * ARTICLE_TEXTWIDTH_PT)}"
                         f"\n\\end{{aligned}}\n\\end{{equation}}" for v in self.volumes)
        return ("\\documentclass{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n\\begin{document}\n" + body
                + "\n\\end{document}\n")


def network_equations(network) -> Equations:
    """Build each volume's energy balance symbolically from its paths (docs/model.md §5).

    Advection is written in the paper's non-conservative form (eq. 16): the
    receiving volume gets ``mdot [u(T_up) - u(T)]``; the numerics use the
    conservative form with the liquid mass as a state, which is the same
    equation by continuity.
    """
    from .elements import Advection, Conduction, Convection, Gas, Junction, Liquid, Radiation, Solid, Source

    u = sp.Function("u")
    t = sp.Symbol("t")
    names = list(network.volumes) + list(network.boundaries)
    T = {n: _Tsym(n) for n in names}
    lhs, rhs, coef = {}, {}, {}
    for name, vol in network.volumes.items():
        dT = sp.Derivative(sp.Function(f"T_{{{_tex_name(name)}}}")(t), t)
        if isinstance(vol, Solid):
            lhs[name] = sp.Symbol(f"C_{{{_tex_name(name)}}}") * dT
        elif isinstance(vol, Liquid):
            m = sp.Function(f"m_{{{_tex_name(name)}}}")(t)
            c = sp.Function("c")(T[name])
            lhs[name] = m * c * dT
        elif isinstance(vol, Gas):
            lhs[name] = sp.Symbol(f"m_{{{_tex_name(name)}}}") * sp.Symbol(f"c_{{v,{_tex_name(name)}}}") * dT
        elif isinstance(vol, Junction):
            lhs[name] = sp.Integer(0)
        rhs[name] = sp.Integer(0)

    def add(vol, term):
        if vol in rhs:
            rhs[vol] = rhs[vol] + term

    for p in network.paths.values():
        tag = _tex_name(p.name)
        if isinstance(p, Conduction):
            G = sp.Symbol(f"G_{{{tag}}}")
            coef[p.name] = {"G": G}
            q = G * (T[p.a] - T[p.b])
            add(p.b, q)
            add(p.a, -q)
        elif isinstance(p, Convection):
            h, A = sp.Symbol(f"h_{{{tag}}}"), sp.Function(f"A_{{{tag}}}")(t)
            coef[p.name] = {"h": h, "A": A}
            q = h * A * (T[p.a] - T[p.b])
            add(p.b, q)
            add(p.a, -q)
        elif isinstance(p, Radiation):
            F, A = sp.Symbol(f"F_{{{tag}}}"), sp.Symbol(f"A_{{{tag}}}")
            coef[p.name] = {"F": F, "A": A}
            q = sp.Symbol(r"\sigma") * F * A * (T[p.a] ** 4 - T[p.b] ** 4)
            add(p.b, q)
            add(p.a, -q)
        elif isinstance(p, Advection):
            mp, mn = sp.Function(rf"\dot{{m}}^{{+}}_{{{tag}}}")(t), sp.Function(rf"\dot{{m}}^{{-}}_{{{tag}}}")(t)
            coef[p.name] = {"mdot_p": mp, "mdot_n": mn}
            add(p.b, mp * (u(T[p.a]) - u(T[p.b])))
            add(p.a, mn * (u(T[p.b]) - u(T[p.a])))
        elif isinstance(p, Source):
            Q = sp.Function(f"Q_{{{tag}}}")(t)
            coef[p.name] = {"Q": Q}
            add(p.volume, Q)
    for name, vol in network.volumes.items():
        if isinstance(vol, Gas):
            tag = _tex_name(name)
            V = sp.Function(f"V_{{{tag}}}")(t)
            work = -sp.Symbol(f"m_{{{tag}}}") * sp.Symbol(f"R_{{{tag}}}") * T[name] * sp.Derivative(V, t) / V
            coef[f"{name}.work"] = {"V": V}
            add(name, work)
    return Equations(list(network.volumes), lhs, rhs, T, coef, u)
