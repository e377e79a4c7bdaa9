"""A damper as a network of control volumes, built from a layout (docs/model.md §11).

:func:`build_model` resolves the configuration's layout (``layout =
"twintube"`` by default: Ramos et al. 2005's 17 volumes at the default
subdivision; ``"monotube"``; or a layout file) against its dimensions and
subdivision (package ``geometry``), and compiles it with the correlations and
properties (``correlations``), the clamps (``clamping``) and an excitation
into a :class:`~fvthermal.network.Network` (:mod:`fvthermal.damper.compiler`).
All time- and temperature-dependent coefficients come from *one* vectorised
signal function per model (:mod:`fvthermal.damper.signal`), evaluated once per
step, or once per period for the averaged solver (time vectorised).
"""

from __future__ import annotations

import gc
import math
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

import correlations as cr
import geometry as geo
from geometry.components import ResolvedLayout, resolve

from ..errors import ConfigError
from ..excitation import MultiSineCycle, SineSegment
from ..network import Network
from .compiler import LAYOUT_FUNCTIONS, LayoutCompiler
from .config import DamperConfig
from .force import ForceModel, ForceTable
from .layouts import load_layout

__all__ = ["DamperModel", "build_model", "describe_layout", "describe_layouts", "Probe", "resolve_layout"]


@dataclass(frozen=True)
class Probe:
    """A thermocouple at ``position`` [m] on ``part`` (reserve_tube: body frame z; rod: rod frame s)."""

    name: str
    part: str
    position: float


