"""A damper thermal model as an FMI 2.0 co-simulation FMU: the coupling and the export.

A vehicle or rig model (Simulink, Dymola/OpenModelica, CarMaker, SIMPACK, FMPy) steps at ~1 ms; the damper's
temperatures move over minutes. The FMU therefore does what ``fvthermal road`` does for its four corners
(:mod:`fvthermal.road.drive`, docs/model.md §10), with the same code:

1. every communication step's inputs are buffered: the extension ``x_m`` at the step's start (the FMI
   convention: inputs hold at the communication point), the velocity ``v_m_s`` and either the damper force
   ``F_N`` (parameter ``force_input = true``: the force the host model applies, e.g. its own damper law) or,
   by default, the damper's own force tables at the current upstream oil temperatures
   (:func:`fvthermal.road.drive.damper_force_law`); the step's work is ``F v h``;
2. the buffered motion is put on a thermal grid of ``thermal_step_s`` (5 ms, the road's default), each thermal
   step carrying exactly the work of its communication steps
   (:func:`fvthermal.road.drive._thermal_signal` into a :class:`fvthermal.excitation.SampledMotion`);
3. the thermal model is advanced by the road's closed windowed averaging
   (:func:`fvthermal.road.drive._advance_windowed`: one backward-Euler step per averaging window of at least
   ``window_s`` that ends where the damper is back at the extension it started from), so a 1 ms communication
   step never means a 1 ms thermal step. The outputs are those of the last completed window: they lag the
   host by at most ``window_s`` plus twice the closure search (2 s: the search, then up to 1 s of buffered steps);
   ``thermal_time_s`` says which time they belong to.

``T_amb_K`` sets the ambient boundary's temperature (the mean of the previous window's inputs, applied to the
next window; the air properties of the external convection stay at the configuration's ambient).
``air_speed_m_s`` is the outside air speed over the body (``heat_transfer.fan_air_speed_m_s``), quantised to
``AIR_SPEED_STEP`` (0.25 m/s); a new value rebuilds the thermal network once (~0.1 s; cached per value) and
takes effect at the next window. The energy ledger (:meth:`fvthermal.road.drive.DriveResult.energy`: work =
stored in the body + in the fluid + to the environment and clamps) is kept over the whole simulation:
``ledger_residual`` is its relative residual.

The FMU runs in the host's Python: pythonfmu's wrapper library (``binaries/<platform>/``) starts or joins the
Python interpreter it was built against and imports the model class from ``resources/``. The configuration
travels in ``resources/fvthermal_config.json`` (the tree as read, a layout file alongside it); the fvthermal
package (and numpy, scipy, sympy) must be importable by that interpreter — install fvthermal into the
environment whose Python the FMU will use (``pip install 'fvthermal[fmu]'``); an FMU whose fvthermal version
differs from the one that built it says so in its log.

>>> sorted(INPUTS)
['F_N', 'T_amb_K', 'air_speed_m_s', 'v_m_s', 'x_m']
"""

from __future__ import annotations

import bisect
import json
import math
import shutil
import tempfile
from pathlib import Path

import numpy as np

from .errors import ConfigError, FvthermalError
from .excitation import SampledMotion

__all__ = ["INPUTS", "OUTPUTS", "PARAMETERS", "AIR_SPEED_STEP", "DamperCoSim", "build_fmu", "config_to_resources",
           "config_from_resources", "variable_table", "MODEL_NAME"]

MODEL_NAME = "FvthermalDamper"
AIR_SPEED_STEP = 0.25  # [m/s] the quantum of the outside air speed (one network per value)
CONFIG_FILE = "fvthermal_config.json"

