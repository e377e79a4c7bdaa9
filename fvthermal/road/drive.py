"""A drive: the car on a road, four damper thermal models at its corners, and the energy ledger.

Demić & Diligenski (2016) computed each damper's power ``F v`` on a rough road
but not the temperatures it causes; this module couples the car of
:mod:`fvthermal.road.vehicle` to one thermal model per corner
(:func:`fvthermal.damper.model.build_model`, any layout) and closes the energy
balance of their eq. (1), ``A = Q_t + Q_f + Q_e`` (work = heat stored in the
body + in the fluid + given to the environment), per damper (docs/model.md §10).

Fast and slow time scales: the car needs ~1 ms steps, the temperatures move
over minutes. The car is integrated in windows (``drive.window_s``, 30 s [A]):

1. each corner's force law is tabulated from its damper's force tables at the
   damper's current oil temperatures (rebound at the rebound chamber's,
   compression at the compression chamber's: the upstream chambers of
   docs/model.md §5), times the degradation ``k/100``;
2. the car is integrated over the window (RK4, ``drive.step_s``);
3. each damper receives its corner's motion ``x = MR d + offset`` on the thermal
   grid (``drive.thermal_step_s``, 5 ms [A]) and, per thermal step, the force whose
   product with the step's mean velocity is the step's mean power
   (:class:`~fvthermal.excitation.SampledMotion`, ``has_force``): its dissipated
   heat is exactly the work the car's damper force did (RK4's own quadrature);
4. each thermal model is advanced: ``windowed`` (the default) by the engine's
   windowed averaging (:func:`fvthermal.windowed.solve_windowed_averaged`), one
   backward-Euler step per averaging window of ~``drive.average_window_s`` (5 s)
   that ends where the damper is back at the extension it started from (a closed
   window: no spurious net compression of the fast gas volume), so the ledger
   stays exact; or ``resolved`` (backward Euler at every car step: the reference).

Measured (20 m/s, class C, 300 s, probes rising by 12 K): windowed within
0.063 K of resolved at the end and 0.11 K over the history, in 1.6 s against
1425 s; a 20-minute drive takes ~6 s (the car ~1 s with numba).

The outside air speed at the dampers is ``corner.air_speed_factor`` times the
car's speed (``heat_transfer.fan_air_speed_m_s``: cross-flow over the body),
not a test rig's fan.
"""

from __future__ import annotations

import math
import time
from array import array
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import ConfigError, FvthermalError
from ..excitation import SampledMotion
from .profile import CORNERS, ISO8608_BAND, Coherence, PaperRoad, RoadStream
from .vehicle import CornerForce, VehicleSim, degradation_factor, load_vehicle, load_vehicle_tree, paper_gains, CONTROLS

__all__ = ["DriveResult", "run_drive", "check_drive_inputs", "SOLVERS", "damper_force_law", "StreamedMotion",
           "LIFT_OFF_WARNING"]

SOLVERS = ("windowed", "resolved")


