"""The twin-tube damper as a network of control volumes (Ramos et al. 2005; MODEL.md).

:func:`build_model` ties a configuration's geometry (package ``geometry``),
correlations and properties (``correlations``) and clamps (``clamping``) to an
excitation and builds a :class:`~fvthermal.network.Network`:

* volumes (MODEL.md §2): ``rco``, ``bco``, ``reco`` (liquids), ``air`` (gas),
  the pressure tube ``pt`` (or ``pt1..``), ``p``, ``ptfe``, ``bv``, the guide
  ``g1``, ``g2`` (or ``g1..gG``), the reserve tube base ``rt1`` and lateral
  ``rt2..``, the rod ``r1..rN``;
* heat paths (MODEL.md §6) by overlap of every segment with every zone it
  can meet during the stroke (§3), with the coefficients of
  :mod:`fvthermal.damper.heat`;
* the oil streams of §4, the dissipated power and kinetic-energy transfers of
  §5, the gas compression work (engine), and the clamps' conduction paths.

All time- and temperature-dependent coefficients come from *one* vectorised
signal function per model (``damper`` signal group), evaluated once per step
(or once per period for the averaged solver, with time vectorised).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

import correlations as cr
import geometry as geo

from ..errors import ConfigError
from ..network import Network
from ..excitation import MultiSineCycle, SineSegment
from .config import DamperConfig
from .force import ForceModel, ForceTable
from .builder import CHAMBERS, _Builder

__all__ = ["DamperModel", "build_model", "Probe", "CHAMBERS"]




@dataclass(frozen=True)
class Probe:
    """A thermocouple at ``position`` [m] on ``part`` (reserve_tube: body frame z; rod: rod frame s)."""

    name: str
    part: str
    position: float


@dataclass
class DamperModel:
    """A built damper: its network, excitation, geometry, probes and what the signal function needs."""

    config: DamperConfig
    geometry: geo.TwinTubeGeometry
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
            self._compiled = self.network.compile()
        return self._compiled

    # ------------------------------------------------------------ probes and profiles
    def part_profile(self, part: str, T_row) -> tuple:
        """(positions of segment centres [m], temperatures [K]) of a part from a temperature row."""
        idx = {n: i for i, n in enumerate(self.volume_names)}
        if part == "reserve_tube":
            segs = self.segments["reserve_tube"]
            z = np.concatenate([[self.geometry.base_thickness / 2], segs.centres])
            names = ["rt1", *segs.names]
        else:
            segs = self.segments[part]
            z, names = segs.centres, list(segs.names)
        return z, np.asarray([T_row[idx[n]] for n in names]), names

    @property
    def parts(self) -> list:
        """Names of the segmented parts (``rod``, ``pressure_tube``, ``reserve_tube``, ``rod_guide``...)."""
        return list(self.segments)

    def part_volumes(self, part: str) -> list:
        """Names of the volumes of ``part`` (e.g. ``"rod"`` -> ``["r1", "r2", "r3"]``)."""
        if part not in self.segments:
            raise ConfigError(f"part {part!r}: no such part; parts: {', '.join(self.parts)}")
        return self.part_profile(part, np.zeros(len(self.volume_names)))[2]

    def probe_volume(self, probe: Probe) -> str:
        z, _, names = self.part_profile(probe.part, np.zeros(len(self.volume_names)))
        if probe.part == "reserve_tube":
            edges = np.concatenate([[0.0], self.segments["reserve_tube"].edges])
        else:
            edges = self.segments[probe.part].edges
        j = int(np.clip(np.searchsorted(edges, probe.position, side="right") - 1, 0, len(names) - 1))
        return names[j]

    def read_probes(self, T_row, mode: str | None = None) -> dict:
        """Probe temperatures [K] from one temperature row (interpolated at the position, or the volume there)."""
        mode = mode or self.config.get("probes.mode", "interpolated")
        out = {}
        idx = {n: i for i, n in enumerate(self.volume_names)}
        for p in self.probes:
            if mode == "volume":
                out[p.name] = float(T_row[idx[self.probe_volume(p)]])
            else:
                z, Tz, _ = self.part_profile(p.part, T_row)
                out[p.name] = float(_interp_linear_ends(p.position, z, Tz))
        return out

    def probe_histories(self, solution, mode: str | None = None) -> dict:
        rows = [self.read_probes(r, mode) for r in solution.T]
        return {p.name: np.array([r[p.name] for r in rows]) for p in self.probes}

    def boundary_groups(self) -> dict:
        return {b: b for b in self.network.boundaries}


def _interp_linear_ends(x, xp, fp):
    """Piecewise-linear through (xp, fp), extended linearly beyond the outermost points (exact for linear fields)."""
    xp, fp = np.asarray(xp, float), np.asarray(fp, float)
    if len(xp) == 1:
        return fp[0]
    if x < xp[0]:
        return fp[0] + (x - xp[0]) * (fp[1] - fp[0]) / (xp[1] - xp[0])
    if x > xp[-1]:
        return fp[-1] + (x - xp[-1]) * (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
    return np.interp(x, xp, fp)


_GEOMETRY_KEYS = {
    "rod_d": "geometry.rod.d_m", "rod_length": "geometry.rod.length_m", "rod_exposed_mid_stroke": "geometry.rod.exposed_mid_stroke_m",
    "pt_d_in": "geometry.pressure_tube.d_in_m", "pt_d_out": "geometry.pressure_tube.d_out_m", "pt_length": "geometry.pressure_tube.length_m",
    "rt_d_in": "geometry.reserve_tube.d_in_m", "rt_d_out": "geometry.reserve_tube.d_out_m", "rt_length": "geometry.reserve_tube.length_m",
    "base_thickness": "geometry.reserve_tube.base_thickness_m", "piston_height": "geometry.piston.height_m",
    "band_thickness": "geometry.piston.band_thickness_m", "guide_spigot_length": "geometry.rod_guide.spigot_length_m",
    "base_valve_height": "geometry.base_valve.height_m", "stroke": "geometry.stroke_m",
    "reserve_oil_level_mid": "geometry.reserve_oil_level_mid_m",
}


def _config_message(msg: str) -> str:
    """Name configuration keys, not dataclass fields, in a geometry message."""
    import re

    def rep(m):
        return _GEOMETRY_KEYS.get(m.group(1), m.group(0))

    msg = re.sub(r"geometry\.([a-z_]+)", lambda m: _GEOMETRY_KEYS.get(m.group(1), m.group(0)), msg)
    return re.sub(r"\b(" + "|".join(sorted(_GEOMETRY_KEYS, key=len, reverse=True)) + r")\b(?= =)", rep, msg)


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


def _material(cfg, name, where):
    mats = dict(geo.MATERIALS)
    for mname, d in (cfg.get("materials") or {}).items():
        if not isinstance(d, dict):
            raise ConfigError(f"materials.{mname} must be a table")
        mats[mname] = geo.material_from_dict(mname, d)
    if name not in mats:
        raise ConfigError(f"{where} = {name!r}: unknown material; known: {', '.join(sorted(mats))}")
    return mats[name]


def make_geometry(cfg: DamperConfig) -> geo.TwinTubeGeometry:
    g = cfg.get("geometry")
    try:
        return geo.TwinTubeGeometry(
            rod_d=g["rod"]["d_m"], rod_length=g["rod"]["length_m"], rod_exposed_mid_stroke=g["rod"]["exposed_mid_stroke_m"],
            pt_d_in=g["pressure_tube"]["d_in_m"], pt_d_out=g["pressure_tube"]["d_out_m"], pt_length=g["pressure_tube"]["length_m"],
            rt_d_in=g["reserve_tube"]["d_in_m"], rt_d_out=g["reserve_tube"]["d_out_m"], rt_length=g["reserve_tube"]["length_m"],
            base_thickness=g["reserve_tube"]["base_thickness_m"],
            piston_height=g["piston"]["height_m"], band_thickness=g["piston"]["band_thickness_m"],
            guide_spigot_length=g["rod_guide"]["spigot_length_m"], base_valve_height=g["base_valve"]["height_m"],
            stroke=g["stroke_m"], reserve_oil_level_mid=g["reserve_oil_level_mid_m"],
            rod_material=_material(cfg, g["rod"].get("material", "C45"), "geometry.rod.material"),
            tube_material=_material(cfg, g["reserve_tube"].get("material", "AISI1010"), "geometry.reserve_tube.material"),
            piston_material=_material(cfg, g["piston"].get("material", "sintered_Fe"), "geometry.piston.material"),
            band_material=_material(cfg, g["piston"].get("band_material", "PTFE"), "geometry.piston.band_material"),
            guide_material=_material(cfg, g["rod_guide"].get("material", "sintered_Fe"), "geometry.rod_guide.material"),
            base_valve_material=_material(cfg, g["base_valve"].get("material", "sintered_Fe"), "geometry.base_valve.material"),
        )
    except geo.GeometryError as exc:
        raise ConfigError(_config_message(str(exc))) from None


def make_excitation(cfg: DamperConfig):
    """The test's x(t): the repeated wave of ``[[test.segment]]``, or a recorded signal (``test.signal_csv``)."""
    csv_path = cfg.get("test.signal_csv")
    if csv_path:
        from ..excitation import RecordedSignal, read_signal_csv

        t, x = read_signal_csv(csv_path)
        return RecordedSignal(t, x)
    segs = [SineSegment(float(s["duration_s"]), tuple(map(float, s["amplitudes_m"])), tuple(map(float, s["frequencies_Hz"])))
            for s in cfg.get("test.segment")]
    return MultiSineCycle(segs, offset=float(cfg.get("test.offset_m", 0.0)))


