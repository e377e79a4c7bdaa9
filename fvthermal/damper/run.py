"""Running a damper model: solver dispatch and the result a test engineer reads.

Solvers (``--solver``) are the entries of :mod:`fvthermal.damper.solver_table` (``periodic``, the default for
a test wave; ``periodic-steady``; ``windowed``, the default for a recorded signal; ``explicit``, the paper's;
``implicit``; ``bdf``): :func:`run_model` looks the name up there and calls its runner with a
:class:`RunContext`. The built-in runners are the ``run_*`` functions of this module.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .. import periodic as per
from .. import solvers as sv
from ..errors import ConfigError
from ..solution import Solution
from .model import DamperModel
from .solver_table import SOLVER_NAMES, get_solver

__all__ = ["DamperResult", "RunContext", "run_model", "SOLVERS", "periodic_options", "run_bdf", "run_explicit",
           "run_implicit", "run_periodic", "run_periodic_steady", "run_windowed"]

#: The registered solver names (a live view of :mod:`fvthermal.damper.solver_table`).
SOLVERS = SOLVER_NAMES


@dataclass
class DamperResult:
    """A solution with the damper's probes and the summary the CLI prints and saves."""

    model: DamperModel
    solution: Solution
    solver: str
    probes_K: dict
    probe_history_K: dict
    extra: dict = field(default_factory=dict)

    def summary(self) -> dict:
        """The JSON object of ``fvthermal run --json`` (schema in the README)."""
        sol = self.solution
        led = sol.ledger
        return {
            "title": self.model.config.get("title"),
            "volumes": list(sol.names),
            "final_K": sol.final,
            "probes_K": dict(self.probes_K),
            "probe_volumes": {p.name: self.model.probe_volume(p) for p in self.model.probes},
            "energy": {
                "input_J": led.input_J,
                "stored_J": led.stored_J,
                "boundaries_J": dict(led.boundaries_J),
                "residual": led.residual,
                "sources_J": dict(led.sources_J),
                **self.clamp_energy(),
            },
            "solver": {"name": self.solver, "steps": int(sol.stats.steps), "wall_s": float(sol.stats.wall_s),
                       **{k: v for k, v in sol.stats.as_dict().items() if k not in ("name", "steps", "wall_s")}},
            "t_end_s": float(sol.t[-1]),
            **self._reservoir(),
            **self._limits(),
            **self.extra,
        }

    def reservoir_history(self) -> dict | None:
        """The oil volume, level, gas volume, pressure and force at the output times
        (:func:`fvthermal.damper.expansion.reservoir_state`), or None without a gas space."""
        from .expansion import reservoir_state

        return reservoir_state(self.model, self.solution.T)

    def _reservoir(self) -> dict:
        """``reservoir``: the final and peak oil volume, level, gas volume, pressure and force."""
        from .expansion import reservoir_summary

        st = self.reservoir_history()
        return {"reservoir": reservoir_summary(st)} if st else {}

    def _limits(self) -> dict:
        """``limits``: each ``[limits.NAME]``'s margin [K] and the time it is first crossed (fvthermal.damper.limits)."""
        from .limits import limit_report

        rep = limit_report(self.model, self)
        return {"limits": rep} if rep else {}


    def clamp_energy(self) -> dict:
        """Heat through each clamp and the energy stored in the damper apart from the test machines' [J].

        ``clamps_J``: clamp ``clamp.<name>`` -> the heat the damper gave to it
        over the run. A clamp to a machine at a fixed temperature (``kind =
        "boundary"``) is the boundary ``clamp.<name>`` of the ledger, exactly. A
        clamp to a machine of finite heat capacity (``kind = "mass"``, the volume
        ``clamp.<name>.machine``) is the time integral of the heat rates of its
        conduction paths ``clamp.<name>:<segment>``: from the ledger's
        ``paths_J`` (the solver's own time integral) where it has one, else by
        the trapezoidal rule over the output times (``None`` if the run stored
        no path heat rates).
        ``machines_stored_J``: machine volume -> energy it stored;
        ``damper_stored_J``: ``stored_J`` less the machines'.
        """
        sol = self.solution
        led = sol.ledger
        clamps, machines = {}, {}
        for c in getattr(self.model, "clamps", ()) or ():
            key = f"clamp.{c.name}"
            machine = f"{key}.machine"
            if machine in led.stored_by_volume_J:
                machines[machine] = float(led.stored_by_volume_J[machine])
                exact = getattr(led, "paths_J", None)  # the time integral per path, where the solver records it
                if exact:
                    clamps[key] = float(sum(v for n, v in exact.items() if n.startswith(f"{key}:")))
                else:
                    clamps[key] = _path_heat_J(sol, f"{key}:")
            else:
                clamps[key] = float(led.boundaries_J.get(key, 0.0))
        out = {"clamps_J": clamps}
        if machines:
            out["machines_stored_J"] = machines
            out["damper_stored_J"] = float(led.stored_J) - sum(machines.values())
        return out