def check_drive_inputs(speed, load, mileage, duration, road, seed, per_km=8.5e-5) -> float:
    """Refuse bad drive options with the option, the value and the allowed range; return ``k/100``."""
    from .profile import ROAD_CLASSES

    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise ConfigError(f"--speed {speed!r} m/s: allowed: a finite speed > 0")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ConfigError(f"--duration {duration!r} s: allowed: a finite duration > 0")
    if not (isinstance(load, (int, float)) and math.isfinite(load) and 0 < load <= 1.5):
        raise ConfigError(f"--load {load!r}: allowed: 0 < load <= 1.5 (fraction of the full sprung mass)")
    if road not in ROAD_CLASSES:
        raise ConfigError(f"--road {road!r}: unknown road class; allowed: {', '.join(ROAD_CLASSES)}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f"--seed {seed!r}: allowed: a whole number >= 0")
    return degradation_factor(mileage, per_km)


def damper_force_law(model, T_rebound: float, T_compression: float, motion_ratio: float = 1.0) -> CornerForce:
    """The damper's force at the wheel at the given upstream oil temperatures [K] (exact: the tables are
    piecewise linear in speed, the fade a factor per temperature)."""
    f = model.force
    speeds = np.unique(np.concatenate([np.asarray(t.speed, float) for t in f.tables]))

    def hydraulic(vd):
        T = np.where(vd >= 0, T_rebound, T_compression)
        F = f.force(vd, T)
        return F - f.friction * np.sign(vd)  # friction goes in separately (a step at v = 0)

    law = CornerForce.from_damper(hydraulic, speeds, motion_ratio)
    return CornerForce(law.speeds, law.rebound, law.compression, friction=float(motion_ratio) * f.friction)


@dataclass
class _Corner:
    name: str
    cfg: object
    model: object
    motion: object
    system: object
    T: np.ndarray
    M: np.ndarray
    sources: dict = field(default_factory=dict)
    stored: dict = field(default_factory=dict)
    boundaries: dict = field(default_factory=dict)
    M0_build: object = None
    k: int = 0  # thermal steps advanced (windowed)
    work: float = 0.0
    unrepresented: float = 0.0
    stats: dict = field(default_factory=dict)
    t_hist: list = field(default_factory=list)
    T_hist: list = field(default_factory=list)
    power_bins: array = field(default_factory=lambda: array("d"))  # 1-s mean powers [W] (8 bytes each)
    on_steps: float = 0.0
    lift_off_steps: float = 0.0
    beyond_steps: float = 0.0
    stop_steps: list = field(default_factory=lambda: [0.0, 0.0])  # rebound, compression
    v2: float = 0.0


@dataclass
class DriveResult:
    """What a drive produced: per-corner thermal histories, loads, the ledger; :meth:`summary` is the JSON."""

    corners: list
    road_spec: object
    road_sample: np.ndarray  # (4, m) decimated road elevations [m]
    road_t: np.ndarray
    power_t: np.ndarray  # (nb,) bin centres [s]
    info: dict
    motion_files: dict = field(default_factory=dict)  # {corner: CSV path} with record_motion (a temporary folder)

    def discard_motion(self) -> None:
        """Remove the temporary folder of the recorded motion (after the result folder has copied it)."""
        import shutil

        dirs = {Path(p).parent for p in self.motion_files.values()}
        for d in dirs:
            shutil.rmtree(d, ignore_errors=True)
        self.motion_files = {}

    def corner(self, name):
        for c in self.corners:
            if c.name == name:
                return c
        raise KeyError(name)

    def probe_history(self, c) -> dict:
        rows = [c.model.read_probes(T) for T in c.T_hist]
        return {p.name: np.array([r[p.name] for r in rows]) for p in c.model.probes}

    def energy(self, c) -> dict:
        """Eq. (1) of the paper for one damper [J]: the work of its force and where the heat went."""
        net = c.model.network
        body = fluid = 0.0
        for name, e in c.stored.items():
            kind = net.volumes[name].kind
            if kind == "solid":
                body += e
            elif kind in ("liquid", "gas"):
                fluid += e
        env = sum(v for k, v in c.boundaries.items() if not k.startswith("clamp"))
        clamps = sum(v for k, v in c.boundaries.items() if k.startswith("clamp"))
        heat_in = sum(v for k, v in c.sources.items() if k.startswith(("power:", "friction:")))
        gas = sum(v for k, v in c.sources.items() if k.endswith(".work"))
        other = sum(v for k, v in c.sources.items()) - heat_in - gas
        parts = [c.work, c.unrepresented, gas, other, body, fluid, env, clamps]
        scale = max(sum(abs(p) for p in parts), 1e-300)
        return {
            "work_J": c.work,
            "heat_received_J": heat_in,
            "not_received_J": c.unrepresented,
            "gas_work_J": gas,
            "stored_body_J": body,
            "stored_fluid_J": fluid,
            "environment_J": env,
            "clamps_J": clamps,
            "residual": (c.work - c.unrepresented + gas + other - body - fluid - env - clamps) / scale,
            "received_residual": (heat_in + c.unrepresented - c.work) / max(abs(c.work), 1e-300),
        }

    def summary(self) -> dict:
        dur = self.info["duration_s"]
        dampers, energy = [], {}
        for c in self.corners:
            hist = self.probe_history(c)
            n_steps = self.info["steps"]
            dampers.append({
                "corner": c.name,
                "mean_power_W": c.work / dur,
                "work_J": c.work,
                "probes_K": {k: float(v[-1]) for k, v in hist.items()},
                "peak_probes_K": {k: float(v.max()) for k, v in hist.items()},
                "on_fraction": c.on_steps / n_steps,
                "rms_velocity_m_s": math.sqrt(c.v2 / n_steps),
                "x_range_m": list(c.motion.x_seen),
                "tyre_lift_off_s": c.lift_off_steps * self.info["step_s"],
                "beyond_tyre_range_s": c.beyond_steps * self.info["step_s"],
                "stops_s": (c.stop_steps[0] + c.stop_steps[1]) * self.info["step_s"],
                "rebound_stop_s": c.stop_steps[0] * self.info["step_s"],
                "compression_stop_s": c.stop_steps[1] * self.info["step_s"],
            })
            energy[c.name] = self.energy(c)
        keys = ("work_J", "heat_received_J", "not_received_J", "gas_work_J", "stored_body_J", "stored_fluid_J",
                "environment_J", "clamps_J")
        total = {k: float(sum(e[k] for e in energy.values())) for k in keys}
        parts = [abs(total[k]) for k in keys if k != "heat_received_J"]
        total["residual"] = (total["work_J"] - total["not_received_J"] + total["gas_work_J"] - total["stored_body_J"]
                             - total["stored_fluid_J"] - total["environment_J"] - total["clamps_J"]) / max(sum(parts), 1e-300)
        total["received_residual"] = ((total["heat_received_J"] + total["not_received_J"] - total["work_J"])
                                      / max(abs(total["work_J"]), 1e-300))
        return {
            "dampers": dampers,
            "energy": {"dampers": energy, "total": total},
            "road": {"class": self.road_spec.road, "speed_m_s": self.road_spec.speed, "seed": self.info["seed"],
                     "harmonics": int(len(self.road_spec.bins)), "rms_m": self.road_spec.rms,
                     "description": self.road_spec.describe(), **self.info.get("road", {})},
            "vehicle": self.info["vehicle"],
            "duration_s": dur,
            "duration_requested_s": self.info.get("duration_requested_s", dur),
            "thermal_step_s": self.info.get("thermal_step_s"),
            "solver": self.info["solver"],
            "wall_s": self.info["wall_s"],
            "notes": self.info["notes"],
        }


def _add(acc: dict, new: dict):
    for k, v in new.items():
        acc[k] = acc.get(k, 0.0) + float(v)


def run_drive(cfg=None, *, vehicle=None, speed: float = 20.0, load: float = 1.0, mileage: float = 0.0,
              duration: float = 60.0, road: str = "C", seed: int = 0, solver: str = "windowed",
              corner_configs: dict | None = None, window: float | None = None, step: float | None = None,
              output_interval: float = 10.0, progress=None, ageing_in_dynamics: bool | None = None,
              coherence: bool | None = None, record_motion: bool = False, stream: bool = True) -> DriveResult:
    """Drive the car (``vehicle``: a TOML path, a tree dict or None for the default) with the damper ``cfg``
    at every corner (``corner_configs`` = {corner: cfg} replaces it at some). See the module docstring.

    ``ageing_in_dynamics`` and ``coherence`` override the vehicle file's ``damping.degradation_in_dynamics`` and
    ``road.coherence.enabled``; ``record_motion`` keeps each corner's displacement, velocity and force on the
    thermal grid (in a temporary folder, :attr:`DriveResult.motion_files`); ``stream = False`` holds the whole
    drive's road and motion in memory (the reference the streamed drive equals, to round-off)."""
    from .. import solvers as sv

    if solver == "windowed":
        try:
            from .. import windowed
        except ImportError:
            raise FvthermalError("--solver windowed: the engine's windowed averaging (fvthermal.windowed) is not "
                                 "available in this version; use --solver resolved") from None
    from ..damper.config import load_config
    from ..damper.model import build_model

    wall0 = time.perf_counter()
    tree = load_vehicle_tree(None if isinstance(vehicle, dict) else vehicle, vehicle if isinstance(vehicle, dict) else None)
    damping, corner_d, drive_d = tree["damping"], tree["corner"], tree["drive"]
    _check_options(damping, corner_d, drive_d)
    per_km = float(damping.get("degradation_per_km", 8.5e-5))
    k = check_drive_inputs(speed, load, mileage, duration, road, seed, per_km)
    if solver not in SOLVERS:
        raise ConfigError(f"--solver {solver!r}: allowed: {', '.join(SOLVERS)}")
    car = load_vehicle(None, tree).loaded(float(load))
    dt = float(step if step is not None else drive_d.get("step_s", 1e-3))
    W = float(window if window is not None else drive_d.get("window_s", 30.0))
    if not (math.isfinite(W) and W > 0):
        raise ConfigError(f"drive.window_s = {W!r} s: allowed: > 0")
    mr = float(corner_d.get("motion_ratio", 1.0))
    if not (math.isfinite(mr) and mr > 0):
        raise ConfigError(f"corner.motion_ratio = {mr!r}: allowed: > 0")
    offset = float(corner_d.get("stroke_offset_m", 0.0))
    air = float(corner_d.get("air_speed_factor", 0.5))
    if not (math.isfinite(air) and air >= 0):
        raise ConfigError(f"corner.air_speed_factor = {air!r}: allowed: >= 0")
    in_dyn = bool(damping.get("degradation_in_dynamics", True)) if ageing_in_dynamics is None else bool(ageing_in_dynamics)
    m = 1 if solver == "resolved" else max(1, int(round(float(drive_d.get("thermal_step_s", 0.005)) / dt)))
    n_total = m * int(round(duration / (m * dt)))
    if n_total < m:
        raise ConfigError(f"--duration {duration!r} s: allowed: at least one thermal step of {m * dt:g} s")
    notes = []
    if abs(n_total * dt - duration) > 1e-9 * max(duration, 1.0):
        notes.append(f"duration {duration:g} s rounded to {n_total * dt:g} s (a whole number of thermal steps of "
                     f"{m * dt:g} s)")
    # windows in thermal steps: the averaging windows (s_in thermal steps each) tile every drive window
    s_in = max(1, int(round(min(float(drive_d.get("average_window_s", 5.0)), W) / (m * dt))))
    s_search = max(1, int(round(float(drive_d.get("closure_search_s", 1.0)) / (m * dt))))
    n_win = m * s_in * max(1, int(round(W / (m * dt * s_in))))
    # the road, at half steps (RK4's stages), streamed in blocks
    road_d = tree.get("road", {}) or {}
    paper_d = road_d.get("paper", {}) or {}
    allowed = {"n_harmonics", "f_min_Hz", "f_max_Hz", "A0", "B0"}
    if not isinstance(paper_d, dict) or set(paper_d) - allowed:
        raise ConfigError(f"[road.paper] unknown key(s) {sorted(set(paper_d) - allowed)}; allowed: {sorted(allowed)}")
    paper = PaperRoad(**paper_d)
    coh = _coherence(road_d.get("coherence", {}) or {}, car, coherence)
    block_s = road_d.get("block_s", 300.0)
    if isinstance(block_s, bool) or not isinstance(block_s, (int, float)) or not (math.isfinite(block_s) and block_s >= 10):
        raise ConfigError(f"road.block_s = {block_s!r} s: allowed: a number >= 10")
    n_road = 2 * n_total + 1
    streamed = RoadStream(road, speed=float(speed), h=0.5 * dt, n_samples=n_road, seed=int(seed),
                          block=int(round(2 * block_s / dt)), wheelbase=car.wheelbase, paper=paper, coherence=coh)
    spec = streamed.spec
    z_all = None if stream else streamed.synthesize()  # unstreamed: the same road, all of it at once
    if road != "paper":
        f_top = spec.frequencies.max()
        if ISO8608_BAND[1] * float(speed) > 1.0 / (8.0 * 0.5 * dt) * (1 + 1e-12):
            notes.append(f"ISO 8608 band capped at {1.0 / (4.0 * dt):.4g} Hz (8 samples per period at the car's half "
                         f"step): spatial frequencies above {1.0 / (4.0 * dt) / float(speed):.3g} cycle/m (of the "
                         f"standard's {ISO8608_BAND[1]}) are left out; top harmonic {f_top:.4g} Hz")
    # one thermal model per corner
    base = cfg if cfg is not None and not isinstance(cfg, (str, bytes)) else load_config(cfg)
    corner_configs = dict(corner_configs or {})
    unknown = set(corner_configs) - set(CORNERS)
    if unknown:
        raise ConfigError(f"corner(s) {sorted(unknown)}: allowed: {', '.join(CORNERS)}")
    corners = []
    stops_at = np.zeros((2, 4))
    for i, name in enumerate(CORNERS):
        c_cfg = corner_configs.get(name, base)
        if isinstance(c_cfg, (str, bytes)) or c_cfg is None:
            c_cfg = load_config(c_cfg)
        c_cfg = c_cfg.with_overrides(**{"heat_transfer.fan_air_speed_m_s": air * float(speed),
                                        "test.duration_s": float(duration)})
        n_th = n_total // m
        motion = (StreamedMotion(0.0, m * dt, n_th, x0=offset) if stream else SampledMotion(0.0, m * dt, n_th, x0=offset))
        try:
            model = build_model(c_cfg, excitation=motion)
        except ConfigError as exc:
            raise ConfigError(f"corner {name}: corner.stroke_offset_m = {offset!r} or the damper: {exc}") from None
        lo, hi = _stroke(model)
        motion.set_limits(lo, hi)
        if car.stops is not None:
            st = car.stops
            x_r, x_c = hi - st.rebound_length, lo + st.compression_length
            if not (x_c < offset < x_r):
                raise ConfigError(f"corner {name}: at static ride height (corner.stroke_offset_m = {offset!r} m) the "
                                  f"damper sits on a stop (stroke [{lo:.4g}, {hi:.4g}] m, stops from {x_c:.4g} and "
                                  f"{x_r:.4g} m); allowed: {x_c:.4g} < offset < {x_r:.4g} m, or shorter stops")
            stops_at[:, i] = ((x_r - offset) / mr, (x_c - offset) / mr)
        system = model.compile()
        T0 = np.full(system.n, float(model.T_initial))
        corners.append(_Corner(name, c_cfg, model, motion, system, T0, system.M0.copy(), M0_build=system.M0))
    if car.stops is not None:
        from dataclasses import replace

        car = replace(car, stops=car.stops.in_wheel_frame(mr))
    control = damping.get("control", "skyhook")
    sim = VehicleSim(car, dt=dt, control=control, off_fraction=float(damping.get("off_fraction", 0.0)),
                     control_period=damping.get("control_period_s"), degradation=k, degradation_in_dynamics=in_dyn,
                     gains=paper_gains(damping), stops_at=stops_at if car.stops is not None else None)
    if not _kernel_compiled():
        notes.append("numba is not installed: the car ran as pure Python (pip install 'fvthermal[road]' for speed)")
    spool = _MotionSpool(corners, m * dt, mr) if record_motion else None
    t_vehicle = t_thermal = 0.0
    bin_s = 1.0
    power_bins_t = array("d")
    # the road kept for road.png over the whole drive: every 10 ms, or coarser so that at most ~20 000 points are kept
    road_dec = max(1, int(round(max(0.01, n_total * dt / 20000.0) / (0.5 * dt))))
    road_keep = []
    step0 = 0
    try:
        while step0 < n_total:
            n = min(n_win, n_total - step0)
            t0, t1 = step0 * dt, (step0 + n) * dt
            forces = []
            for c in corners:
                forces.append(damper_force_law(c.model, *_force_temperatures(c.model, c.T), mr))
            z = (streamed.window(2 * step0, 2 * (step0 + n) + 1) if z_all is None else
                 z_all[:, 2 * step0:2 * (step0 + n) + 1])
            first = (-(2 * step0)) % road_dec
            road_keep.append(z[:, first:-1:road_dec].copy())  # a copy: a view would keep the whole window alive
            tv = time.perf_counter()
            wm = sim.advance(z, forces)
            t_vehicle += time.perf_counter() - tv
            P = wm.work_steps / dt  # (n, 4) [W]
            nb = max(1, int(round(bin_s / dt)))
            edges = list(range(0, n, nb))
            for i, c in enumerate(corners):
                x_c, F_c, lost = _thermal_signal(offset + mr * wm.deflection[:, i], wm.work_steps[:, i], m, m * dt)
                try:
                    c.motion.fill(step0 // m, x_c, F_c)
                except ConfigError as exc:
                    why = ("the stops are fully compressed (metal on metal: the stops' length or stiffness are too "
                           "small for this road)" if car.stops is not None else "the car has no stops ([stops] "
                           "enabled = false)")
                    flying = (c.lift_off_steps + float(wm.lift_off_steps[i])) / (step0 + n)
                    if flying > LIFT_OFF_WARNING:
                        why += f"; the tyre was off the ground {100 * flying:.0f} % of the time (the road throws the car)"
                    hint = ("a higher speed: the paper road's amplitudes grow as 1/v" if road == "paper" else
                            "a smoother road, a lower speed")
                    raise FvthermalError(f"corner {c.name}: the damper's stroke is exceeded on road {road!r} at "
                                         f"{speed:g} m/s (load {load:g}): {exc}; {why}; allowed are drives within the "
                                         f"stroke ({hint}, a longer stroke or corner.motion_ratio)") from None
                c.work += float(wm.work[i])
                c.unrepresented += lost
                c.on_steps += float(wm.on_fraction[i]) * n
                c.lift_off_steps += float(wm.lift_off_steps[i])
                c.beyond_steps += float(wm.beyond_tyre_range_steps[i])
                c.stop_steps[0] += float(wm.rebound_stop_steps[i])
                c.stop_steps[1] += float(wm.compression_stop_steps[i])
                c.v2 += float(np.sum(wm.velocity[:, i] ** 2))
                c.power_bins.extend(np.add.reduceat(P[:, i], edges) / np.diff(edges + [n]))
                if spool is not None:
                    spool.add(i, step0 // m, x_c, wm.force[:, i])
            power_bins_t.extend(t0 + (np.array(edges) + 0.5 * np.diff(edges + [n])) * dt)
            tt = time.perf_counter()
            n_out = max(1, int(math.ceil((t1 - t0) / output_interval)))
            t_eval = np.linspace(t0, t1, n_out + 1)
            for c in corners:
                if solver == "resolved":
                    c.system.M0 = c.M  # the liquid masses at the window's start carry over
                    sol = sv.solve_implicit(c.system, (t0, t1), c.T, dt, t_eval, method="backward_euler",
                                            save_heat_rates=False, name="road-resolved")
                    _book(c, sol, sol.M[-1])
                    c.k = (step0 + n) // m
                else:
                    _advance_windowed(c, windowed, (step0 + n) // m, step0 + n == n_total, s_in, s_search)
                if stream:
                    c.motion.discard(c.k - 2)  # the step owning t_k is k - 1 (SampledMotion)
            t_thermal += time.perf_counter() - tt
            step0 += n
            if progress:
                progress(t1, n_total * dt)
    except BaseException:
        if spool is not None:
            spool.remove()
        raise
    finally:
        for c in corners:
            c.system.M0 = c.M0_build  # the compiled model as built
    road_keep.append(z[:, -1:].copy() if (2 * n_total) % road_dec == 0 else z[:, :0])
    lift = [f"{c.name} {c.lift_off_steps * dt:.3g} s ({100 * c.lift_off_steps / n_total:.2g} %)" for c in corners
            if c.lift_off_steps]
    if lift:
        share = max(c.lift_off_steps for c in corners) / n_total
        if share > LIFT_OFF_WARNING:
            notes.append(f"WARNING: the tyres left the ground more than {100 * LIFT_OFF_WARNING:g} % of the time "
                         f"(force clipped at the static load): {', '.join(lift)}; the heat load is computed in a "
                         "lift-off regime (a smoother road or another speed)")
        else:
            notes.append(f"tyre lift-off (force clipped at the static load): {', '.join(lift)}")
    deep = [f"{c.name} {c.beyond_steps * dt:.3g} s" for c in corners if c.beyond_steps]
    if deep:
        notes.append("tyre beyond its polynomial's range (tyre.linear_below_m / linear_above_m, continued "
                     f"linearly): {', '.join(deep)}")
    on_stops = [f"{c.name} {(c.stop_steps[0] + c.stop_steps[1]) * dt:.3g} s" for c in corners if sum(c.stop_steps)]
    if on_stops:
        notes.append(f"on the end stops (rebound + compression): {', '.join(on_stops)}")
    info = {
        "duration_s": n_total * dt, "steps": n_total, "step_s": dt, "window_s": n_win * dt, "seed": int(seed),
        "solver": solver, "thermal_step_s": m * dt, "duration_requested_s": float(duration),
        "vehicle": {"load": float(load), "mileage_km": float(mileage), "k_percent": 100.0 * k,
                    "control": sim.control, "off_fraction": float(sim.off[0]), "motion_ratio": mr,
                    "stroke_offset_m": offset, "air_speed_m_s": air * float(speed),
                    "degradation_in_dynamics": sim.k_dynamics, "sprung_mass_kg": car.sprung_mass,
                    "tyre_law": car.tyre_law, "stops": car.stops is not None},
        "road": {"coherence": coh is not None, "blocks": streamed.blocks, "block_s": streamed.block * 0.5 * dt,
                 "band_Hz": [float(spec.frequencies.min()), float(spec.frequencies.max())]},
        "wall_s": {"vehicle": t_vehicle, "thermal": t_thermal, "total": time.perf_counter() - wall0},
        "notes": notes,
    }
    road_sample = np.concatenate(road_keep, axis=1)
    res = DriveResult(corners, spec, road_sample, np.arange(road_sample.shape[1]) * road_dec * 0.5 * dt,
                      np.asarray(power_bins_t), info)
    if spool is not None:
        res.motion_files = spool.close()
    return res


#: The share of the drive with a tyre off the ground above which a drive's result says WARNING.
LIFT_OFF_WARNING = 0.02


def _coherence(d: dict, car, override):
    """The left/right coherence of ``[road.coherence]`` (``enabled``, ``a``, ``w``, ``p``), or None."""
    if not isinstance(d, dict):
        raise ConfigError("[road.coherence] must be a table")
    allowed = {"enabled", "a", "w", "p"}
    if set(d) - allowed:
        raise ConfigError(f"[road.coherence] unknown key(s) {sorted(set(d) - allowed)}; allowed: {sorted(allowed)}")
    on = d.get("enabled", False) if override is None else override
    if not isinstance(on, bool):
        raise ConfigError(f"road.coherence.enabled = {on!r}: allowed: true or false")
    if not on:
        return None
    return Coherence(0.5 * (car.track[0] + car.track[1]), **{k: d[k] for k in ("a", "w", "p") if k in d})


class StreamedMotion(SampledMotion):
    """A :class:`~fvthermal.excitation.SampledMotion` that holds only the steps not yet consumed: filled in order,
    :meth:`discard` drops the steps before a given one (memory independent of the drive's duration). Reads by
    time within the held steps are those of the full motion, exactly."""

    def __init__(self, t0: float, dt: float, n_steps: int, x_range=None, x0: float = 0.0):
        super().__init__(t0, dt, 1, x_range=x_range, x0=x0)
        self.n = int(n_steps)
        self.base = 0  # the global index of the first held step (its start point is self._x[0])
        self._x = np.array([float(x0)])
        self._v = np.zeros(0)
        self._F = np.zeros(0)
        self._vmax = 0.0

    def fill(self, step: int, x, force) -> None:
        x = np.asarray(x, dtype=float)
        F = np.asarray(force, dtype=float)
        m = len(F)
        if step != self.base + len(self._F) or x.shape != (m + 1,) or step + m > self.n:
            raise ConfigError(f"streamed motion: fill of {m} steps at {step}; allowed: the next steps in order, "
                              f"within {self.n}")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(F))):
            raise ConfigError("sampled motion: non-finite displacement or force")
        lo, hi = float(x.min()), float(x.max())
        if lo < self.limits[0] - 1e-12 or hi > self.limits[1] + 1e-12:
            raise ConfigError(f"sampled motion: x reaches [{lo:.4g}, {hi:.4g}] m between t = {self.t0 + step * self.dt:g} "
                              f"and {self.t0 + (step + m) * self.dt:g} s; allowed within [{self.limits[0]:.4g}, {self.limits[1]:.4g}] m")
        v = np.diff(x) / self.dt
        self._x = np.concatenate([self._x[:-1], x])
        self._v = np.concatenate([self._v, v])
        self._F = np.concatenate([self._F, F])
        self.filled = step + m
        self.x_seen = (min(self.x_seen[0], lo), max(self.x_seen[1], hi))
        if m:
            self._vmax = max(self._vmax, float(np.max(np.abs(v))))

    def discard(self, before: int) -> None:
        """Drop the steps before global step ``before`` (keeping its start point)."""
        cut = min(max(0, int(before) - self.base), len(self._F))
        if cut:
            self._x, self._v, self._F = self._x[cut:].copy(), self._v[cut:].copy(), self._F[cut:].copy()
            self.base += cut

    def xs(self, a: int, b: int) -> np.ndarray:
        """Points ``a .. b - 1`` (global indices) of the displacement."""
        return self._x[a - self.base:b - self.base]

    def vs(self, a: int, b: int) -> np.ndarray:
        return self._v[a - self.base:b - self.base]

    def _local(self, j):
        j = np.asarray(j) - self.base
        if np.any(j < 0) or np.any(j > len(self._F)):
            raise FvthermalError(f"streamed motion: a read at step {int(np.min(j)) + self.base} outside the held "
                                 f"steps {self.base}..{self.base + len(self._F)}")
        return j

    def x(self, t):
        t = np.asarray(t, dtype=float)
        u = np.clip((t - self.t0) / self.dt, 0.0, float(self.n))
        j = np.minimum(np.floor(u).astype(np.int64), self.n - 1)
        w = u - j
        jl = self._local(j)
        jl1 = np.minimum(jl + 1, len(self._x) - 1)
        return (1.0 - w) * self._x[jl] + w * self._x[jl1]

    def _held(self, t):
        jl = self._local(self._step(t))
        return np.minimum(jl, max(len(self._F) - 1, 0))

    def v(self, t):
        return self._v[self._held(t)]

    def force(self, t):
        return self._F[self._held(t)]

    def max_speed(self):
        return self._vmax


def _xs(mot, a, b):
    return mot.xs(a, b) if hasattr(mot, "xs") else mot._x[a:b]


def _vs(mot, a, b):
    return mot.vs(a, b) if hasattr(mot, "vs") else mot._v[a:b]


class _MotionSpool:
    """Each corner's damper displacement, velocity and force on the thermal grid, appended window by window to
    CSV files in a temporary folder (constant memory); :meth:`close` returns {corner: path}."""

    def __init__(self, corners, step: float, mr: float):
        import tempfile
        from pathlib import Path

        self.dir = Path(tempfile.mkdtemp(prefix="fvthermal-road-motion-"))
        self.step, self.mr, self.names = step, mr, [c.name for c in corners]
        self.paths = {n: self.dir / f"motion_{n}.csv" for n in self.names}
        self.fh = {n: p.open("w", encoding="utf-8") for n, p in self.paths.items()}
        for f in self.fh.values():
            f.write("time_s,x_m,v_m_s,F_N\n")

    def add(self, i: int, k0: int, x_c, F_car):
        """Thermal steps from ``k0``: x at the step's end, the step-mean velocity and damper force (the car's
        step-mean force at the wheel over MR)."""
        m = (len(F_car)) // (len(x_c) - 1)
        F = np.asarray(F_car, float).reshape(-1, m).mean(axis=1) / self.mr
        v = np.diff(x_c) / self.step
        t = (k0 + 1 + np.arange(len(F))) * self.step
        rows = np.column_stack([t, x_c[1:], v, F])
        np.savetxt(self.fh[self.names[i]], rows, fmt="%.10g", delimiter=",")

    def close(self) -> dict:
        for f in self.fh.values():
            f.close()
        return dict(self.paths)

    def remove(self):
        import shutil

        for f in self.fh.values():
            f.close()
        shutil.rmtree(self.dir, ignore_errors=True)


def _check_options(damping: dict, corner: dict, drive: dict) -> None:
    """The vehicle file's [damping], [corner] and [drive] values: types and ranges, the key named."""
    def num(sec, d, key, lo, hi=math.inf, lo_open=False):
        if key not in d:
            return
        v = d[key]
        ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v <= hi
        ok = ok and (v > lo if lo_open else v >= lo)
        if not ok:
            rng = f"{'>' if lo_open else '>='} {lo}" + (f" and <= {hi}" if hi < math.inf else "")
            raise ConfigError(f"{sec}.{key} = {v!r}: allowed: a number {rng}")

    num("damping", damping, "off_fraction", 0.0, 1.0)
    num("damping", damping, "control_period_s", 0.0, lo_open=True)
    num("damping", damping, "degradation_per_km", 0.0)
    num("corner", corner, "motion_ratio", 0.0, lo_open=True)
    num("corner", corner, "stroke_offset_m", -math.inf)
    num("corner", corner, "air_speed_factor", 0.0)
    for key in ("step_s", "window_s", "thermal_step_s", "average_window_s", "closure_search_s"):
        num("drive", drive, key, 0.0, lo_open=True)
    for key in ("degradation_in_dynamics",):
        if key in damping and not isinstance(damping[key], bool):
            raise ConfigError(f"damping.{key} = {damping[key]!r}: allowed: true or false")
    if "control" in damping and damping["control"] not in CONTROLS:
        raise ConfigError(f"damping.control = {damping['control']!r}: allowed: {', '.join(map(repr, CONTROLS))}")


def _force_temperatures(model, T) -> tuple:
    """The oil temperatures [K] the force follows: rebound at the rebound chamber's, compression at the
    compression chamber's (the upstream chambers, docs/model.md §5): ``rco`` and ``bco`` (twin-tube) or ``cco``
    (monotube); a layout without them uses the mean of its liquids for both."""
    names = model.volume_names
    comp = "bco" if "bco" in names else "cco"
    if "rco" in names and comp in names:
        return float(T[names.index("rco")]), float(T[names.index(comp)])
    liq = [i for i, n in enumerate(names) if model.network.volumes[n].kind == "liquid"]
    Tm = float(np.mean(np.asarray(T)[liq])) if liq else float(np.mean(T))
    return Tm, Tm


def _stroke(model) -> tuple:
    """The damper's admissible extension range [m] (the layout's stroke)."""
    g = model.geometry
    if hasattr(g, "stroke"):
        return tuple(map(float, g.stroke))
    return tuple(map(float, g.stroke_range()))


def _kernel_compiled() -> bool:
    from . import _kernel

    return _kernel.HAVE_NUMBA


def _thermal_signal(x, work, m: int, step: float):
    """The car's motion on the thermal grid of ``m`` car steps: end points ``x[::m]`` and, per thermal step,
    the force whose product with the step's mean velocity is the step's mean power (the work of the car's
    force over the step divided by the step), so that the damper receives that work exactly.

    Returns ``(x_c, F_c, lost_J)``; ``lost_J`` is the work of the thermal steps that cannot carry it: steps with
    no net travel (no force times a zero velocity carries work) and steps whose work is negative (the car's
    step-mean force opposing the step's travel at a reversal, O(dt^2); a damper only dissipates). It does not
    reach the damper (in practice ~1e-9 of the work).
    """
    x_c = x[::m]
    dx = np.diff(x_c)
    W = work.reshape(-1, m).sum(axis=1)
    ok = (dx != 0.0) & (W >= 0.0)
    F = np.zeros_like(W)
    F[ok] = W[ok] / dx[ok]
    return x_c, F, float(np.sum(W[~ok]))


def _book(c, sol, M_end):
    """Add a thermal solution's ledger and end state to a corner's records."""
    c.stats["thermal_steps"] = c.stats.get("thermal_steps", 0) + int(sol.stats.steps)
    _add(c.sources, sol.ledger.sources_J)
    _add(c.stored, sol.ledger.stored_by_volume_J)
    _add(c.boundaries, sol.ledger.boundaries_J)
    c.T = sol.T[-1].copy()
    c.M = np.array(M_end, dtype=float)
    start = 0 if not c.t_hist else 1
    c.t_hist.extend(sol.t[start:])
    c.T_hist.extend(sol.T[start:])


def _advance_windowed(c, windowed, k_end: int, final: bool, s_in: int, s_search: int) -> None:
    """Advance a corner's thermal model over its motion up to thermal step ``k_end``, one *closed* window at a
    time: each averaging window ends where the damper is back (nearest the thermal grid allows) at the extension
    it started from, ``s_in`` to ``s_in + s_search`` steps after its start.

    Why closed: a fast volume (the gas: ~0.6 J/K) averaged over a window whose ends sit at different extensions
    receives the window's net compression work as a mean power, a spurious heating of several kelvin that a
    period never shows (a period closes). A window that returns to its start has (nearly) no net compression.
    The model stops at the last closed window before ``k_end`` and goes on with the next car window (its
    temperatures lag the car's by at most ``s_in + s_search`` steps); the drive's last window ends at ``k_end``.
    """
    mot = c.motion
    while c.k < k_end:
        ks = c.k
        target = ks + s_in
        if final and k_end - ks <= s_in + s_search:
            ke = k_end
        elif target + s_search > k_end:
            return
        else:
            ke = target + int(np.argmin(np.abs(_xs(mot, target, target + s_search + 1) - _xs(mot, ks, ks + 1)[0])))
        S = ke - ks
        t0, t1 = mot.t0 + ks * mot.dt, mot.t0 + ke * mot.dt
        c.system.M0 = c.M  # the liquid masses at the window's start
        sol = windowed.solve_windowed_averaged(c.system, (t0, t1), c.T, np.array([t0, t1]), window_s=t1 - t0,
                                               samples_per_window=S, dt=t1 - t0, dt_max=t1 - t0,
                                               method="backward_euler", save_heat_rates=False)
        _book(c, sol, _end_masses(c, sol, t1, t1 - t0))
        c.k = ke


def _end_masses(c, sol, t1: float, inner: float):
    """The liquid masses at ``t1`` from the windowed solution's window means.

    The windowed state holds the mean mass over the last averaging window; the stream flows are linear in the
    velocity, so the mass at ``t1`` is that mean plus the flow's coefficient times ``x(t1) - mean x``.
    """
    M_mean = sol.M[-1]
    sysm = c.system
    if not (sysm.liquid.any() and len(sysm.a["advection"])):
        return M_mean
    mot = c.motion
    k1 = int(round(t1 / mot.dt))
    k0 = k1 - int(round(inner / mot.dt))
    xs = _xs(mot, k0, k1 + 1)
    x_mean = float(np.mean(0.5 * (xs[:-1] + xs[1:])))  # exact mean of the piecewise-linear x
    # the flows per unit velocity (mdot / v) at a step with motion; they follow the oil's density, so they are
    # re-evaluated when the mean temperature has moved by 2 K (alpha = 7e-4 /K: 0.14 % of a small correction)
    T_now = float(np.mean(sol.T[-1]))
    cached = c.stats.get("_flow_per_v")
    if cached is None or abs(cached[0] - T_now) > 2.0:
        j = k0 + int(np.argmax(np.abs(_vs(mot, k0, k1))))
        v = float(_vs(mot, j, j + 1)[0])
        if v == 0.0:
            return M_mean
        tj = mot.t0 + (j + 0.5) * mot.dt
        md = sysm.coefficients_mean(np.array([tj]), sol.T[-1], want_mdot=True).samples["mdot"][0]
        cached = (T_now, np.asarray(md, float) / v)
        c.stats["_flow_per_v"] = cached
    moved = cached[1] * (float(_xs(mot, k1, k1 + 1)[0]) - x_mean)
    return M_mean + np.asarray(sysm.Dm @ moved).ravel()