#: name -> (unit, description): the FMU's inputs (a contract for scripts)
INPUTS = {
    "x_m": ("m", "rod extension x, positive in rebound (docs/model.md §1), within the damper's stroke"),
    "v_m_s": ("m/s", "rod velocity dx/dt, positive in rebound"),
    "F_N": ("N", "damper force, positive in rebound; used only with force_input = true (else the damper's own "
                 "force tables at its oil temperatures)"),
    "T_amb_K": ("K", "ambient air temperature around the damper"),
    "air_speed_m_s": ("m/s", "outside air speed over the damper body (cross-flow), >= 0"),
}
#: fixed outputs (besides one ``<probe>_K`` per probe)
OUTPUTS = {
    "oil_mean_K": ("K", "mass-weighted mean temperature of the oil chambers"),
    "power_W": ("W", "power dissipated by the damper in the current communication step, F v"),
    "force_factor": ("1", "the force tables' fade at the current oil temperatures (F(T)/F(T_table) at the "
                          "tables' middle speed, rebound); multiply the damper force by it to feed the fade back"),
    "gas_pressure_Pa": ("Pa", "absolute gas pressure at the current extension and gas temperature (ideal gas)"),
    "ledger_residual": ("1", "relative residual of the energy ledger since the start (work = stored + to the "
                             "environment and clamps)"),
    "thermal_time_s": ("s", "the time the temperatures refer to (the end of the last averaging window)"),
}
#: name -> (unit, description)
PARAMETERS = {
    "T_initial_K": ("K", "initial temperature of every volume"),
    "window_s": ("s", "averaging window of the thermal model (one backward-Euler step per closed window)"),
}


def variable_table(probe_names) -> list:
    """``(name, causality, unit, description)`` of every variable the FMU declares, in declaration order."""
    rows = [(n, "parameter", u, d) for n, (u, d) in PARAMETERS.items()]
    rows += [(n, "input", u, d) for n, (u, d) in INPUTS.items()]
    rows += [(f"{p}_K", "output", "K", f"probe {p} temperature") for p in probe_names]
    rows += [(n, "output", u, d) for n, (u, d) in OUTPUTS.items()]
    return rows


class _GrowingMotion(SampledMotion):
    """A :class:`~fvthermal.excitation.SampledMotion` that grows as the host steps (the stop time may be unknown)."""

    def reserve(self, n_steps: int) -> None:
        """Room for ``n_steps`` thermal steps (doubling: amortised O(1) per step)."""
        if n_steps <= self.n:
            return
        n_new = max(int(n_steps), 2 * self.n)
        x = np.full(n_new + 1, self._x[self.filled])
        x[: self.n + 1] = self._x
        self._x = x
        self._v = np.concatenate([self._v, np.zeros(n_new - self.n)])
        self._F = np.concatenate([self._F, np.zeros(n_new - self.n)])
        self.n = n_new