def _path_heat_J(sol: Solution, prefix: str):
    """The time integral [J] of the summed heat rates of the paths whose names start with ``prefix``."""
    if sol.Q is None:
        return None
    t = np.asarray(sol.t, dtype=float)
    if len(t) < 2 or not np.all(np.isfinite(t)):
        return None
    cols = [j for j, n in enumerate(sol.path_names) if n.startswith(prefix)]
    if not cols:
        return 0.0
    q = np.asarray(sol.Q, dtype=float)[:, cols].sum(axis=1)
    return float(np.trapezoid(q, t))


def _t_eval(duration, interval):
    n = max(2, int(round(duration / interval)) + 1) if interval and interval > 0 else 201
    return np.linspace(0.0, duration, n)


def periodic_options(cfg, period: float) -> dict:
    """:func:`fvthermal.periodic.solve_periodic_averaged`'s settings from the configuration's ``solver`` table.

    Step control by BDF2's local-error estimate where ``solver.error_tol_K`` asks for it (0: by ``max_dT_K``
    alone), from a first step of an eighth of the period (the first steps have no estimate yet) unless
    ``solver.dt_s`` gives one."""
    err_tol = cfg.get("solver.error_tol_K")
    err_tol = float(err_tol) if err_tol else None
    return dict(samples=int(cfg.get("solver.samples_per_period")),
                dt=cfg.get("solver.dt_s") or (period / 8 if err_tol else period), error_tol_K=err_tol,
                max_dT=float(cfg.get("solver.max_dT_K")), reaverage_dT=float(cfg.get("solver.reaverage_dT_K")),
                ripple=bool(cfg.get("solver.ripple_correction")), mean_start=bool(cfg.get("solver.mean_start")))


def _fastest_period(excitation) -> float | None:
    """The period [s] of the excitation's fastest sine (a periodic test), else its period, else None."""
    w = getattr(excitation, "_w", None)
    A = getattr(excitation, "_A", None)
    if w is not None and A is not None and np.any((w > 0) & (A > 0)):
        return float(2.0 * np.pi / np.max(w[(w > 0) & (A > 0)]))
    return getattr(excitation, "period", None)


@dataclass
class RunContext:
    """What a solver's runner gets (:mod:`fvthermal.damper.solver_table`): the model and its compiled network,
    the configuration, the initial temperature, the time span and output times, the step asked for (``dt``:
    ``--dt``, else ``solver.dt_s``, else the solver's default; None for a solver without one), the period of
    a periodic excitation (None otherwise), the progress callback, whether an averaging error estimate was
    asked for, and whether the history can hold every path's heat rate."""

    model: DamperModel
    system: object
    cfg: object
    T0: float
    t_span: tuple
    t_eval: np.ndarray
    dt: float | None
    period: float | None
    progress: object = None
    error_estimate: bool = False
    save_heat_rates: bool = True