@dataclass
class DamperModel:
    """A built damper: its network, excitation, resolved layout (``geometry``), probes and what the signal needs."""

    config: DamperConfig
    geometry: ResolvedLayout
    segments: dict
    network: Network
    excitation: object
    probes: list
    T_amb: float
    T_initial: float
    duration: float
    oil: object
    force: ForceModel
    clamps: tuple = ()
    info: dict = field(default_factory=dict)

    @property
    def volume_names(self):
        return list(self.network.volumes)

    def compile(self):
        if getattr(self, "_compiled", None) is None:
            with gc_paused():
                self._compiled = self.network.compile()
        return self._compiled

    # ------------------------------------------------------------ probes and profiles
    def _chain(self, part: str) -> list:
        if part in self.geometry.profiles:
            return self.geometry.profiles[part]
        if part in self.geometry.parts:
            return [part]
        raise ConfigError(f"part {part!r}: no such part in layout {self.geometry.name!r}; parts: {', '.join(self.parts)}")

    def part_edges(self, part: str) -> np.ndarray:
        """Segment edges [m] of a part (or of a profile chain such as the twin-tube's ``reserve_tube``: base + wall)."""
        e = [self.geometry.parts[p].edges for p in self._chain(part)]
        return np.unique(np.concatenate(e))

    def _profile_index(self, part: str) -> tuple:
        """(segment centres [m], volume indices, volume names) of a part or profile chain, computed once."""
        cache = self.__dict__.setdefault("_profile_cache", {})
        if part not in cache:
            if "_index" not in cache:
                cache["_index"] = {n: i for i, n in enumerate(self.volume_names)}
            z, names = [], []
            for p in self._chain(part):
                segs = self.geometry.parts[p].segments
                z.extend(segs.centres)
                names.extend(segs.names)
            cache[part] = (np.asarray(z, dtype=float), np.array([cache["_index"][n] for n in names], dtype=np.int64), names)
        return cache[part]

    def part_profile(self, part: str, T_row) -> tuple:
        """(positions of segment centres [m, the part's frame], temperatures [K], volume names) of a part."""
        z, idx, names = self._profile_index(part)
        return z, np.asarray(T_row)[idx], list(names)

    @property
    def parts(self) -> list:
        """Names of the layout's parts and profile chains (``rod``, ``pressure_tube``, ``reserve_tube``...)."""
        return list(dict.fromkeys([*self.geometry.parts, *self.geometry.profiles]))

    def part_volumes(self, part: str) -> list:
        """Names of the volumes of ``part`` (e.g. ``"rod"`` -> ``["r1", "r2", "r3"]``)."""
        return self.part_profile(part, np.zeros(len(self.volume_names)))[2]

    def body_z(self, part: str, s):
        """Body-frame position [m] at mid-stroke of position ``s`` in ``part``'s frame."""
        return np.asarray(s, dtype=float) + self.geometry.parts[self._chain(part)[0]].frame[0]

    def probe_volume(self, probe: Probe) -> str:
        names = self.part_volumes(probe.part)
        edges = self.part_edges(probe.part)
        j = int(np.clip(np.searchsorted(edges, probe.position, side="right") - 1, 0, len(names) - 1))
        return names[j]

    def probe_weights(self, probe: Probe, mode: str | None = None) -> tuple:
        """(volume indices, weights): the probe reads ``weights @ T[indices]``. ``volume`` mode: the volume at the
        position; else linear between the two nearest segment centres, extended linearly beyond the outermost ones
        (exact for linear fields)."""
        mode = mode or self.config.get("probes.mode")
        cache = self.__dict__.setdefault("_profile_cache", {})
        key = ("probe", probe.name, probe.part, probe.position, mode)
        if key not in cache:
            cache[key] = self._probe_weights(probe, mode)
        return cache[key]

    def _probe_weights(self, probe, mode):
        z, idx, names = self._profile_index(probe.part)
        if mode == "volume":
            return np.array([idx[names.index(self.probe_volume(probe))]]), np.ones(1)
        if len(z) == 1:
            return idx[:1], np.ones(1)
        j = int(np.clip(np.searchsorted(z, probe.position, side="right") - 1, 0, len(z) - 2))
        # linear between the two nearest centres; beyond the first or last centre (near a part's end) the
        # nearest centre's value, never an extrapolation outside the range of the volumes read
        lam = min(1.0, max(0.0, (probe.position - z[j]) / (z[j + 1] - z[j])))
        return idx[j:j + 2], np.array([1.0 - lam, lam])

    def read_probes(self, T_row, mode: str | None = None) -> dict:
        """Probe temperatures [K] from one temperature row (interpolated at the position, or the volume there)."""
        T_row = np.asarray(T_row, dtype=float)
        return {p.name: float(T_row[i] @ w) for p, (i, w) in ((p, self.probe_weights(p, mode)) for p in self.probes)}

    def probe_histories(self, solution, mode: str | None = None) -> dict:
        T = np.asarray(solution.T, dtype=float)
        return {p.name: T[:, i] @ w for p, (i, w) in ((p, self.probe_weights(p, mode)) for p in self.probes)}

    def boundary_groups(self) -> dict:
        return {b: b for b in self.network.boundaries}


def _tables(cfg: DamperConfig):
    f = cfg.get("force")
    base = ForceTable(float(f["temperature_K"]), tuple(f["velocity_m_s"]), tuple(f["rebound_N"]), tuple(f["compression_N"]))
    extra = []
    for i, t in enumerate(f.get("tables", [])):
        allowed = {"temperature_K", "rebound_N", "compression_N", "velocity_m_s"}
        if not isinstance(t, dict) or set(t) - allowed:
            raise ConfigError(f"force.tables[{i}]: allowed keys {sorted(allowed)}")
        extra.append(ForceTable(float(t["temperature_K"]), tuple(t.get("velocity_m_s", f["velocity_m_s"])),
                                tuple(t["rebound_N"]), tuple(t["compression_N"])))
    return [base] + extra


def _materials(cfg: DamperConfig) -> dict:
    mats = dict(geo.MATERIALS)
    for mname, d in (cfg.get("materials") or {}).items():
        if not isinstance(d, dict):
            raise ConfigError(f"materials.{mname} must be a table")
        try:
            mats[mname] = geo.material_from_dict(mname, d)
        except geo.GeometryError as exc:
            raise ConfigError(str(exc)) from None
    return mats


