"""Equations people can review: a compilable LaTeX document of a built damper model (any layout).

``fvthermal equations --format latex --document FILE`` writes :func:`latex_document`:
the volumes (kind, mass, material), the paths (type, ends, correlation, area
rule) and each volume's energy equation (from the same sympy expressions the
numerics are generated from, :mod:`fvthermal.symbolic`), with every heat
transfer coefficient and area written out: ``h = Nu k / D`` with the
correlation named, ``A = P · overlap(x)`` where the area moves with the
stroke and the constant value where it does not (docs/model.md §5–§7, §11).
"""

from __future__ import annotations

from ..network import Gas, Liquid, Solid

__all__ = ["latex_document", "path_rules", "METHOD_LATEX", "OTHER_LATEX", "guide_return_G", "EQUATION_WIDTH_PT", "validity_message"]

#: The width [pt] the energy equations are packed to (fvthermal.symbolic.Equations.latex_lines): 80 % of the
#: document's text width, the margin of the width estimate.
EQUATION_WIDTH_PT = 0.8 * 678.0

#: The h of each convection method (fvthermal/damper/heat.py), as LaTeX.
METHOD_LATEX = {
    "internal": r"h = \frac{Nu\,k}{D_h},\; Nu = \max\!\left(C_{int}\,Re^{m_{int}} Pr^{1/3},\, Nu_{lam}\right),\; "
                r"Re = \frac{v_f |\dot x| D_h}{\nu}\quad\text{(internal flow, Colburn form fitted; laminar floor)}",
    "disc": r"h = \max\!\left(\frac{Nu_D k}{D}, \frac{Nu_{free} k}{D/4}\right),\; Nu_D = 1.05\,Re^{0.5} Pr^{0.36}"
            r"\quad\text{(flow against a disc, Sparrow \& Geiger 1985; free-convection floor)}",
    "free_air": r"h = \frac{Nu\,k}{L},\; Nu = f(Ra_L)\quad\text{(horizontal plate in air, hot side up or down)}",
    "free_gas": r"h = \frac{Nu\,k}{L},\; Nu = f(Ra_L)\quad\text{(horizontal plate in the gas)}",
    "tube_ext": r"h = \max\!\left(C_{ext} Re_L^{m_{ext}} Pr^{1/3} \frac{k}{L},\, h_{fan},\, h_{free}\right),\; "
                r"Re_L = \frac{|\dot x| L}{\nu}\quad\text{(moving tube in air; fan: Churchill--Bernstein; free: Popiel--Churchill)}",
    "rod_ext": r"h = \max(h_{free}, h_{fan})\quad\text{(vertical cylinder, Popiel--Churchill; fan cross-flow)}",
    "gap": r"h = \frac{2 k\,(k_{eff}/k)}{D \ln(r_2/r_1)}\quad\text{(gas gap: conduction, or Raithby--Hollands)}",
}

#: Rules that are not one convection method's own, as LaTeX: the gas gap's oil film (docs/model.md §7) and the guide's
#: return flow (§5).
OTHER_LATEX = {
    "oil_film": r"h = \frac{Nu_\delta\, k}{\delta},\; Nu_\delta = 1.88,\; \delta = \left(\frac{3 \nu^2 Re_f}{4 g}\right)^{1/3}"
                r"\quad\text{(gap with gas\_gap = oil\_film: Nusselt's laminar falling film)}",
    "guide_return": r"G = \rho\,c_p\,Q\quad\text{(oil returning past the rod guide, flow } Q = "
                    r"oil.guide\_return\_ml\_s\text{; a conduction from the oil to the guide segment)}",
}


def validity_message(fractions: dict, physics: str | None = None, worst: int = 4) -> str:
    """The lines a run prints about its correlations' validity ranges: what the numbers mean and what to do.

    ``fractions``: {path: fraction of the run outside the range of the correlation that sets its h}
    (:func:`fvthermal.damper.validity.validity_fractions`); ``physics``: the configuration's preset. Empty when
    no path left its range.
    """
    out = sorted(((k, v) for k, v in (fractions or {}).items() if v > 0), key=lambda kv: -kv[1])
    if not out:
        return ""
    always = sum(1 for _, v in out if v >= 0.995)
    head = (f"Correlations outside their validity range: {len(out)} of {len(fractions)} convection paths "
            f"({always} of them all the time); worst: " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in out[:worst]))
    lines = [head,
             "  Meaning: the Nusselt correlation that sets h on these paths is used beyond the Reynolds/Rayleigh "
             "range it was published for (docs/model.md §7), so their h, and the temperatures, carry an "
             "uncertainty the run cannot bound; the energy balance is unaffected."]
    if (physics or "paper") == "paper":
        lines.append("  What to do: nothing, to reproduce the paper (its choice); for a design number run with "
                     "--physics recommended (regime-aware correlations) and compare, or calibrate against a "
                     "measurement (fvthermal calibrate). Every path's fraction: --json, validity_outside_fraction.")
    else:
        lines.append("  What to do: compare with a measurement (fvthermal calibrate) or bound the effect with "
                     "fvthermal uncertainty; every path's fraction: --json, validity_outside_fraction.")
    return "\n".join(lines)


def _tt(name: str) -> str:
    return r"\texttt{" + str(name).replace("_", r"\_").replace("#", r"\#").replace("%", r"\%").replace("&", r"\&") + "}"