def run_model(model: DamperModel, solver: str | None = None, *, dt: float | None = None, duration: float | None = None,
              output_interval: float | None = None, progress=None, error_estimate: bool = False) -> DamperResult:
    """Run the model's test with ``solver`` (default: the configuration's) and read its probes.

    The solver is looked up in the solver table (:mod:`fvthermal.damper.solver_table`); its runner does the
    time integration."""
    cfg = model.config
    period = getattr(model.excitation, "period", None)
    if solver is None:
        solver = cfg.get("solver.name")
        if solver in ("periodic", "periodic-steady") and not period:
            solver = "windowed"  # a recorded or generated (non-periodic) signal: averaged over windows of it
    entry = get_solver(solver)
    dur = float(duration if duration is not None else model.duration)
    if not (np.isfinite(dur) and dur > 0):
        raise ConfigError(f"duration = {dur!r} s, allowed: > 0")
    covers = getattr(model.excitation, "check_covers", None)
    if covers is not None:  # a recorded signal must cover the test (or be repeated), never frozen past its end
        covers(0.0, dur, "the test (test.duration_s or --duration)")
    if error_estimate and not entry.error_estimate:
        allowed = [n for n in SOLVERS if get_solver(n).error_estimate]
        raise ConfigError(f"error_estimate with solver {solver!r}: allowed only with solver "
                          f"{' or '.join(map(repr, allowed))} (it measures the averaging, which {solver!r} does not do)")
    if dt is not None and not (np.isfinite(dt) and dt > 0):
        raise ConfigError(f"dt = {dt!r} s, allowed: > 0")
    if entry.needs_period and not period:
        raise ConfigError(f"solver {solver!r} needs a periodic excitation; this one is not: use 'implicit' or 'explicit'")
    interval = output_interval if output_interval is not None else cfg.get("solver.output_interval_s")
    interval = min(interval, dur / 10) if interval else dur / 100
    t_eval = _t_eval(dur, interval)
    system = model.compile()
    ctx = RunContext(model, system, cfg, model.T_initial, (0.0, dur), t_eval, dt or cfg.get("solver.dt_s") or entry.default_dt,
                     period, progress, bool(error_estimate), system.n_exchange * len(t_eval) < 2e7)
    sol, extra = entry.load()(ctx)
    extra = dict(extra or {})
    wave = _fastest_period(model.excitation)
    if entry.fixed_step and wave and ctx.dt:
        h = float(ctx.dt)
        if wave / h < 10.0 * (1.0 - 1e-9):
            # a resolved step samples the stroke at a few fixed phases: the dissipation it integrates is off by
            # an aliasing error (reference damper: dt 0.05 s, 1.97 K; dt 0.01 s, 0.007 K), said, not hidden
            extra.setdefault("notices", []).append(
                f"the step dt = {h:.4g} s samples the excitation (fastest period {wave:.4g} s) at {wave / h:.3g} points "
                f"per period, fewer than 10: the stroke's heat is aliased; use dt <= {wave / 10:.4g} s or an "
                f"averaged solver ('periodic', 'windowed')")
    probes_hist = model.probe_histories(sol)
    probes_final = {k: float(v[-1]) for k, v in probes_hist.items()}
    if len(model.volume_names) <= 5000:  # per path: the fraction of the run outside its correlation's range
        from .validity import validity_fractions

        extra["validity_outside_fraction"] = validity_fractions(model, sol)
    return DamperResult(model, sol, solver, probes_final, probes_hist, extra)


# ------------------------------------------------------------------------------------------ the runners
# (registered in fvthermal.damper.solver_table; each takes a RunContext, returns (Solution, extra))
def run_explicit(ctx: RunContext):
    """The paper's explicit Euler (:func:`fvthermal.solvers.solve_explicit`)."""
    return sv.solve_explicit(ctx.system, ctx.t_span, ctx.T0, ctx.dt, ctx.t_eval, progress=ctx.progress,
                             save_heat_rates=ctx.save_heat_rates), {}


def run_implicit(ctx: RunContext):
    """Resolved BDF2 (:func:`fvthermal.solvers.solve_implicit`)."""
    return sv.solve_implicit(ctx.system, ctx.t_span, ctx.T0, ctx.dt, ctx.t_eval, method="bdf2", progress=ctx.progress,
                             save_heat_rates=ctx.save_heat_rates), {}


