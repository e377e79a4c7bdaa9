"""The paper's 7-degree-of-freedom car with semi-active on-off dampers (docs/model.md §10).

Demić & Diligenski (2016): sprung-mass heave, roll and pitch, four wheel hops;
cubic springs (eq. 17), tyres with a polynomial stiffness (eq. 18), the
on-off law of eq. (16) and the damping degradation with mileage
``k = 100 - 8.5e-5 S`` [%] (eqs. 24–25). The equations of motion are derived
anew in :mod:`fvthermal.road._kernel` (the paper's eqs. 3–6 have typos).

The car knows nothing about a damper's insides. Each corner hands out its
relative displacement (rebound positive) and takes back a force law in the
wheel frame, :class:`CornerForce`: a piecewise-linear table that can be
rebuilt before every window at the damper's current oil temperature
(:meth:`CornerForce.from_function` tabulates any ``F(v_rel)`` callable). A
motion ratio MR maps the wheel's relative travel to the damper's stroke
(x = MR d + offset) and the damper's force back to the wheel (MR F).

>>> car = load_vehicle()
>>> car.loaded(0.75).sprung_mass
1125.0
>>> round(degradation_factor(200000.0), 4)
0.83
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import ConfigError
from . import _kernel
from .profile import CORNERS

__all__ = ["Vehicle", "CornerForce", "VehicleSim", "WindowMotion", "load_vehicle", "degradation_factor", "CORNERS",
           "DEFAULT_VEHICLE"]

DEFAULT_VEHICLE = "vehicle_default.toml"
DEGRADATION_PER_KM = 8.5e-5  # paper eq. (24), % per km


def degradation_factor(mileage_km: float, per_km: float = DEGRADATION_PER_KM) -> float:
    """``k/100`` of eq. (24) after ``mileage_km``; refused when k <= 0 or the mileage is negative."""
    if not (math.isfinite(mileage_km) and mileage_km >= 0):
        raise ConfigError(f"--mileage {mileage_km!r} km: allowed: finite >= 0")
    k = 100.0 - per_km * mileage_km
    if not k > 0:
        limit = 100.0 / per_km
        raise ConfigError(f"--mileage {mileage_km!r} km makes the degradation factor k = {k:.4g} % <= 0; "
                          f"allowed: 0 <= mileage < {limit:.6g} km")
    return k / 100.0


@dataclass(frozen=True)
class Vehicle:
    """The car's data (SI). Corner order: fl, fr, rl, rr."""

    sprung_mass: float
    inertia: tuple  # (I_x, I_y, I_z)
    wheel_mass: tuple  # (front, rear)
    a: float
    b: float
    track: tuple  # (front, rear)
    tyre: tuple  # (c1, c2, c3)
    tyre_linear_below: float
    lift_off: bool
    spring_k1: tuple  # (front, rear)
    spring_k3: tuple
    gravity: float = 9.80665
    load: float = 1.0
    extra: dict = field(default_factory=dict, compare=False)

    @property
    def wheelbase(self) -> float:
        return self.a + self.b

    def loaded(self, load: float) -> "Vehicle":
        """The car at load factor ``load``: sprung mass and inertias times ``load`` (the paper: 1 and 0.75)."""
        if not (isinstance(load, (int, float)) and math.isfinite(load) and 0 < load <= 1.5):
            raise ConfigError(f"--load {load!r}: allowed: 0 < load <= 1.5 (a fraction of the full sprung mass)")
        return replace(self, sprung_mass=self.sprung_mass * load, inertia=tuple(i * load for i in self.inertia),
                       load=self.load * load)

    def static_wheel_loads(self) -> np.ndarray:
        """Static tyre loads [N] at fl, fr, rl, rr."""
        m, L, g = self.sprung_mass, self.wheelbase, self.gravity
        front = 0.5 * m * g * self.b / L + self.wheel_mass[0] * g
        rear = 0.5 * m * g * self.a / L + self.wheel_mass[1] * g
        return np.array([front, front, rear, rear])

    def corner_array(self, scale=1.0) -> np.ndarray:
        """The kernel's (12, 4) corner data (see :mod:`fvthermal.road._kernel`)."""
        fr = (0, 0, 1, 1)
        cor = np.zeros((12, 4))
        cor[0] = [self.a, self.a, -self.b, -self.b]
        cor[1] = [0.5 * self.track[0], -0.5 * self.track[0], 0.5 * self.track[1], -0.5 * self.track[1]]
        cor[2] = [self.wheel_mass[j] for j in fr]
        cor[3] = [self.spring_k1[j] for j in fr]
        cor[4] = [self.spring_k3[j] for j in fr]
        cor[5] = self.static_wheel_loads()
        cor[6:9] = np.array(self.tyre)[:, None]
        cor[9] = self.tyre_linear_below
        cor[10] = scale
        cor[11] = 1.0 if self.lift_off else 0.0
        return cor

    def body_array(self) -> np.ndarray:
        return np.array([self.sprung_mass, *self.inertia], dtype=float)