def build_model(cfg: DamperConfig, excitation=None) -> DamperModel:
    """Build the damper network for configuration ``cfg`` (and an optional excitation object)."""
    G = make_geometry(cfg)
    ex = excitation if excitation is not None else make_excitation(cfg)
    xmin, xmax = ex.x_range()
    try:
        G.check_wave(xmin, xmax, "test.segment (x(t))")
        segs = {part: G.segments(part, cfg.get(f"subdivision.{part}", base)) for part, base in geo.PARTS.items()}
    except geo.GeometryError as exc:
        raise ConfigError(_config_message(str(exc))) from None
    T_amb = float(cfg.get("test.ambient_K"))
    T_ini = float(cfg.get("test.initial_K") or T_amb)
    o = cfg.get("oil")
    try:
        oil = cr.OilProperties.from_two_points(o["nu40_cSt"], 313.15, o["nu100_cSt"], 373.15,
                                               rho15=o["rho15_kg_m3"], alpha=o["alpha_per_K"], specific_gravity=o["specific_gravity"])
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"oil: {exc}") from None
    f = cfg.get("force")
    force = ForceModel(_tables(cfg), fade=f.get("fade", "viscosity"), viscosity=lambda T: oil.kinematic_viscosity(T, check=False),
                       fade_w=f.get("fade_w", 0.29), fade_m=f.get("fade_m", 0.533), fade_per_K=f.get("fade_per_K", 0.0025),
                       friction_N=f.get("friction_N", 0.0))
    b = _Builder(cfg, G, segs, ex, oil, force, T_amb, T_ini)
    net = b.build()
    probes = [Probe(p["name"], p["part"], float(p["position_m"])) for p in cfg.get("probe", [])]
    for p in probes:
        lo, hi = (0.0, G.rt_length) if p.part == "reserve_tube" else (0.0, G.rod_length)
        if not lo <= p.position <= hi:
            raise ConfigError(f"probe {p.name!r}: position_m = {p.position} outside the {p.part} [{lo}, {hi}] m")
    model = DamperModel(cfg, G, segs, net, ex, probes, T_amb, T_ini, float(cfg.get("test.duration_s")), oil, force,
                        tuple(b.clamps), b.info)
    return model