def run_bdf(ctx: RunContext):
    """scipy's BDF with the sparse Jacobian, its step at most ``dt`` (:func:`fvthermal.solvers.solve_ivp_reference`)."""
    return sv.solve_ivp_reference(ctx.system, ctx.t_span, ctx.T0, ctx.t_eval, method="BDF", rtol=1e-6, atol=1e-4,
                                  max_step=ctx.dt), {}


def run_windowed(ctx: RunContext):
    """Averaged over windows of a known signal (:func:`fvthermal.windowed.solve_windowed_averaged`)."""
    from ..windowed import solve_windowed_averaged, windowed_error_estimate

    cfg, extra = ctx.cfg, {}
    W = float(cfg.get("solver.window_s"))
    S = int(cfg.get("solver.samples_per_window"))
    sol = solve_windowed_averaged(ctx.system, ctx.t_span, ctx.T0, ctx.t_eval, window_s=W, samples_per_window=S,
                                  reaverage_dT=float(cfg.get("solver.window_reaverage_dT_K")), progress=ctx.progress,
                                  save_heat_rates=ctx.save_heat_rates)
    if ctx.error_estimate:
        dur = ctx.t_span[1]
        tk = max(W, dur - 6 * W)  # the estimate resolves 5 windows after tk
        est = windowed_error_estimate(ctx.system, tk, sol.at(tk), window_s=W, samples_per_window=S, dt=0.01)
        extra["averaging_error_K"] = {"max_abs": est["max_abs_K"], "max_volume": est["max_volume"],
                                      "probes": ctx.model.read_probes(np.abs(est["dT_K"]))}
    return sol, extra


def run_periodic(ctx: RunContext):
    """The period-averaged network with large implicit steps (:func:`fvthermal.periodic.solve_periodic_averaged`)."""
    cfg, system, extra = ctx.cfg, ctx.system, {}
    opts = periodic_options(cfg, ctx.period)
    if ctx.dt and ctx.dt != cfg.get("solver.dt_s"):
        opts["dt"] = ctx.dt
    sol = per.solve_periodic_averaged(system, ctx.period, ctx.t_span, ctx.T0, ctx.t_eval, progress=ctx.progress,
                                      save_heat_rates=ctx.save_heat_rates, **opts)
    if ctx.error_estimate:
        est = per.averaging_error_estimate(system, ctx.period, sol.T[-1], t_start=0.0, periods=2, dt=0.01,
                                           samples=int(cfg.get("solver.samples_per_period")))
        j = int(np.argmax(np.abs(est["dT_K"])))
        extra["averaging_error_K"] = {"max_abs": est["max_abs_K"], "max_volume": system.names[j],
                                      "probes": ctx.model.read_probes(np.abs(est["dT_K"])),
                                      "ripple_probes": ctx.model.read_probes(est["ripple_K"])}
    return sol, extra


def run_periodic_steady(ctx: RunContext):
    """The periodic steady state directly (:func:`fvthermal.periodic.solve_periodic_steady`)."""
    cfg, system = ctx.cfg, ctx.system
    wall0 = time.perf_counter()
    T, info = per.solve_periodic_steady(system, ctx.period, np.full(system.n, ctx.T0 + 30.0),
                                        samples=int(cfg.get("solver.samples_per_period")),
                                        ripple=bool(cfg.get("solver.ripple_correction")))
    return _steady_solution(system, T, info, ctx.T0, time.perf_counter() - wall0), {}


def _steady_solution(system, T, info, T0, wall):
    from ..solution import EnergyLedger, SolverStats

    stats = SolverStats("periodic-steady", steps=int(info["iterations"]), factorizations=int(info["factorizations"]), wall_s=wall,
                        extra={"residual_W": info["residual_W"]})
    ledger = EnergyLedger.close({}, {n: 0.0 for n in system.names}, {b: 0.0 for b in system.boundary_names})
    Tt = np.vstack([np.full(system.n, T0), T])
    return Solution(t=np.array([0.0, np.inf]), T=Tt, names=list(system.names), M=np.vstack([system.M0, system.M0]),
                    path_names=[], Q=None, source_names=list(system.source_names), source_Q=None, ledger=ledger, stats=stats,
                    boundary_names=list(system.boundary_names), meta={"steady": True})