def _num(d, key, where, lo=None, hi=None, lo_open=False):
    if key not in d:
        raise ConfigError(f"{where}.{key}: missing")
    v = d[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ConfigError(f"{where}.{key} = {v!r}: allowed: a finite number")
    if lo is not None and (v < lo or (lo_open and v <= lo)):
        raise ConfigError(f"{where}.{key} = {v!r}: allowed: {'>' if lo_open else '>='} {lo}")
    if hi is not None and v > hi:
        raise ConfigError(f"{where}.{key} = {v!r}: allowed: <= {hi}")
    return float(v)


_SECTIONS = {
    "vehicle": {"sprung_mass_kg", "inertia_x_kgm2", "inertia_y_kgm2", "inertia_z_kgm2", "front_wheel_mass_kg",
                "rear_wheel_mass_kg", "wheelbase_m", "cg_to_front_m", "cg_to_rear_m", "front_track_m", "rear_track_m",
                "gravity_m_s2"},
    "tyre": {"c1_N_m", "c2_N_m2", "c3_N_m3", "linear_below_m", "lift_off"},
    "spring": {"front_k1_N_m", "front_k3_N_m3", "rear_k1_N_m", "rear_k3_N_m3"},
    "damping": {"control", "off_fraction", "control_period_s", "degradation_per_km", "degradation_in_dynamics"},
    "corner": {"motion_ratio", "stroke_offset_m", "air_speed_factor"},
    "drive": {"step_s", "window_s", "thermal_step_s", "average_window_s", "closure_search_s"},
    "road": {"paper"},
}


def _check_tables(user: dict, where: str) -> None:
    """Refuse a top-level table (or key) of a vehicle file that is none of :data:`_SECTIONS` (a typo would be ignored)."""
    import difflib

    for sec in user:
        if sec not in _SECTIONS:
            close = difflib.get_close_matches(sec, list(_SECTIONS), n=1)
            hint = f" (did you mean [{close[0]}]?)" if close else ""
            raise ConfigError(f"{where}: unknown table [{sec}]{hint}; allowed: {', '.join(f'[{k}]' for k in _SECTIONS)}")


def _merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(base[k], v) if isinstance(v, dict) and isinstance(base.get(k), dict) else v
    return out


def load_vehicle_tree(path=None, tree: dict | None = None) -> dict:
    """The default car's TOML tree, with ``path`` (a TOML file with a ``[vehicle]``... subset) read on top."""
    data = tomllib.loads(resources.files("fvthermal.data").joinpath(DEFAULT_VEHICLE).read_text())
    if path is not None:
        from ..inputfiles import read_input_text

        p = Path(path)
        text = read_input_text(p, "vehicle file", missing=": no such file")
        try:
            user = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"vehicle file {str(p)!r}: {exc}") from None
        _check_tables(user, f"vehicle file {str(p)!r}")
        data = _merge(data, user)
    if tree:
        data = _merge(data, tree)
    for sec, keys in _SECTIONS.items():
        d = data.get(sec, {})
        if not isinstance(d, dict):
            raise ConfigError(f"[{sec}] must be a table")
        unknown = set(d) - keys
        if unknown:
            raise ConfigError(f"[{sec}] unknown key(s) {sorted(unknown)}; allowed: {sorted(keys)}")
    return data


def load_vehicle(path=None, tree: dict | None = None) -> Vehicle:
    """The default car (``fvthermal/data/vehicle_default.toml``), or it with ``path``'s values on top."""
    data = load_vehicle_tree(path, tree)
    v, t, s = data["vehicle"], data["tyre"], data["spring"]
    a = _num(v, "cg_to_front_m", "vehicle", 0, lo_open=True)
    b = _num(v, "cg_to_rear_m", "vehicle", 0, lo_open=True)
    L = _num(v, "wheelbase_m", "vehicle", 0, lo_open=True)
    if abs(a + b - L) > 1e-9 * L:
        raise ConfigError(f"vehicle.wheelbase_m = {L!r}: must equal cg_to_front_m + cg_to_rear_m = {a + b!r}")
    lift = t.get("lift_off", True)
    if not isinstance(lift, bool):
        raise ConfigError(f"tyre.lift_off = {lift!r}: allowed: true or false")
    return Vehicle(
        sprung_mass=_num(v, "sprung_mass_kg", "vehicle", 0, lo_open=True),
        inertia=tuple(_num(v, k, "vehicle", 0, lo_open=True) for k in ("inertia_x_kgm2", "inertia_y_kgm2", "inertia_z_kgm2")),
        wheel_mass=(_num(v, "front_wheel_mass_kg", "vehicle", 0, lo_open=True), _num(v, "rear_wheel_mass_kg", "vehicle", 0, lo_open=True)),
        a=a, b=b,
        track=(_num(v, "front_track_m", "vehicle", 0, lo_open=True), _num(v, "rear_track_m", "vehicle", 0, lo_open=True)),
        tyre=(_num(t, "c1_N_m", "tyre", 0, lo_open=True), _num(t, "c2_N_m2", "tyre"), _num(t, "c3_N_m3", "tyre")),
        tyre_linear_below=_num(t, "linear_below_m", "tyre", hi=0.0),
        lift_off=lift,
        spring_k1=(_num(s, "front_k1_N_m", "spring", 0, lo_open=True), _num(s, "rear_k1_N_m", "spring", 0, lo_open=True)),
        spring_k3=(_num(s, "front_k3_N_m3", "spring", 0), _num(s, "rear_k3_N_m3", "spring", 0)),
        gravity=_num(v, "gravity_m_s2", "vehicle", 0, lo_open=True) if "gravity_m_s2" in v else 9.80665,
        extra={k: dict(data.get(k, {})) for k in ("damping", "corner", "drive", "road")},
    )