def _num(v: float) -> str:
    return f"{v:.4g}"


def path_rules(model) -> list:
    """One dict per path of the model: name, type, ends, correlation (method), area or conductance rule (text)."""
    c = model.compiler
    sig = c.signal
    rows = {}
    order = [("convection", e) for e in c.conv] + [("sliding", e) for e in c.slide] + [("radiation", e) for e in c.rad]
    for k, (kind, e) in enumerate(order):
        name = e[0]
        moving = k in set(sig.var.tolist()) | set(sig.var_T.tolist())
        if moving:
            rule = (f"{_num(sig.mult[k])} * overlap([{_num(sig.s_lo[k])}, {_num(sig.s_hi[k])}] + {_num(sig.s1[k])} x, "
                    f"[{_num(sig.a0[k])} + {_num(sig.a1[k])} x, {_num(sig.b0[k])} + {_num(sig.b1[k])} x])")
        else:
            rule = f"{_num(sig.const_val[k])} (constant)"
        rows[name] = {"kind": kind, "method": e[3] if kind == "convection" else None, "rule": rule, "moving": moving}
    G_ret = guide_return_G(model)
    if G_ret:  # the compiler's guide return path (fvthermal/damper/compiler.py _guide_return)
        rows[c.info["guide_return_path"]] = {"kind": "conduction", "method": None, "moving": False,
                                             "rule": f"guide_return: G = rho c_p Q = {_num(G_ret)} W/K (constant)"}
    out = []
    for name, p in model.network.paths.items():
        ends = model.network.ends(p)
        a, b = ends if len(ends) == 2 else (ends[0], "")
        r = rows.get(name, {})
        out.append({"name": name, "type": type(p).__name__.lower(), "a": a, "b": b, "method": r.get("method"),
                    "rule": r.get("rule", "constant"), "moving": r.get("moving", False)})
    return out


def guide_return_G(model) -> float:
    """The guide return path's conductance [W/K] (0 without one: ``oil.guide_return_ml_s`` = 0)."""
    return float((getattr(model.compiler, "info", None) or {}).get("guide_return_W_K") or 0.0)


def latex_document(model) -> str:
    """A compilable LaTeX document of ``model``'s volumes, paths and energy equations."""
    net = model.network
    eq = net.equations()
    lay = model.geometry
    mats = {}
    for p in lay.parts.values():
        for n in p.names:
            mats[n] = p.material.name
    lines = [r"\documentclass[10pt]{article}", r"\usepackage[margin=2cm,landscape]{geometry}", r"\usepackage{amsmath}",
             r"\usepackage{longtable}", r"\allowdisplaybreaks", r"\begin{document}",
             r"\section*{" + _tt(lay.name) + r": energy equations}",
             "Layout " + _tt(lay.name) + ": " + lay.spec.description.replace("&", r"\&").replace("_", r"\_") + ".",
             r"Units: SI; $x$ is the rod extension (positive in rebound), $\dot x$ its speed.", "",
             r"\subsection*{Volumes}", r"\begin{longtable}{llrl}", r"volume & kind & mass [kg] or C [J/K] & material \\ \hline"]
    for name, v in net.volumes.items():
        kind = "liquid" if isinstance(v, Liquid) else "gas" if isinstance(v, Gas) else "solid" if isinstance(v, Solid) else "junction"
        size = getattr(v, "mass0", None) or getattr(v, "mass", None)
        size = _num(size) if isinstance(size, (int, float)) else (_num(v.C) + " J/K" if hasattr(v, "C") else "")
        lines.append(f"{_tt(name)} & {kind} & {size} & {_tt(mats.get(name, '-'))} \\\\")
    lines += [r"\end{longtable}", r"\subsection*{Convection methods}", r"\begin{itemize}"]
    for m, tex in METHOD_LATEX.items():
        lines.append(r"\item " + _tt(m) + f": ${tex}$")
    lines.append(r"\item " + _tt("oil_film") + f": ${OTHER_LATEX['oil_film']}$")
    if guide_return_G(model):
        lines.append(r"\item " + _tt("guide_return") + f": ${OTHER_LATEX['guide_return']}$")
    lines += [r"\end{itemize}", r"\subsection*{Paths}",
              r"Areas [m$^2$] and sliding conductances [W/K] are a multiplier times the overlap length of two intervals "
              r"that move linearly with $x$ (exact at any subdivision), or constant.",
              r"\begin{longtable}{lllll}", r"path & type & from & to & correlation; area or conductance rule \\ \hline"]
    for r in path_rules(model):
        rule = (_tt(r["method"]) + "; " if r["method"] else "") + _tt(r["rule"])
        lines.append(f"{_tt(r['name'])} & {r['type']} & {_tt(r['a'])} & {_tt(r['b'])} & {rule} \\\\")
    lines += [r"\end{longtable}", r"\subsection*{Energy equations}"]
    for v in eq.volumes:  # broken between terms to fit the page (landscape letter, 2 cm margins: 678 pt)
        lines += [f"% {v}", r"\begin{align*}", eq.latex_aligned(v, EQUATION_WIDTH_PT), r"\end{align*}"]
    lines.append(r"\end{document}")
    return "\n".join(lines) + "\n"
