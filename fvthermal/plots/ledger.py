"""The energy ledger as stacked bars (``ledger.png``) and its labels: volumes, sources and boundaries in words."""

from __future__ import annotations

import re
from pathlib import Path

from ..results import LoadedResult
from .common import _as_loaded, _figure, _save, _title

__all__ = [
    "VOLUME_NAMES",
    "boundary_label",
    "ledger_figure",
    "ledger_groups",
    "plot_ledger",
    "source_label",
    "volume_label",
]


_GROUPS = (("oil", re.compile(r"rco|bco|reco")), ("gas", re.compile(r"air")), ("rod", re.compile(r"r\d+")),
           ("tubes", re.compile(r"pt\d*|rt\d+")), ("piston and band", re.compile(r"p|ptfe")),
           ("rod guide", re.compile(r"g\d+")), ("base valve", re.compile(r"bv")),
           ("test machine", re.compile(r"clamp\..+\.machine")))


def ledger_groups(stored_by_volume_J: dict) -> dict:
    """Energy stored [J] per group: oil (rco, bco, reco), gas (air), rod (r*), tubes (pt*, rt*), piston and band
    (p, ptfe), rod guide (g*), base valve (bv), test machine (clamp.*.machine); any other volume under its own name.

    >>> ledger_groups({"rco": 1.0, "air": 2.0, "r1": 3.0, "r2": 1.0, "pt": 4.0, "rt1": 1.0, "g1": 5.0, "fp": 0.5})
    {'oil': 1.0, 'gas': 2.0, 'rod': 4.0, 'tubes': 5.0, 'rod guide': 5.0, 'fp': 0.5}
    """
    out = {}
    for name, E in stored_by_volume_J.items():
        group = next((g for g, rx in _GROUPS if rx.fullmatch(name)), name)
        out[group] = out.get(group, 0.0) + float(E)
    order = [g for g, _ in _GROUPS]
    return dict(sorted(out.items(), key=lambda kv: order.index(kv[0]) if kv[0] in order else len(order)))


def _species(loaded: LoadedResult) -> str | None:
    gas = (loaded.config or {}).get("gas") or {}
    sp = gas.get("species") if isinstance(gas, dict) else None
    return str(sp) if sp else None


#: Readable names of the volumes the ledger names (the built-in layouts'; any other volume keeps its name).
VOLUME_NAMES = {"rco": "rebound-chamber oil", "bco": "compression-chamber oil", "cco": "compression-chamber oil",
                "reco": "reservoir oil", "air": "gas", "gas": "gas", "p": "piston", "ptfe": "piston band",
                "bv": "base valve", "pt": "pressure tube"}


def volume_label(name: str) -> str:
    """A volume's name for people: ``rco`` -> "rebound-chamber oil", ``g1`` -> "rod guide 1", ``r2`` -> "rod 2".

    >>> volume_label("rco"), volume_label("g2"), volume_label("rt3"), volume_label("x9")
    ('rebound-chamber oil', 'rod guide 2', 'reserve tube 3', 'x9')
    """
    if name in VOLUME_NAMES:
        return VOLUME_NAMES[name]
    for rx, what in ((r"g(\d+)", "rod guide"), (r"rt(\d+)", "reserve tube"), (r"pt(\d+)", "pressure tube"),
                     (r"r(\d+)", "rod")):
        m = re.fullmatch(rx, name)
        if m:
            return f"{what} {m.group(1)}"
    return name


def source_label(name: str, species: str | None, n_gas_work: int = 1) -> str:
    """A heat source's label in the ledger, in words: the damping power into a chamber's oil, the seal friction
    into a volume, the gas's compression work by the gas's species.

    >>> source_label("air.work", "N2"), source_label("air.work", "N2", 2), source_label("power:rco", "N2")
    ('gas compression work (N2)', 'gas compression work (N2 in gas)', 'damping work into the rebound-chamber oil')
    >>> source_label("friction:g1", None)
    'seal friction into rod guide 1'
    """
    if name.endswith(".work"):
        volume = name[: -len(".work")]
        what = species or volume_label(volume)
        return f"gas compression work ({what})" if n_gas_work == 1 else f"gas compression work ({what} in {volume_label(volume)})"
    kind, sep, vol = name.partition(":")
    if sep and kind == "power":
        return f"damping work into the {volume_label(vol)}"
    if sep and kind == "friction":
        return f"seal friction into {volume_label(vol)}"
    return name