@dataclass(frozen=True)
class CornerForce:
    """A damper's force at a corner in the wheel frame: ``F(v_rel)`` [N], rebound positive.

    Piecewise linear in ``|v_rel|`` over ``speeds`` (from 0, increasing) with ``rebound`` and ``compression``
    magnitudes, extrapolated with the last slope; plus ``friction`` [N] with the sign of v_rel.

    >>> f = CornerForce.linear(1000.0)
    >>> float(f(0.2)), float(f(-0.1))
    (200.0, -100.0)
    """

    speeds: np.ndarray
    rebound: np.ndarray
    compression: np.ndarray
    friction: float = 0.0

    def __post_init__(self):
        v = np.asarray(self.speeds, float)
        if v.ndim != 1 or len(v) < 2 or v[0] != 0 or np.any(np.diff(v) <= 0):
            raise ConfigError("corner force: speeds must start at 0 and increase strictly (>= 2 points)")
        for name in ("rebound", "compression"):
            f = np.asarray(getattr(self, name), float)
            if f.shape != v.shape or not np.all(np.isfinite(f)):
                raise ConfigError(f"corner force: {name} must be {len(v)} finite values")

    def __call__(self, v):
        v = np.asarray(v, dtype=float)
        s = np.abs(v)
        vb = np.asarray(self.speeds, float)
        def lin(f):
            f = np.asarray(f, float)
            slope = (f[-1] - f[-2]) / (vb[-1] - vb[-2])
            return np.where(s > vb[-1], f[-1] + slope * (s - vb[-1]), np.interp(s, vb, f))
        F = np.where(v >= 0, lin(self.rebound), -lin(self.compression))
        return F + self.friction * np.sign(v)

    @classmethod
    def linear(cls, c: float) -> "CornerForce":
        """``F = c v_rel`` [N s/m]: the same in rebound and compression."""
        return cls(np.array([0.0, 1.0]), np.array([0.0, c]), np.array([0.0, c]))

    @classmethod
    def from_function(cls, fn, speeds) -> "CornerForce":
        """Tabulate a force law ``fn(v_rel)`` (vectorised, rebound positive) at ``speeds`` (>= 0, from 0)."""
        vb = np.asarray(speeds, float)
        reb = np.asarray(fn(vb), float)
        com = -np.asarray(fn(-vb), float)
        return cls(vb, reb, com)

    @classmethod
    def from_damper(cls, force_at, speeds_damper, motion_ratio: float = 1.0) -> "CornerForce":
        """A damper's law ``force_at(v_damper)`` [N] (tabulated at its own speeds) seen at the wheel.

        The damper strokes at ``MR v_rel`` and pushes the wheel with ``MR F``, so the power is the same.
        """
        mr = float(motion_ratio)
        vd = np.asarray(speeds_damper, float)
        return cls(vd / mr, mr * np.asarray(force_at(vd), float), -mr * np.asarray(force_at(-vd), float))


@dataclass
class WindowMotion:
    """One window of a corner's motion: deflections at the step ends and the step-mean damper forces."""

    t0: float
    dt: float
    deflection: np.ndarray  # (n+1, 4) [m], rebound positive
    force: np.ndarray  # (n, 4) [N], wheel frame, step means of the force that acted on the car
    work_steps: np.ndarray  # (n, 4) [J], the work of each damper's force in each step (RK4's quadrature of F v)
    on_fraction: np.ndarray  # (4,)
    lift_off_steps: np.ndarray  # (4,)
    beyond_tyre_range_steps: np.ndarray  # (4,)

    @property
    def velocity(self) -> np.ndarray:
        """Step-mean relative velocities [m/s], (n, 4): the deflection's increment over dt."""
        return np.diff(self.deflection, axis=0) / self.dt

    @property
    def work(self) -> np.ndarray:
        """Work of each damper's force over the window [J], (4,)."""
        return np.sum(self.work_steps, axis=0)