class DamperCoSim:
    """The FMU's model without the FMI layer: buffer inputs with :meth:`step`, read :meth:`outputs`.

    ``cfg``: a :class:`~fvthermal.damper.config.DamperConfig`; ``h``: the communication step [s] (fixed);
    ``window_s``: the averaging window (default: the vehicle data's ``drive.average_window_s``, 5 s);
    ``force_input``: take the force from ``F_N`` instead of the damper's force tables.
    """

    def __init__(self, cfg, h: float, *, T_initial_K: float | None = None, window_s: float | None = None,
                 x0: float = 0.0, force_input: bool = False, thermal_step_s: float | None = None,
                 closure_search_s: float | None = None, T_amb_K: float | None = None, air_speed_m_s: float | None = None):
        from .road import drive
        from .road.vehicle import load_vehicle_tree

        drive_d = load_vehicle_tree(None)["drive"]
        if not (isinstance(h, (int, float)) and math.isfinite(h) and h > 0):
            raise ConfigError(f"communication step {h!r} s: allowed: > 0")
        self._drive = drive
        self.cfg = cfg
        self.h = float(h)
        W = float(window_s if window_s is not None else drive_d.get("average_window_s", 5.0))
        if not (math.isfinite(W) and W > 0):
            raise ConfigError(f"window_s = {W!r} s: allowed: > 0")
        ts = float(thermal_step_s if thermal_step_s is not None else drive_d.get("thermal_step_s", 0.005))
        self.m = max(1, int(round(ts / self.h)))  # communication steps per thermal step
        dtt = self.m * self.h
        self.s_in = max(1, int(round(W / dtt)))
        self.s_search = max(1, int(round(float(closure_search_s if closure_search_s is not None
                                                  else drive_d.get("closure_search_s", 1.0)) / dtt)))
        self.window_s = W
        self.force_input = bool(force_input)
        self.motion = _GrowingMotion(0.0, dtt, max(1024, 2 * (self.s_in + self.s_search)), x0=float(x0))
        base_air = float(cfg.get("heat_transfer.fan_air_speed_m_s") or 0.0)
        self._air_q = self._quantise(base_air if air_speed_m_s is None else air_speed_m_s)
        self._models = {}
        model = self._model(self._air_q)
        self.T_amb = float(model.T_amb if T_amb_K is None else T_amb_K)
        T0 = float(model.T_initial if T_initial_K is None else T_initial_K)
        if not (math.isfinite(T0) and T0 > 0):
            raise ConfigError(f"T_initial_K = {T0!r}: allowed: a finite temperature > 0 K")
        system = model.compile()
        self.corner = drive._Corner("fmu", cfg, model, self.motion, system, np.full(system.n, T0), system.M0.copy(),
                                    M0_build=system.M0)
        self.corner.t_hist.append(0.0)
        self.corner.T_hist.append(self.corner.T.copy())
        self._set_ambient(self.T_amb)
        # buffers of the communication steps not yet on the thermal grid
        self._x = [float(x0)]
        self._w = []
        self._amb_sum = self._air_sum = 0.0
        self._n_in = 0
        self.steps = 0
        # communication steps buffered before the thermal model is offered them: the closure search's length (1 s),
        # so that a window is solved within that much of its end
        self._chunk = self.m * self.s_search + 1
        self.power = 0.0
        self._law_T = None
        self._update_force_law()
        self._work, self._k_work = 0.0, 0
        self._refresh()

    # -------------------------------------------------------------- the thermal networks (one per air speed)
    @staticmethod
    def _quantise(air) -> float:
        a = float(air)
        if not (math.isfinite(a) and a >= 0):
            raise ConfigError(f"air_speed_m_s = {air!r}: allowed: a finite speed >= 0 m/s")
        return round(a / AIR_SPEED_STEP) * AIR_SPEED_STEP

    def _model(self, air: float):
        if air not in self._models:
            from .damper.model import build_model

            cfg = self.cfg.with_overrides(**{"heat_transfer.fan_air_speed_m_s": float(air)})
            model = build_model(cfg, excitation=self.motion)
            lo, hi = self._drive._stroke(model)
            self.motion.set_limits(lo, hi)
            self._models[air] = model
        return self._models[air]

    def _switch_air(self, air: float) -> None:
        c = self.corner
        if air == self._air_q:
            return
        model = self._model(air)
        system = model.compile()
        c.model, c.system, c.M0_build = model, system, system.M0
        c.stats.pop("_flow_per_v", None)
        self._air_q = air
        self._set_ambient(self.T_amb)

    def _set_ambient(self, T_amb: float) -> None:
        if not (math.isfinite(T_amb) and T_amb > 0):
            raise ConfigError(f"T_amb_K = {T_amb!r}: allowed: a finite temperature > 0 K")
        s = self.corner.system
        if "amb" in s.boundary_names and getattr(s, "_const_bT", False):
            s._bT = np.array(s._bT, dtype=float)
            s._bT[s.boundary_names.index("amb")] = float(T_amb)

    # -------------------------------------------------------------- the force
    def _update_force_law(self) -> None:
        c = self.corner
        Tr, Tc = self._drive._force_temperatures(c.model, c.T)
        if self._law_T == (Tr, Tc):
            return
        self._law_T = (Tr, Tc)
        law = self._drive.damper_force_law(c.model, Tr, Tc, 1.0)
        self._law = law
        self._sp = [float(s) for s in law.speeds]
        self._reb = [float(f) for f in law.rebound]
        self._com = [float(f) for f in law.compression]
        self._fr = float(law.friction)
        sp = self._sp
        self._slope_reb = (self._reb[-1] - self._reb[-2]) / (sp[-1] - sp[-2])
        self._slope_com = (self._com[-1] - self._com[-2]) / (sp[-1] - sp[-2])

    def force(self, v: float) -> float:
        """The damper's own force [N] at velocity ``v`` at the current oil temperatures (the road's force law)."""
        s = abs(v)
        sp = self._sp
        f = self._reb if v >= 0 else self._com
        if s >= sp[-1]:
            F = f[-1] + (f[-1] - f[-2]) / (sp[-1] - sp[-2]) * (s - sp[-1])
        else:
            j = bisect.bisect_right(sp, s) - 1
            F = f[j] + (f[j + 1] - f[j]) * (s - sp[j]) / (sp[j + 1] - sp[j])
        if v > 0:
            return F + self._fr
        if v < 0:
            return -F - self._fr
        return 0.0

    # -------------------------------------------------------------- stepping
    def step(self, x: float, v: float, F: float = 0.0, T_amb: float | None = None, air: float | None = None) -> None:
        """One communication step of ``h`` from a time where the inputs are ``x``, ``v``, ``F``, ``T_amb``, ``air``.

        The ``x`` of a step is its start point: the first call's must be the initial extension (``x0``)."""
        if self.steps:
            self._x.append(x)
        else:
            self._x[0] = self.motion._x[0] = float(x)
        if self.force_input:
            Fv = F * v
        else:  # the damper's own force at the current oil temperatures (inline: this runs every 1 ms)
            s = v if v >= 0 else -v
            sp = self._sp
            f = self._reb if v >= 0 else self._com
            if s >= sp[-1]:
                Fh = f[-1] + self._slope_reb * (s - sp[-1]) if v >= 0 else f[-1] + self._slope_com * (s - sp[-1])
            else:
                j = bisect.bisect_right(sp, s) - 1
                Fh = f[j] + (f[j + 1] - f[j]) * (s - sp[j]) / (sp[j + 1] - sp[j])
            Fv = (Fh + self._fr) * s if v else 0.0  # F v = (|F_h| + friction) |v|: F has the sign of v
        self.power = Fv
        self._w.append(Fv * self.h)  # a host force against the motion (Fv < 0) is booked as not received
        if T_amb is not None:
            self._amb_sum += T_amb
        if air is not None:
            self._air_sum += air
        self._n_in += 1
        self.steps += 1
        if len(self._w) >= self._chunk:
            self._advance(final=False)

    def finish(self, x_end: float | None = None) -> None:
        """Put the buffered steps on the thermal grid and advance to the last full thermal step (the end)."""
        if x_end is not None and len(self._x) == len(self._w):
            self._x.append(float(x_end))
        self._advance(final=True)

    def _advance(self, final: bool) -> None:
        c, mot, m = self.corner, self.motion, self.m
        n_w = min(len(self._w), len(self._x) - 1)
        n_th = n_w // m
        if n_th:
            x = np.asarray(self._x[: n_th * m + 1])
            w = np.asarray(self._w[: n_th * m])
            x_c, F_c, lost = self._drive._thermal_signal(x, w, m, m * self.h)
            k0 = mot.filled
            mot.reserve(k0 + n_th)
            mot.fill(k0, x_c, F_c)
            c.work += float(w.sum())
            c.unrepresented += lost
            del self._x[: n_th * m]
            del self._w[: n_th * m]
        # the mean inputs so far apply to the next windows
        if self._n_in:
            if self._amb_sum:
                self.T_amb = self._amb_sum / self._n_in
                self._set_ambient(self.T_amb)
            if self._air_sum or self._air_q:
                self._switch_air(self._quantise(self._air_sum / self._n_in))
            self._amb_sum = self._air_sum = 0.0
            self._n_in = 0
        from . import windowed

        k_end = mot.filled
        if k_end > c.k:
            k0 = c.k
            self._drive._advance_windowed(c, windowed, k_end, final, self.s_in, self.s_search)
            if c.k != k0:
                self._update_force_law()
                self._refresh()
        if len(c.t_hist) > 2:  # the FMU keeps its present, not its history
            del c.t_hist[:-1], c.T_hist[:-1]

    # -------------------------------------------------------------- outputs
    def _refresh(self) -> None:
        """The outputs of the thermal state (computed once per completed window; the getters read ``out``)."""
        c, mot = self.corner, self.motion
        k = c.k
        if k > self._k_work:
            self._work += float(np.dot(mot._F[self._k_work:k], np.diff(mot._x[self._k_work:k + 1])))
            self._k_work = k
        out = {f"{p}_K": float(T) for p, T in c.model.read_probes(c.T).items()}
        out["oil_mean_K"] = self.oil_mean()
        out["force_factor"] = self.force_factor()
        out["ledger_residual"] = self.ledger_residual()
        out["thermal_time_s"] = self.thermal_time
        self.out = out
        comp = getattr(c.model, "compiler", None)
        self._gas = None
        if comp is not None and getattr(comp, "gas", None) is not None:
            _, R, _, m_gas = comp.gas_props
            Tg = float(c.T[c.model.volume_names.index(comp.gas.name)])
            V = [float(comp.gas.volume(x)) for x in (-0.01, 0.0, 0.01)]
            if abs(V[2] - 2 * V[1] + V[0]) <= 1e-9 * V[1]:  # linear in x (a rod displacing the gas)
                self._gas = (m_gas * R * Tg, V[1], (V[2] - V[0]) / 0.02, None)
            else:
                self._gas = (m_gas * R * Tg, None, None, comp.gas)

    @property
    def thermal_time(self) -> float:
        return float(self.motion.t0 + self.corner.k * self.motion.dt)

    def probes(self) -> dict:
        return self.corner.model.read_probes(self.corner.T)

    def oil_mean(self) -> float:
        c = self.corner
        net = c.model.network
        liq = [i for i, n in enumerate(c.model.volume_names) if net.volumes[n].kind == "liquid"]
        if not liq:
            return float("nan")
        w = np.asarray(c.M, float)[liq]
        return float(np.sum(w * np.asarray(c.T)[liq]) / np.sum(w))

    def force_factor(self) -> float:
        """F(v_mid, T_rebound) / F(v_mid, T_table): the fade the oil temperatures cause (1 at the tables' temperature)."""
        f = self.corner.model.force
        Tr, _ = self._law_T
        v_mid = float(0.5 * max(np.max(t.speed) for t in f.tables))
        F_ref = float(f.force(v_mid, f.T_ref)) - f.friction
        return float((float(f.force(v_mid, Tr)) - f.friction) / F_ref) if F_ref else 1.0

    def gas_pressure(self) -> float:
        """Ideal-gas pressure [Pa] of the gas volume at the current extension (0 for a layout without gas)."""
        if self._gas is None:
            return 0.0
        mRT, V0, dV, gas = self._gas
        x = self._x[-1]
        return float(mRT / (V0 + dV * x if gas is None else float(gas.volume(x))))

    def ledger_residual(self) -> float:
        """The ledger of the thermal steps advanced so far: their work against the heat stored and lost."""
        from types import SimpleNamespace

        from .road.drive import DriveResult

        c = self.corner
        view = SimpleNamespace(model=c.model, stored=c.stored, boundaries=c.boundaries, sources=c.sources,
                               work=self._work, unrepresented=0.0)
        return float(DriveResult.energy(None, view)["residual"])