def boundary_label(name: str) -> str:
    """A boundary's label: ``amb`` -> "to the ambient air", ``clamp.top`` -> "to clamp top (test machine)".

    >>> boundary_label("amb"), boundary_label("clamp.top")
    ('to the ambient air', 'to clamp top (test machine)')
    """
    if name == "amb":
        return "to the ambient air"
    if name.startswith("clamp."):
        return f"to clamp {name[len('clamp.'):]} (test machine)"
    return f"to {name}"


def _palette(n: int, family: str) -> list:
    """``n`` distinct colours of one family (inputs warm, stores cool, losses grey-violet)."""
    from matplotlib import colormaps

    cmap = colormaps[{"in": "autumn", "stored": "viridis", "lost": "Greys"}[family]]
    if family == "lost":
        return [cmap(0.8 - 0.4 * i / max(n - 1, 1)) for i in range(n)]
    if family == "in":  # red to orange (the yellow end is unreadable on white)
        return [cmap(0.6 * i / max(n - 1, 1)) for i in range(n)]
    return [cmap(0.15 + 0.8 * i / max(n - 1, 1)) for i in range(n)]


def _stack(ax, x, items, width=0.6):
    """Stacked bar at ``x``: positive parts upward from 0, negative ones downward."""
    up = down = 0.0
    for label, value, colour in items:
        if value >= 0:
            ax.bar(x, value, width, bottom=up, color=colour, label=label, edgecolor="white", linewidth=0.5)
            up += value
        else:
            ax.bar(x, value, width, bottom=down, color=colour, label=label, edgecolor="white", linewidth=0.5, hatch="//")
            down += value
    return up + down


def ledger_figure(result):
    """The figure of :func:`plot_ledger` (a :class:`matplotlib.figure.Figure`)."""
    loaded = _as_loaded(result)
    led = loaded.solution.ledger
    fig = _figure(8.0, 5.0)
    ax = fig.add_subplot()
    species = _species(loaded)
    n_work = sum(1 for n in led.sources_J if n.endswith(".work"))
    scale, unit = (1e3, "kJ") if max(abs(led.input_J), abs(led.stored_J), 1.0) > 1e4 else (1.0, "J")
    src = [(f"in: {source_label(n, species, n_work)}", v / scale) for n, v in led.sources_J.items() if v != 0.0]
    sto = [(f"stored: {g if g != 'gas' or not species else f'gas ({species})'}", v / scale)
           for g, v in ledger_groups(led.stored_by_volume_J).items() if v != 0.0]
    los = [(f"lost: {boundary_label(n)}", v / scale) for n, v in led.boundaries_J.items() if v != 0.0]
    bars = [(name, [(lab, v, c) for (lab, v), c in zip(items, _palette(len(items), fam))])
            for name, fam, items in (("input", "in", src), ("stored", "stored", sto), ("lost", "lost", los))]
    for x, (name, items) in enumerate(bars):
        total = _stack(ax, x, items)
        ax.annotate(f"{total:.4g} {unit}", (x, max(total, 0.0)), ha="center", va="bottom", fontsize="small",
                    xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(range(len(bars)), [b[0] for b in bars])
    ax.set_ylabel(f"energy [{unit}]")
    ax.axhline(0.0, color="0.2", lw=0.8)
    ax.set_title(_title(loaded, f"energy ledger (residual {led.residual:.2g})").replace(": ", ":\n", 1), fontsize="medium")
    ax.grid(True, axis="y", alpha=0.3)
    if any(items for _, items in bars):
        ax.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.01, 0.5))
    return fig


def plot_ledger(loaded, out_png) -> Path:
    """The energy ledger as stacked bars [J or kJ]: input per source, stored per group, lost per boundary.

    Groups of the stored energy: :func:`ledger_groups`. Negative parts (a
    volume that cooled, a boundary that gave heat) are hatched below zero.

    Returns
    -------
    Path
        ``out_png``.
    """
    return _save(ledger_figure(loaded), out_png)