class VehicleSim:
    """The car integrated window after window (state kept), RK4 at ``dt`` [s] (the paper: 0.001 s)."""

    def __init__(self, vehicle: Vehicle, *, dt: float = 1e-3, control: str = "skyhook", off_fraction: float = 0.0,
                 control_period: float | None = None, degradation: float = 1.0, degradation_in_dynamics: bool = True):
        if control not in ("skyhook", "passive"):
            raise ConfigError(f"damping.control = {control!r}: allowed: 'skyhook', 'passive'")
        if not (math.isfinite(dt) and 0 < dt <= 0.01):
            raise ConfigError(f"drive.step_s = {dt!r} s: allowed: 0 < step <= 0.01")
        if not (math.isfinite(off_fraction) and 0 <= off_fraction <= 1):
            raise ConfigError(f"damping.off_fraction = {off_fraction!r}: allowed: 0..1")
        if not (0 < degradation <= 1.0):
            raise ConfigError(f"degradation factor k/100 = {degradation!r}: allowed: (0, 1]")
        cp = dt if control_period is None else float(control_period)
        every = cp / dt
        if not (math.isfinite(every) and every >= 1 - 1e-9 and abs(every - round(every)) < 1e-6):
            raise ConfigError(f"damping.control_period_s = {control_period!r} s: allowed: a whole multiple of the step {dt} s")
        self.vehicle, self.dt, self.control = vehicle, float(dt), control
        self.ctrl_every = int(round(every))
        self.off = np.full(4, float(off_fraction))
        self.k = float(degradation)
        self.k_dynamics = bool(degradation_in_dynamics)
        self.y = np.zeros(14)
        self.e = np.ones(4)  # the on-off state, held between control samples
        self.steps = 0
        self._body = vehicle.body_array()
        self._cor = vehicle.corner_array(self.k if self.k_dynamics else 1.0)

    @property
    def t(self) -> float:
        return self.steps * self.dt

    def advance(self, road: np.ndarray, forces) -> WindowMotion:
        """Advance by ``n`` steps through the wheel elevations ``road`` (4, 2n+1) at half steps, with ``forces``:
        four :class:`CornerForce` (fl, fr, rl, rr), the on-state laws of the new dampers."""
        road = np.ascontiguousarray(road, dtype=float)
        if road.ndim != 2 or road.shape[0] != 4 or road.shape[1] % 2 != 1 or road.shape[1] < 3:
            raise ConfigError(f"road window of shape {road.shape}: allowed (4, 2n+1) with n >= 1")
        if len(forces) != 4:
            raise ConfigError(f"{len(forces)} corner forces: allowed 4 (fl, fr, rl, rr)")
        n = (road.shape[1] - 1) // 2
        nb = max(len(f.speeds) for f in forces)
        vb = np.zeros((4, nb))
        Fr = np.zeros((4, nb))
        Fc = np.zeros((4, nb))
        for i, f in enumerate(forces):
            m = len(f.speeds)
            vb[i, :m], Fr[i, :m], Fc[i, :m] = f.speeds, f.rebound, f.compression
            if m < nb:  # pad by extending the last segment (same line)
                sv = np.asarray(f.speeds, float)
                extra = sv[-1] + (sv[-1] - sv[-2]) * np.arange(1, nb - m + 1)
                vb[i, m:] = extra
                Fr[i, m:] = f(extra)
                Fc[i, m:] = -f(-extra)
        fric = np.array([float(f.friction) for f in forces])
        d_out = np.empty((n + 1, 4))
        F_out = np.empty((n, 4))
        W_out = np.empty((n, 4))
        on = np.zeros(4)
        stat = np.zeros((2, 4))
        t0 = self.t
        _kernel.integrate(self.y, self.e, road, self.dt, n, self._body, self._cor, vb, Fr, Fc, fric, self.off,
                          self.control == "skyhook", self.ctrl_every, self.steps, d_out, F_out, W_out, on, stat)
        if not np.all(np.isfinite(self.y)):
            raise ConfigError(f"the vehicle's motion diverged in the window starting at t = {t0:g} s "
                              "(non-finite state); allowed: a smoother road, a finer drive.step_s")
        if not self.k_dynamics:
            F_out *= self.k  # the paper's Table 2: the aged force on the new dampers' motion
            W_out *= self.k
        self.steps += n
        return WindowMotion(t0, self.dt, d_out, F_out, W_out, on / n, stat[0].copy(), stat[1].copy())