def resolve_layout(cfg: DamperConfig) -> ResolvedLayout:
    """The configuration's layout with its numbers: parts, segments, fluid spaces (validated geometry)."""
    spec = load_layout(cfg.get("layout"))
    tree = cfg.resolved()
    params = dict(tree["geometry"])
    for section in ("heat_transfer", "dissipation", "gas", "oil"):
        params[section] = tree[section]
    try:
        return resolve(spec, params, dict(tree.get("subdivision", {})), _materials(cfg), LAYOUT_FUNCTIONS)
    except geo.GeometryError as exc:
        raise ConfigError(str(exc)) from None


def make_excitation(cfg: DamperConfig):
    """The test's x(t): the repeated wave of ``[[test.segment]]``, or a recorded signal (``test.signal_csv``)."""
    csv_path = cfg.get("test.signal_csv")
    if csv_path:
        from ..excitation import RecordedSignal, read_signal_csv

        t, x, F = read_signal_csv(csv_path, with_force=True)  # an optional F_N column prescribes the force
        return RecordedSignal(t, x, force=F, repeat=bool(cfg.get("test.signal_repeat")),
                              name=f"test.signal_csv = {str(csv_path)!r}")
    segs = [SineSegment(float(s["duration_s"]), tuple(map(float, s["amplitudes_m"])), tuple(map(float, s["frequencies_Hz"])))
            for s in cfg.get("test.segment")]
    return MultiSineCycle(segs, offset=float(cfg.get("test.offset_m")))


