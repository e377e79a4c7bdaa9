"""The damper's solvers, in one table: name -> runner, kind, the options it reads, its sizing constants.

Every place that names a solver reads this table: the configuration's ``solver.name`` choices
(:mod:`fvthermal.damper.config`), the CLI's ``--solver`` choices (:data:`fvthermal.commands.SOLVERS`),
:func:`fvthermal.damper.run.run_model`'s dispatch and the size estimate (:mod:`fvthermal.commands._sizing`).
A new solver is one :func:`register_solver` call, from this package or from a user's own module::

    from fvthermal.damper.solver_table import register_solver

    def run_mine(ctx):              # ctx: a fvthermal.damper.run.RunContext
        sol = my_integrator(ctx.system, ctx.t_span, ctx.T0, ctx.t_eval, dt=ctx.dt or 0.01)
        return sol, {}              # a fvthermal.solution.Solution and extra summary keys

    register_solver("mine", run_mine, kind="resolved", help="my integrator", default_dt=0.01)

Kinds (what the size estimate counts, :mod:`fvthermal.commands._sizing`):

* ``resolved``: every stroke resolved, ``duration / dt`` steps of every volume;
* ``averaged``: the stroke averaged (over a period or a window): averagings of ``samples`` points of every
  moving path, plus implicit steps;
* ``steady``: no history, the averaged steady state (a few Newton iterations of an averaged network).

A runner is a callable or ``"module:function"`` (imported when it first runs, so that this table, and with
it ``fvthermal --help``, needs no numpy). This module imports nothing heavy.
"""

from __future__ import annotations

import difflib
import importlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Callable

from ..errors import ConfigError

__all__ = ["KINDS", "SolverEntry", "SOLVER_NAMES", "get_solver", "register_solver", "solver_names", "unregister_solver"]

#: The kinds a solver may be, for the size estimate.
KINDS = ("resolved", "averaged", "steady")


@dataclass(frozen=True)
class SolverEntry:
    """One solver: ``runner(ctx) -> (Solution, extra)``, its ``kind`` (:data:`KINDS`), the ``solver.*``
    configuration keys it reads (``options``), whether it needs a periodic excitation, whether
    ``--error-estimate`` applies, its default step, and ``sizing``: constants of the size estimate that
    override those measured for its kind (``fvthermal/data/sizing.toml``; keys as there)."""

    name: str
    runner: Callable | str
    kind: str
    help: str = ""
    options: tuple = ()
    needs_period: bool = False
    error_estimate: bool = False
    default_dt: float | None = None
    sizing: dict = field(default_factory=dict)
    #: whether it steps by ``dt`` itself (so a step that samples the excitation too coarsely is said, not hidden)
    fixed_step: bool = False

    def load(self) -> Callable:
        """The runner callable (imported from ``"module:function"`` on first use)."""
        if callable(self.runner):
            return self.runner
        mod, _, fn = self.runner.partition(":")
        return getattr(importlib.import_module(mod), fn)


_TABLE: dict = {}


def register_solver(name: str, runner, kind: str, *, help: str = "", options=(), needs_period: bool = False,
                    error_estimate: bool = False, default_dt: float | None = None, sizing: dict | None = None,
                    fixed_step: bool = False, replace: bool = False) -> SolverEntry:
    """Add a solver to the table (the schema, the CLI, ``run_model`` and the size estimate see it at once)."""
    if not isinstance(name, str) or not name or name != name.strip() or name.startswith("-"):
        raise ValueError(f"solver name {name!r}: allowed a non-empty word not starting with '-'")
    if kind not in KINDS:
        raise ValueError(f"solver {name!r}: kind = {kind!r}, allowed: {', '.join(KINDS)}")
    if not (callable(runner) or (isinstance(runner, str) and ":" in runner)):
        raise ValueError(f"solver {name!r}: runner must be a callable or 'module:function', not {runner!r}")
    if name in _TABLE and not replace:
        raise ValueError(f"solver {name!r} is already registered (replace=True to replace it)")
    entry = SolverEntry(name, runner, kind, help, tuple(options), bool(needs_period), bool(error_estimate),
                        default_dt, dict(sizing or {}), bool(fixed_step))
    _TABLE[name] = entry
    return entry


def unregister_solver(name: str) -> None:
    """Remove a solver (tests that register a toy one)."""
    _TABLE.pop(name, None)


def solver_names() -> tuple:
    """The registered solver names, in registration order."""
    return tuple(_TABLE)


def get_solver(name: str, what: str = "solver") -> SolverEntry:
    """The entry of ``name``; an unknown name is refused with the close matches and the allowed names."""
    try:
        return _TABLE[name]
    except (KeyError, TypeError):
        close = difflib.get_close_matches(str(name), list(_TABLE), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(f"{what} = {name!r}{hint}, allowed: {', '.join(_TABLE)}") from None


class _Names(Sequence):
    """The registered names as a live sequence: argparse ``choices`` and the schema's choices read it when
    they check, so a solver registered after they were built is accepted."""

    def __getitem__(self, i):
        return solver_names()[i]

    def __len__(self):
        return len(_TABLE)

    def __contains__(self, name):
        return name in _TABLE

    def __eq__(self, other):
        return tuple(self) == tuple(other)

    __hash__ = None

    def __repr__(self):
        return repr(solver_names())


#: Live view of the registered names (a Sequence: ``in``, iteration, ``len``).
SOLVER_NAMES = _Names()

_RUN = "fvthermal.damper.run"
_PER = ("samples_per_period", "max_dT_K", "reaverage_dT_K", "error_tol_K", "mean_start", "ripple_correction", "dt_s")
register_solver("periodic", f"{_RUN}:run_periodic", "averaged", needs_period=True, error_estimate=True,
                options=(*_PER, "output_interval_s"),
                help="the period-averaged network with large implicit steps (fvthermal.periodic); default for a test wave")
register_solver("periodic-steady", f"{_RUN}:run_periodic_steady", "steady", needs_period=True,
                options=("samples_per_period", "ripple_correction"),
                help="the stabilisation temperatures directly (the averaged steady state)")
register_solver("windowed", f"{_RUN}:run_windowed", "averaged", error_estimate=True,
                options=("window_s", "samples_per_window", "window_reaverage_dT_K", "output_interval_s"),
                help="averaged over windows of a known (non-periodic) signal; default for a recorded one")
register_solver("explicit", f"{_RUN}:run_explicit", "resolved", default_dt=0.01, fixed_step=True, options=("dt_s", "output_interval_s"),
                help="the paper's explicit Euler (dt = 0.01 s by default)")
register_solver("implicit", f"{_RUN}:run_implicit", "resolved", default_dt=0.01, fixed_step=True, options=("dt_s", "output_interval_s"),
                help="resolved BDF2, every stroke resolved (dt = 0.01 s by default)")
register_solver("bdf", f"{_RUN}:run_bdf", "resolved", default_dt=0.02, options=("dt_s", "output_interval_s"),
                help="scipy.integrate.solve_ivp BDF with the sparse Jacobian (max step dt, 0.02 s by default)")