# ---------------------------------------------------------------------- the configuration in the FMU's resources
def config_to_resources(cfg, folder: Path) -> Path:
    """Write the configuration tree (as read, before the layout's defaults) into ``folder``; a layout given as a
    file is copied next to it. Returns the JSON file."""
    tree = json.loads(json.dumps(cfg.base if cfg.base is not None else cfg.tree))
    tree.get("test", {}).pop("signal_csv", None)  # the FMU's motion comes from its inputs
    lay = tree.get("layout")
    if isinstance(lay, str) and lay.endswith(".toml") and Path(lay).is_file():
        shutil.copy2(lay, folder / "fvthermal_layout.toml")
        tree["layout"] = "fvthermal_layout.toml"
    from . import __version__

    path = folder / CONFIG_FILE
    path.write_text(json.dumps({"fvthermal_version": __version__, "source": cfg.source, "tree": tree}, indent=1))
    return path


def config_from_resources(folder):
    """The configuration an FMU carries (``resources/fvthermal_config.json``) and the version that wrote it."""
    from .damper.config import from_tree

    folder = Path(folder)
    data = json.loads((folder / CONFIG_FILE).read_text())
    tree = data["tree"]
    if tree.get("layout") == "fvthermal_layout.toml":
        tree["layout"] = str(folder / "fvthermal_layout.toml")
    return from_tree(tree, data.get("source", "fmu")), data.get("fvthermal_version")


