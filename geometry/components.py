"""Damper layouts as data: parts, fluid spaces and the rules that connect them.

A *layout* (a TOML file, see ``fvthermal/data/layouts/``) describes a damper
without code (docs/model.md §11):

* **parts**: solid bodies of revolution with a *frame* (the body, the rod, or
  a floating piston: the frame's origin is an affine function of the stroke
  ``x``), an axial *extent* in that frame, inner and outer radii (the outer
  radius may depend on the axial position ``z``), a material and a
  subdivision; each part has the surfaces ``outer``, ``inner`` (when
  ``r_in > 0``), ``top`` and ``bottom``;
* **fluid spaces**: oil chambers, a gas space and the ambient air, each an
  axial interval ``[lo(x), hi(x)]`` of the body frame times a cross-section
  ``area`` (so its volume is exact at every stroke);
* **axes** (``[[axis]]``): every part and fluid space lies on one axis, the
  body's own (``main``) unless it names another; an axis is a line parallel to
  the main one at a distance ``offset`` [m] and an azimuth ``angle_deg``, with
  the same axial datum ``z``. Overlaps, radial contacts, wetted lengths and
  ``within`` are computed between parts and spaces of one axis only; parts on
  two axes are checked for clearance (their axes must be farther apart than
  their outer radii where their extents meet). A piggyback or remote
  reservoir is its own axis joined to the body by a stream (a hose);
* **rules** (``wets``, ``contact``, ``radiation``, ``stream``, ``power``):
  kept as data here and turned into heat paths by the composition layer's
  layout compiler (``fvthermal.damper.compiler``).

Every bound is affine in ``x``, so every overlap of a segment with a fluid
space or with another segment is piecewise linear in ``x`` and its extrema
over the stroke are found exactly (:func:`overlap_extrema`). This package
resolves a layout against a configuration (numbers, segments, radii,
materials) and validates it before any network exists.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .expressions import ExpressionError, affine, evaluate, names_used
from .subdivision import GeometryError, Segments, parse_subdivision

__all__ = ["LayoutSpec", "ResolvedLayout", "ResolvedPart", "ResolvedFluid", "overlap_extrema", "layout_from_dict",
           "FLUID_KINDS", "SURFACES", "MAIN_AXIS"]

FLUID_KINDS = ("oil", "gas", "ambient")
SURFACES = ("outer", "inner", "top", "bottom")
MAIN_AXIS = "main"  #: the body's own axis (offset 0): parts and fluids that name no axis lie on it
_TOL = 1e-12

_TOP_KEYS = {"layout", "defaults", "derived", "check", "kinematics", "part", "fluid", "wets", "contact", "radiation",
             "stream", "power", "profiles", "adiabatic", "ranges", "expansion", "axis",
             "guide_return"}
_PART_KEYS = {"name", "label", "frame", "extent", "r_in", "r_out", "material", "subdivision", "breakpoints", "names",
              "first_index", "single_name", "refinable", "axis"}
_FLUID_KEYS = {"name", "label", "kind", "z", "area", "within", "axis"}
_AXIS_KEYS = {"name", "label", "offset", "angle_deg"}


def _keys(d, allowed, where):
    if not isinstance(d, dict):
        raise GeometryError(f"{where}: must be a table")
    bad = sorted(set(d) - allowed)
    if bad:
        raise GeometryError(f"{where}: unknown key {bad[0]!r}; allowed: {', '.join(sorted(allowed))}")


@dataclass(frozen=True)
class LayoutSpec:
    """A layout as read from its file (expressions not yet evaluated)."""

    name: str
    description: str
    source: str
    tree: dict

    @property
    def parts(self) -> list:
        return self.tree.get("part", [])

    @property
    def fluids(self) -> list:
        return self.tree.get("fluid", [])

    @property
    def defaults(self) -> dict:
        return self.tree.get("defaults", {})

    def part_names(self) -> list:
        return [p["name"] for p in self.parts]

    def refinable_parts(self) -> list:
        return [p["name"] for p in self.parts if p.get("refinable", True)]


def layout_from_dict(tree: dict, where: str = "layout") -> LayoutSpec:
    """Check the structure of a layout tree (keys, names) and wrap it."""
    _keys(tree, _TOP_KEYS, where)
    head = tree.get("layout", {})
    if not isinstance(head, dict) or "name" not in head:
        raise GeometryError(f"{where}: a [layout] table with a name is required")
    seen = set()
    for kind, allowed in (("part", _PART_KEYS), ("fluid", _FLUID_KEYS)):
        items = tree.get(kind, [])
        if not isinstance(items, list) or not items:
            raise GeometryError(f"{where}: at least one [[{kind}]] is required")
        for i, d in enumerate(items):
            _keys(d, allowed, f"{where}: {kind}[{i}]")
            nm = d.get("name")
            if not isinstance(nm, str) or not nm.isidentifier():
                raise GeometryError(f"{where}: {kind}[{i}].name = {nm!r}: allowed: an identifier (letters, digits, _)")
            if nm in seen:
                raise GeometryError(f"{where}: {kind} {nm!r}: the name is used twice")
            seen.add(nm)
    for d in tree["fluid"]:
        if d.get("kind") not in FLUID_KINDS:
            raise GeometryError(f"{where}: fluid {d['name']!r}: kind = {d.get('kind')!r}, allowed: {', '.join(FLUID_KINDS)}")
    axes = tree.get("axis", [])
    if not isinstance(axes, list):
        raise GeometryError(f"{where}: axis must be an array of tables ([[axis]])")
    names = {MAIN_AXIS}
    for i, d in enumerate(axes):
        _keys(d, _AXIS_KEYS, f"{where}: axis[{i}]")
        nm = d.get("name")
        if not isinstance(nm, str) or not nm.isidentifier() or nm in names:
            raise GeometryError(f"{where}: axis[{i}].name = {nm!r}: allowed: a new identifier (not {', '.join(sorted(names))})")
        if "offset" not in d:
            raise GeometryError(f"{where}: axis {nm!r}: offset (the distance of its line from the main axis [m]) is required")
        names.add(nm)
    for kind in ("part", "fluid"):
        for d in tree[kind]:
            ax = d.get("axis", MAIN_AXIS)
            if kind == "fluid" and d["kind"] == "ambient" and "axis" in d:
                raise GeometryError(f"{where}: fluid {d['name']!r}: the ambient surrounds every axis; remove axis = {ax!r}")
            if ax not in names:
                raise GeometryError(f"{where}: {kind} {d['name']!r}: axis = {ax!r}: no such axis; axes: {', '.join(sorted(names))} "
                                    f"(declare it in [[axis]])")
    return LayoutSpec(head["name"], head.get("description", ""), head.get("source", ""), tree)


@dataclass(frozen=True)
class ResolvedPart:
    """A part with numbers: frame ``z_body = o0 + o1 x + s``, segment edges in its frame, radii per segment."""

    name: str
    label: str
    frame: tuple
    segments: Segments
    r_in: np.ndarray
    r_out: np.ndarray
    material: object
    axis: str = MAIN_AXIS

    @property
    def edges(self):
        return self.segments.edges

    @property
    def names(self):
        return self.segments.names

    @property
    def moving(self) -> bool:
        return self.frame[1] != 0.0

    def section_areas(self) -> np.ndarray:
        return math.pi * (self.r_out**2 - self.r_in**2)

    def masses(self) -> np.ndarray:
        return self.material.rho * self.section_areas() * self.segments.lengths


@dataclass(frozen=True)
class ResolvedFluid:
    """A fluid space ``[a0 + a1 x, b0 + b1 x]`` (body frame) of cross-section ``area``."""

    name: str
    label: str
    kind: str
    lo: tuple
    hi: tuple
    area: float
    within: str | None = None
    axis: str | None = MAIN_AXIS  # None: the ambient, around every axis

    def on_axis(self, axis: str) -> bool:
        """Whether this space can meet a part on ``axis`` (the ambient meets every axis)."""
        return self.axis is None or self.axis == axis

    def length(self, x):
        return (self.hi[0] - self.lo[0]) + (self.hi[1] - self.lo[1]) * np.asarray(x, dtype=float)

    def volume(self, x):
        return self.area * self.length(x)

    @property
    def dV_dx(self) -> float:
        return self.area * (self.hi[1] - self.lo[1])


def overlap_extrema(s_lo, s_hi, s1, a0, a1, b0, b1, x0, x1):
    """Exact (min, max) over ``x in [x0, x1]`` of the overlap of ``[s_lo + s1 x, s_hi + s1 x]`` with
    ``[a0 + a1 x, b0 + b1 x]`` (broadcasting). The overlap is piecewise linear in x with kinks where two ends
    meet, so its extrema lie at the stroke's ends or at those kinks.

    The candidates are taken one at a time (a running min and max: the same values as stacking them, with one
    array per candidate alive instead of six)."""
    s_lo, s_hi, s1, a0, a1, b0, b1 = (np.asarray(v, dtype=float) for v in (s_lo, s_hi, s1, a0, a1, b0, b1))
    shape = np.broadcast_shapes(s_lo.shape, s_hi.shape, s1.shape, a0.shape, a1.shape, b0.shape, b1.shape)
    x0, x1 = float(x0), float(x1)

    def overlap(X):
        return np.maximum(np.minimum(s_hi + s1 * X, b0 + b1 * X) - np.maximum(s_lo + s1 * X, a0 + a1 * X), 0.0)

    lo = hi = np.broadcast_to(overlap(x0), shape)
    ov = overlap(x1)
    lo, hi = np.minimum(lo, ov), np.maximum(hi, ov)
    with np.errstate(divide="ignore", invalid="ignore"):
        for e, c0, c1 in ((s_lo, a0, a1), (s_hi, b0, b1), (s_hi, a0, a1), (s_lo, b0, b1)):
            moving = s1 != c1
            xk = np.clip(np.where(moving, (c0 - e) / np.where(moving, s1 - c1, 1.0), x0), x0, x1)
            ov = overlap(xk)
            lo, hi = np.minimum(lo, ov), np.maximum(hi, ov)
    return np.broadcast_to(lo, shape).copy()[()], np.broadcast_to(hi, shape).copy()[()]


@dataclass
class ResolvedLayout:
    """A layout with the numbers of one configuration: namespace, parts, fluids, stroke and the rules (as data)."""

    spec: LayoutSpec
    ns: dict
    parts: dict
    fluids: dict
    stroke: tuple
    profiles: dict = field(default_factory=dict)
    geometry_keys: set = field(default_factory=set)
    axes: dict = field(default_factory=lambda: {MAIN_AXIS: (0.0, 0.0)})  # name -> (X, Y) of its line [m]

    def axis_distance(self, a: str, b: str) -> float:
        """The distance [m] between two (parallel) axes."""
        (xa, ya), (xb, yb) = self.axes[a], self.axes[b]
        return math.hypot(xa - xb, ya - yb)

    @property
    def name(self):
        return self.spec.name

    @property
    def rules(self) -> dict:
        return self.spec.tree

    def ev(self, text, where, **extra):
        return evaluate(text, {**self.ns, **extra} if extra else self.ns, where)

    # ------------------------------------------------------------ surfaces
    def surface(self, ref: str, where: str):
        """``"part.side"`` -> (ResolvedPart or ResolvedFluid, side)."""
        if not isinstance(ref, str) or ref.count(".") != 1:
            raise GeometryError(f"{where}: surface {ref!r}: allowed: 'part.outer|inner|top|bottom' or 'fluid.top|bottom'")
        owner, side = ref.split(".")
        if side not in SURFACES:
            raise GeometryError(f"{where}: surface {ref!r}: side {side!r}, allowed: {', '.join(SURFACES)}")
        if owner in self.parts:
            p = self.parts[owner]
            if side == "inner" and not np.any(p.r_in > 0):
                raise GeometryError(f"{where}: surface {ref!r}: part {owner!r} is solid (r_in = 0), it has no inner surface")
            return p, side
        if owner in self.fluids and side in ("top", "bottom"):
            return self.fluids[owner], side
        raise GeometryError(f"{where}: surface {ref!r}: no part {owner!r}; parts: {', '.join(self.parts)}")

    # ------------------------------------------------------------ validation
    def check_wave(self, x_min: float, x_max: float, field: str = "test wave") -> None:
        lo, hi = self.stroke
        if x_min < lo - 1e-12 or x_max > hi + 1e-12:
            raise GeometryError(f"{field}: x reaches [{x_min:.4g}, {x_max:.4g}] m, allowed within the stroke [{lo:.4g}, {hi:.4g}] m")

    def validate(self, used_surfaces=()) -> None:
        """Refuse what cannot be a damper: empty or inverted spaces, spaces leaving their tube, parts overlapping in
        space, surfaces that touch nothing (not declared adiabatic)."""
        self.validate_spaces()
        self._check_overlaps()
        declared = set(self.rules.get("adiabatic", []))
        for name, p in self.parts.items():
            for side in SURFACES:
                if side == "inner" and not np.any(p.r_in > 0):
                    continue
                ref = f"{name}.{side}"
                if ref not in used_surfaces and ref not in declared:
                    raise GeometryError(f"part {name!r}: surface {ref!r} touches nothing; give it a rule (wets, contact, "
                                        f"radiation) or declare it in adiabatic = [...]")
        for ref in declared:
            self.surface(ref, "adiabatic")

    def _keys_of(self, texts) -> str:
        """The configuration keys (geometry.*) the expressions ``texts`` read, through the derived names."""
        derived = self.rules.get("derived", {})
        out, todo, seen = set(), list(texts), set()
        while todo:
            t = todo.pop()
            if not isinstance(t, str) or t in seen:
                continue
            seen.add(t)
            for n in _leaf_names(t, self.ns, keep_derived=True):
                if n in derived:
                    todo.append(derived[n])
                elif "." in n or n in self.geometry_keys:
                    out.add(n)
        return ", ".join(f"geometry.{n} = {_lookup(n, self.ns):.6g}" for n in sorted(out))

    def validate_spaces(self) -> None:
        """Every fluid space has a positive length over the whole stroke and stays within its tube."""
        x0, x1 = self.stroke
        zexpr = {d["name"]: d.get("z", []) for d in self.spec.fluids}
        for f in self.fluids.values():
            if f.kind == "ambient":
                continue
            for x in (x0, x1):
                if not f.length(x) > 0:
                    stroke = self.rules.get("kinematics", {}).get("stroke", "stroke_m")
                    raise GeometryError(f"fluid {f.name!r} ({f.label}): no {f.kind} left, length {float(f.length(x)):.4g} m at "
                                        f"x = {x:.4g} m; allowed: > 0 over the whole stroke [{x0:.4g}, {x1:.4g}] m"
                                        + (f" (stroke < {2 * float(f.length(0.0)) / abs(f.length(1.0) - f.length(0.0)):.4g} m)"
                                           if f.length(0.0) > 0 and f.length(1.0) != f.length(0.0) else "") + "; check "
                                        f"{self._keys_of([stroke])}, {self._keys_of(zexpr[f.name])}")
        for f in self.fluids.values():
            if f.within is not None:
                if f.within not in self.parts:
                    raise GeometryError(f"fluid {f.name!r}: within = {f.within!r}: no such part; parts: {', '.join(self.parts)}")
                p = self.parts[f.within]
                if p.axis != f.axis:
                    raise GeometryError(f"fluid {f.name!r}: within = {f.within!r}: the part lies on axis {p.axis!r}, the "
                                        f"fluid on axis {f.axis!r}; a fluid lies within a part of its own axis")
                for x in (x0, x1):
                    plo, phi = p.edges[0] + p.frame[0] + p.frame[1] * x, p.edges[-1] + p.frame[0] + p.frame[1] * x
                    flo, fhi = f.lo[0] + f.lo[1] * x, f.hi[0] + f.hi[1] * x
                    if flo < plo - 1e-9 or fhi > phi + 1e-9:
                        raise GeometryError(f"fluid {f.name!r} ({f.label}): [{flo:.4g}, {fhi:.4g}] m at x = {x:.4g} m leaves its "
                                            f"tube {f.within!r} [{plo:.4g}, {phi:.4g}] m; check {self._keys_of(zexpr[f.name])}")
        _run_checks(self.spec, self.ns, self.geometry_keys, late=True)

    def _check_overlaps(self) -> None:
        x0, x1 = self.stroke
        items = list(self.parts.values())
        for i, a in enumerate(items):
            for b in items[i + 1:]:
                if a.axis != b.axis:
                    self._check_clearance(a, b)
                    continue
                ra = np.stack([a.r_in, a.r_out], axis=1)[:, None, :]
                rb = np.stack([b.r_in, b.r_out], axis=1)[None, :, :]
                radial = np.minimum(ra[..., 1], rb[..., 1]) - np.maximum(ra[..., 0], rb[..., 0])
                # the axial overlap only of the pairs that overlap radially (elementwise: the same values), row-major
                I, J = np.nonzero(radial > 1e-9)
                if not len(I):
                    continue
                s_lo, s_hi = a.edges[:-1][I] + a.frame[0], a.edges[1:][I] + a.frame[0]
                z_lo, z_hi = b.edges[:-1][J] + b.frame[0], b.edges[1:][J] + b.frame[0]
                _, omax = overlap_extrema(s_lo, s_hi, a.frame[1], z_lo, b.frame[1], z_hi, b.frame[1], x0, x1)
                bad = np.flatnonzero(omax > 1e-9)
                if len(bad):
                    k = int(bad[0])
                    i_a, i_b = int(I[k]), int(J[k])
                    raise GeometryError(f"parts {a.name!r} ({a.names[i_a]}) and {b.name!r} ({b.names[i_b]}) overlap in space by "
                                        f"{float(omax[k]):.4g} m axially and {float(radial[i_a, i_b]):.4g} m radially "
                                        f"within the stroke")

    def _check_clearance(self, a, b) -> None:
        """Parts on two parallel axes: where their extents can meet over the stroke, the axes must be at least the sum
        of the outer radii apart (the parts' solids of revolution then never intersect)."""
        d = self.axis_distance(a.axis, b.axis)
        reach = a.r_out[:, None] + b.r_out[None, :]
        if not np.any(reach > d + 1e-9):
            return
        s_lo, s_hi = (a.edges[:-1] + a.frame[0])[:, None], (a.edges[1:] + a.frame[0])[:, None]
        z_lo, z_hi = (b.edges[:-1] + b.frame[0])[None, :], (b.edges[1:] + b.frame[0])[None, :]
        _, omax = overlap_extrema(s_lo, s_hi, a.frame[1], z_lo, b.frame[1], z_hi, b.frame[1], *self.stroke)
        bad = (omax > 1e-9) & (reach > d + 1e-9)
        if np.any(bad):
            i_a, i_b = map(int, np.argwhere(bad)[0])
            raise GeometryError(f"parts {a.name!r} ({a.names[i_a]}, axis {a.axis!r}) and {b.name!r} ({b.names[i_b]}, axis "
                                f"{b.axis!r}) overlap in space: their axes are {d:.4g} m apart, their outer radii add up to "
                                f"{float(reach[i_a, i_b]):.4g} m where their extents meet; allowed: an axis offset >= "
                                f"{float(reach[i_a, i_b]):.4g} m")


def resolve(spec: LayoutSpec, params: dict, subdivisions: dict, materials: dict, functions: dict | None = None) -> ResolvedLayout:
    """Evaluate a layout against configuration ``params`` (the tables expressions may read, e.g. ``geometry``'s
    content and ``heat_transfer``), ``subdivisions`` (part -> count or spec) and ``materials`` (name -> Material)."""
    ns = dict(params)
    geometry_keys = {k for k, v in params.items() if isinstance(v, (int, float))}
    ns.update(functions or {})
    for name, text in spec.tree.get("derived", {}).items():
        ns[name] = evaluate(text, ns, f"layout {spec.name!r}: derived.{name}")
    _run_checks(spec, ns, geometry_keys, late=False)  # the late ones need the fluid spaces checked first
    kin = spec.tree.get("kinematics", {})
    stroke = float(evaluate(kin.get("stroke", "stroke_m"), ns, f"layout {spec.name!r}: kinematics.stroke"))
    parts = {}
    for d in spec.parts:
        parts[d["name"]] = _resolve_part(spec, d, ns, subdivisions, materials)
    fluids = {}
    for d in spec.fluids:
        w = f"layout {spec.name!r}: fluid {d['name']!r}"
        z = d.get("z", ["-far", "far"])
        lo, hi = affine(z[0], ns, w + " z[0]"), affine(z[1], ns, w + " z[1]")
        area = float(evaluate(d.get("area", 0.0), ns, w + " area"))
        axis = None if d["kind"] == "ambient" else d.get("axis", MAIN_AXIS)
        fluids[d["name"]] = ResolvedFluid(d["name"], d.get("label", d["name"]), d["kind"], lo, hi, area, d.get("within"), axis)
    prof = {k: list(v) for k, v in spec.tree.get("profiles", {}).items()}
    axes = {MAIN_AXIS: (0.0, 0.0)}
    for d in spec.tree.get("axis", []):
        w = f"layout {spec.name!r}: axis {d['name']!r}"
        off = float(evaluate(d["offset"], ns, w + " offset"))
        ang = float(evaluate(d.get("angle_deg", 0.0), ns, w + " angle_deg"))
        if not (math.isfinite(off) and off > 0) or not math.isfinite(ang):
            raise GeometryError(f"{w}: offset = {off:.6g} m, angle_deg = {ang:.6g}; allowed: offset > 0 (the distance of the "
                                f"axis from the main axis), a finite angle")
        axes[d["name"]] = (off * math.cos(math.radians(ang)), off * math.sin(math.radians(ang)))
    return ResolvedLayout(spec, ns, parts, fluids, (-stroke / 2, stroke / 2), prof, geometry_keys, axes)


def _run_checks(spec, ns, geometry_keys, late: bool) -> None:
    """Evaluate the layout's ``[[check]]`` relations (those marked ``late`` or the others); refuse the first that
    fails, naming its message, its expression and the values of the configuration keys it reads."""
    for i, chk in enumerate(spec.tree.get("check", [])):
        if bool(chk.get("late")) != late or evaluate(chk["expr"], ns, f"layout {spec.name!r}: check[{i}]"):
            continue
        vals = ", ".join(f"{'geometry.' + n if ('.' in n or n in geometry_keys) else n} = {_lookup(n, ns):.6g}"
                         for n in sorted(_leaf_names(chk["expr"], ns)))
        raise GeometryError(f"geometry: {chk.get('message', chk['expr'])} (requires {chk['expr']}; {vals})")


def _leaf_names(text, ns, keep_derived=False):
    import ast

    out = set()
    for node in ast.walk(ast.parse(text, mode="eval")):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
            out.add(f"{node.value.id}.{node.attr}")
        elif isinstance(node, ast.Name) and (keep_derived or isinstance(ns.get(node.id), (int, float))):
            out.add(node.id)
    return out if keep_derived else {n for n in out if isinstance(_lookup(n, ns), (int, float))}


def _lookup(dotted, ns):
    node = ns
    for p in dotted.split("."):
        node = node.get(p) if isinstance(node, dict) else None
    return node


def _per_segment(text, ns, centres, where) -> np.ndarray:
    """An expression's value at each segment centre ``z``: once for all when it does not read ``z``."""
    if "z" not in names_used(text, where):
        return np.full(len(centres), float(evaluate(text, {**ns, "z": float(centres[0])}, where)))
    return np.array([float(evaluate(text, {**ns, "z": z}, where)) for z in centres])


def _numbered(pat: str, i0: int, n: int) -> tuple:
    """``pat.format(i=i0 + k)`` for k < n. A pattern of plain text around one ``{i}`` formats an int as ``str``: those
    names are joined directly (the same strings, about twice as fast; a refined part names ~10^5 segments)."""
    parts = pat.split("{i}")
    if len(parts) == 2 and not any(c in parts[0] + parts[1] for c in "{}"):
        head, tail = parts
        numbers = map(str, range(i0, i0 + n))
        return tuple(head + k + tail for k in numbers) if tail else tuple(map(head.__add__, numbers))
    return tuple(pat.format(i=i0 + i) for i in range(n))


def _resolve_part(spec, d, ns, subdivisions, materials) -> ResolvedPart:
    name = d["name"]
    w = f"layout {spec.name!r}: part {name!r}"
    frame = affine(d.get("frame", 0.0), ns, w + " frame")
    lo, hi = (float(evaluate(e, ns, w + f" extent[{i}]")) for i, e in enumerate(d["extent"]))
    if not hi > lo:
        raise GeometryError(f"part {name!r}: extent [{lo:.4g}, {hi:.4g}] m is empty; check the dimensions it is made of")
    bps = [float(evaluate(b, ns, w + " breakpoints")) for b in d.get("breakpoints", [])]
    sub = subdivisions.get(name, d.get("subdivision", 1)) if d.get("refinable", True) else d.get("subdivision", 1)
    edges = parse_subdivision(sub, field=f"subdivision.{name}").edges(lo, hi, bps, field=f"subdivision.{name}")
    n = len(edges) - 1
    if n == 1 and "single_name" in d:
        names = (d["single_name"],)
    else:
        pat, i0 = d.get("names", name + "{i}"), int(d.get("first_index", 1))
        names = _numbered(pat, i0, n)
    centres = 0.5 * (edges[:-1] + edges[1:])
    r_in, r_out = (_per_segment(e, ns, centres, w + " " + k) for e, k in ((d.get("r_in", 0.0), "r_in"), (d["r_out"], "r_out")))
    if np.any(r_in < 0) or np.any(r_out <= r_in):
        raise GeometryError(f"part {name!r}: radii r_in = {r_in.min():.4g} m, r_out = {r_out.min():.4g} m; allowed: 0 <= r_in < r_out")
    mat_name = evaluate(d.get("material", "'AISI1010'"), ns, w + " material")
    if mat_name not in materials:
        raise GeometryError(f"part {name!r}: material {mat_name!r} is unknown; known: {', '.join(sorted(materials))}")
    return ResolvedPart(name, d.get("label", name), frame, Segments(name, edges, names), r_in, r_out, materials[mat_name],
                        d.get("axis", MAIN_AXIS))


__all__ += ["resolve", "ExpressionError"]
