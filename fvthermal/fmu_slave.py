"""The FMI 2.0 co-simulation slave of a fvthermal damper (pythonfmu's :class:`Fmi2Slave`; needs the ``fmu`` extra).

The FMU's ``resources/fvthermal_damper.py`` imports :class:`FvthermalDamper` from here, so the FMU runs the
installed fvthermal in the host's Python (see :mod:`fvthermal.fmu` for the coupling, the variables and how the
FMU finds its configuration and this package).
"""

from __future__ import annotations

import os
from xml.etree.ElementTree import Element, SubElement

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real
from pythonfmu.enums import Fmi2Initial, Fmi2Status
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.variables import Boolean

from . import fmu as _fmu

__all__ = ["FvthermalDamper", "UnitReal"]


class UnitReal(Real):
    """A Real variable with a ``unit`` (declared in the modelDescription's UnitDefinitions)."""

    def __init__(self, name, unit: str, **kw):
        super().__init__(name, **kw)
        self.unit = unit

    def to_xml(self) -> Element:
        node = super().to_xml()
        node.find("Real").set("unit", self.unit)
        return node


# the SI base-unit exponents of the units used (FMI 2.0 <BaseUnit>)
_BASE = {"K": {"K": 1}, "m": {"m": 1}, "m/s": {"m": 1, "s": -1}, "N": {"kg": 1, "m": 1, "s": -2},
         "W": {"kg": 1, "m": 2, "s": -3}, "Pa": {"kg": 1, "m": -1, "s": -2}, "s": {"s": 1}, "1": {}}


class FvthermalDamper(Fmi2Slave):
    """A damper's thermal model: inputs x, v, F, T_amb, air speed; outputs the probes, the oil, power, fade, gas, ledger."""

    author = "fvthermal"
    description = ("fvthermal damper thermal model (finite control volumes, docs/model.md): the heat of the stroke "
                   "work, windowed averaging as in `fvthermal road`")

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.cfg, self.built_with = _fmu.config_from_resources(self.resources)
        self.modelName = _fmu.MODEL_NAME
        self.probe_names = [p["name"] for p in (self.cfg.get("probe") or [])]
        T_amb = float(self.cfg.get("test.ambient_K"))
        self.T_initial_K = float(self.cfg.get("test.initial_K") or T_amb)
        from .road.vehicle import load_vehicle_tree

        self.window_s = float(load_vehicle_tree(None)["drive"].get("average_window_s", 5.0))
        self.force_input = False
        self.x_m = 0.0
        self.v_m_s = 0.0
        self.F_N = 0.0
        self.T_amb_K = T_amb
        self.air_speed_m_s = float(self.cfg.get("heat_transfer.fan_air_speed_m_s") or 0.0)
        self.sim = None
        self._h = None
        step = float(os.environ.get("FVTHERMAL_FMU_STEP_S", "0.001"))
        self.default_experiment = DefaultExperiment(start_time=0.0, stop_time=60.0, step_size=step)
        self._units = set()
        for name, causality, unit, desc in _fmu.variable_table(self.probe_names):
            if causality == "parameter":
                self._add(UnitReal(name, unit, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                   initial=Fmi2Initial.exact, description=desc))
            elif causality == "input":
                self._add(UnitReal(name, unit, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                                   description=desc))
            else:
                self._add(UnitReal(name, unit, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                                   initial=Fmi2Initial.calculated, description=desc, getter=self._getter(name)))
        self.register_variable(Boolean("force_input", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact,
                                       description="true: the dissipated power is F_N v_m_s (the host's force); "
                                                   "false: the damper's own force tables at its oil temperatures"))
        self._real_getters = {vr: v.getter for vr, v in self.vars.items() if isinstance(v, Real)}
        self._real_setters = {vr: v.setter for vr, v in self.vars.items() if isinstance(v, Real) and v.setter}
        self._real_names = {vr: self.vars[vr].name for vr in self._real_setters}
        self._vr = {v.name: vr for vr, v in self.vars.items()}
        self._now = None  # {vr: value} of the outputs after the last step
        self._out_seen = None
        self._t_start = 0.0

    def get_real(self, vrs):
        """Fast path of :meth:`Fmi2Slave.get_real` (the host calls it every communication step): the outputs from
        the values the last step left (``_now``), anything else from its getter."""
        now = self._now
        if now is None:
            g = self._real_getters
            return [g[vr]() for vr in vrs]
        try:
            return [now[vr] for vr in vrs]
        except KeyError:
            g = self._real_getters
            return [now[vr] if vr in now else g[vr]() for vr in vrs]

    def set_real(self, vrs, values):
        names = self._real_names
        for vr, value in zip(vrs, values):
            setattr(self, names[vr], value)

    def _add(self, var):
        self._units.add(var.unit)
        self.register_variable(var, nested=False)

    def _getter(self, name):
        def get():
            s = self.sim
            if s is None:  # before the first step: the initial state
                return {"ledger_residual": 0.0, "power_W": 0.0, "force_factor": 1.0, "gas_pressure_Pa": 0.0,
                        "thermal_time_s": self._t_start}.get(name, self.T_initial_K)
            if name == "power_W":
                return s.power
            if name == "gas_pressure_Pa":
                return s.gas_pressure()
            return s.out[name]

        return get

    def to_xml(self, model_options=dict()) -> Element:
        root = super().to_xml(model_options)
        units = Element("UnitDefinitions")
        for u in sorted(self._units):
            node = SubElement(units, "Unit", name=u)
            SubElement(node, "BaseUnit", **{k: str(v) for k, v in _BASE[u].items()})
        kids = list(root)
        i = next(j for j, k in enumerate(kids) if k.tag == "CoSimulation")
        root.insert(i + 1, units)
        structure = root.find("ModelStructure")
        outputs = structure.find("Outputs")
        if outputs is not None:  # FMI 2.0: the outputs computed in initialization mode are initial unknowns
            initial = SubElement(structure, "InitialUnknowns")
            for u in outputs:
                SubElement(initial, "Unknown", index=u.get("index"))
        return root

    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None):
        self._t_start = float(start_time or 0.0)  # the model's own clock starts at 0; thermal_time_s is the host's

    def exit_initialization_mode(self):
        from . import __version__

        if self.built_with and self.built_with != __version__:
            self.log(f"this FMU was built with fvthermal {self.built_with}; running fvthermal {__version__}",
                     Fmi2Status.warning)

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self.sim is None:
            self._h = float(step_size)
            self.sim = _fmu.DamperCoSim(self.cfg, self._h, T_initial_K=self.T_initial_K, window_s=self.window_s,
                                        x0=float(self.x_m), force_input=bool(self.force_input), T_amb_K=self.T_amb_K,
                                        air_speed_m_s=self.air_speed_m_s)
        elif abs(step_size - self._h) > 1e-9 * self._h:
            self.log(f"communication step {step_size!r} s after {self._h!r} s: this FMU needs a fixed step",
                     Fmi2Status.error)
            return False
        sim = self.sim
        sim.step(self.x_m, self.v_m_s, self.F_N, self.T_amb_K, self.air_speed_m_s)
        now = self._now
        if sim.out is not self._out_seen:  # a window finished: its outputs, once
            self._out_seen = sim.out
            vr = self._vr
            now = self._now = {vr[k]: v for k, v in sim.out.items()}
            now[vr["thermal_time_s"]] += self._t_start
            self._vr_power, self._vr_gas = vr["power_W"], vr["gas_pressure_Pa"]
        now[self._vr_power] = sim.power
        now[self._vr_gas] = sim.gas_pressure()
        return True