@contextmanager
def gc_paused():
    """Python's cyclic garbage collector paused (and restored) around a bulk build.

    A refined build creates ~10^6 small acyclic objects (volumes, paths, signal entries, names); each collection of
    the oldest generation walks all of them, which cost about a third of a 10^5-volume build (benchmarks/README.md). Nothing in a
    build needs the cycle collector: reference counting frees what it drops, and a collection runs once it resumes.

    What the build made lives as long as the model, so on leaving, every tracked object is moved to the oldest
    generation (``gc.freeze()`` then ``gc.unfreeze()``, skipped when the process keeps frozen objects of its own):
    otherwise the first young collection walks them all to find nothing to free (~0.15 s at 10^5 rod segments), and
    the next one again. Cyclic garbage that was young is then freed by the next full collection instead."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            if not gc.get_freeze_count():
                gc.freeze()
                gc.unfreeze()
            gc.enable()


def build_model(cfg: DamperConfig, excitation=None) -> DamperModel:
    """Build the damper network for configuration ``cfg`` (and an optional excitation object)."""
    with gc_paused():
        return _build_model(cfg, excitation)


def _build_model(cfg: DamperConfig, excitation=None) -> DamperModel:
    R = resolve_layout(cfg)
    try:
        R.validate_spaces()
    except geo.GeometryError as exc:
        raise ConfigError(str(exc)) from None
    ex = excitation if excitation is not None else make_excitation(cfg)
    if excitation is not None and cfg.get("test.signal_csv"):  # replaced (a car's motion), yet a bad file is refused
        make_excitation(cfg)
    xmin, xmax = ex.x_range()
    try:
        R.check_wave(xmin, xmax, "test.segment (x(t))")
    except geo.GeometryError as exc:
        raise ConfigError(str(exc)) from None
    T_amb = float(cfg.get("test.ambient_K"))
    T_ini = float(cfg.get("test.initial_K") or T_amb)
    o = cfg.resolved()["oil"]
    try:
        oil = cr.OilProperties.from_two_points(o["nu40_cSt"], 313.15, o["nu100_cSt"], 373.15,
                                               rho15=o["rho15_kg_m3"], alpha=o["alpha_per_K"], specific_gravity=o["specific_gravity"])
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"oil: {exc}") from None
    f = cfg.resolved()["force"]
    force = ForceModel(_tables(cfg), fade=f["fade"], viscosity=lambda T: oil.kinematic_viscosity(T, check=False),
                       fade_w=f["fade_w"], fade_m=f["fade_m"], fade_per_K=f["fade_per_K"], friction_N=f["friction_N"])
    comp = LayoutCompiler(R, cfg, ex, oil, force, T_amb, T_ini)
    try:
        net = comp.build()
    except geo.GeometryError as exc:
        raise ConfigError(str(exc)) from None
    model = DamperModel(cfg, R, {n: p.segments for n, p in R.parts.items()}, net, ex, [], T_amb, T_ini,
                        float(cfg.get("test.duration_s")), oil, force, tuple(comp.clamps), comp.info)
    seen = {}
    for i, p in enumerate(cfg.get("probe", [])):
        name = p["name"]
        if not isinstance(name, str) or not name.strip():
            raise ConfigError(f"probe[{i}].name = {name!r}; allowed: a non-empty name (it heads a column of probes.csv)")
        if name in seen:
            raise ConfigError(f"probe[{i}].name = {name!r} is also probe[{seen[name]}]'s; allowed: unique probe names "
                              "(one would be lost)")
        seen[name] = i
        if p["part"] not in model.parts:
            raise ConfigError(f"probe[{i}] {p['name']!r}: part = {p['part']!r} is not a part of layout {R.name!r}; "
                              f"allowed: {', '.join(model.parts)}")
        e = model.part_edges(p["part"])
        if not e[0] <= float(p["position_m"]) <= e[-1]:
            raise ConfigError(f"probe {p['name']!r}: position_m = {p['position_m']} outside the {p['part']} "
                              f"[{float(e[0])!r}, {float(e[-1])!r}] m")
        model.probes.append(Probe(p["name"], p["part"], float(p["position_m"])))
    model.compiler = comp
    from .limits import resolve_limits

    resolve_limits(model)  # a limit on a part that does not exist is refused here
    return model


def describe_layout(ref: str) -> dict:
    """A built-in layout (by name) or any layout file (by path): name, description, source, its file, the parts (with
    their axis and volumes), the fluid spaces (kind, axis), the axes, the streams, the configuration defaults it sets
    and the volumes at its default subdivision (the layout is compiled, so a bad file is refused here as in a run)."""
    from .config import load_config
    from .layouts import layout_file

    spec = load_layout(ref)
    model = build_model(load_config().with_overrides(layout=ref))
    R = model.geometry
    own = {k: v for k, v in spec.defaults.items() if k not in ("geometry", "probe")}
    return {"name": spec.name, "description": spec.description, "source": spec.source, "file": layout_file(ref),
            "parts": spec.part_names(), "fluids": [f["name"] for f in spec.fluids],
            "part_volumes": {n: list(p.names) for n, p in R.parts.items()},
            "part_axes": {n: p.axis for n, p in R.parts.items()},
            "fluid_kinds": {n: f.kind for n, f in R.fluids.items()},
            "fluid_axes": {n: f.axis for n, f in R.fluids.items()},
            "axes": {n: {"offset_m": math.hypot(*xy), "position_m": list(xy)} for n, xy in R.axes.items()},
            "streams": [{"name": s.get("name"), "from": s.get("from"), "to": s.get("to"), "rate": s.get("rate")}
                        for s in spec.tree.get("stream", [])],
            "defaults": own, "title": model.config.get("title"),
            "volumes": model.volume_names, "n_volumes": len(model.volume_names)}


def describe_layouts(refs=None) -> list:
    """One dict per layout (:func:`describe_layout`): the built-in ones, or the names and files ``refs``."""
    from .layouts import builtin_layouts

    return [describe_layout(r) for r in (builtin_layouts() if not refs else refs)]