_SCRIPT = '''"""fvthermal damper FMU (written by `fvthermal fmu`): the model class lives in the installed fvthermal."""
from fvthermal.fmu_slave import FvthermalDamper  # noqa: F401  (needs fvthermal in the host's Python)

# pythonfmu 0.7.0's wrapper releases one reference to this module's globals it does not own at every
# instantiation (findClass: Py_DECREF of PyModule_GetDict's borrowed dict); without these the second instance
# in a process finds a freed module ("module has no attribute 'FvthermalDamper'", then a heap corruption).
_KEEP_GLOBALS = [globals()] * 100000
'''


def build_fmu(cfg, out, *, force: bool = False, step_s: float = 1e-3) -> Path:
    """Export ``cfg`` as the FMI 2.0 co-simulation FMU ``out`` (needs the ``fmu`` extra: pythonfmu).

    ``step_s`` is the default experiment's communication step written into the modelDescription."""
    try:
        from pythonfmu import FmuBuilder
    except ImportError:
        raise FvthermalError("fvthermal fmu needs pythonfmu: pip install 'fvthermal[fmu]'") from None
    out = Path(out)
    if out.suffix != ".fmu":
        raise ConfigError(f"--out {str(out)!r}: allowed: a file name ending in .fmu")
    if out.exists() and not force:
        raise FvthermalError(f"--out {str(out)!r} exists; use --force to replace it")
    if not out.parent.exists():
        raise ConfigError(f"--out {str(out)!r}: the folder {str(out.parent)!r} does not exist")
    from .damper.model import build_model

    build_model(cfg)  # a configuration that does not build is refused now, not inside the host
    import os
    import sys

    with tempfile.TemporaryDirectory(prefix="fvthermal_fmu_") as td:
        td = Path(td)
        script = td / "fvthermal_damper.py"
        script.write_text(_SCRIPT)
        proj = td / "project"
        proj.mkdir()
        config_to_resources(cfg, proj)
        files = [proj / n for n in os.listdir(proj)]
        tmp_out = td / out.name
        os.environ["FVTHERMAL_FMU_STEP_S"] = repr(float(step_s))
        try:
            # a fixed communication step (the thermal grid is built on the first one): declared, not only enforced
            FmuBuilder.build_FMU(script, dest=tmp_out, project_files=files, canHandleVariableCommunicationStepSize=False)
        finally:
            os.environ.pop("FVTHERMAL_FMU_STEP_S", None)
            sys.modules.pop("fvthermal_damper", None)
            if str(td) in sys.path:
                sys.path.remove(str(td))
        shutil.move(str(tmp_out), str(out))
    return out
