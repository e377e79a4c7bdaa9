"""Coefficient sources: what the implicit stepper asks of the coefficients, in one small protocol.

:func:`~fvthermal.solvers.solve_implicit` (BDF2, backward Euler; its LU cache and step control) and
:func:`~fvthermal.solvers.solve_steady` take a source instead of private hooks. A source answers:

* :meth:`CoefficientSource.at` ``(t, T)``: the coefficients at the step's new time ``t`` and the lagged
  temperatures ``T`` (the paper's lagging, docs/model.md §5);
* :meth:`CoefficientSource.mean` ``(t0, t1, T)``: their mean over the step ``[t0, t1]`` (used when
  :attr:`~CoefficientSource.averaged` is true, in place of ``at``);
* :attr:`~CoefficientSource.masses`: the masses the source fixes (the period means), or None (the network's own
  mass balance);
* :attr:`~CoefficientSource.start_masses`: the masses at the start when not ``M0`` (a window's actual state);
* :attr:`~CoefficientSource.transfer`: ``(t, T) -> m`` the mass every stream has moved since ``t = 0`` (a window
  mean), or None (the streams that carry their own antiderivative, ``Advection.transferred``).

Three sources cover the solvers: :class:`LaggedSource` (the network's own coefficients, lagged: the resolved
solvers), :class:`PeriodAveragedSource` (the period means of :mod:`fvthermal.periodic`, docs/model.md §8) and
:class:`WindowAveragedSource` (the sliding-window means of :mod:`fvthermal.windowed`, docs/model.md §8.3).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["CoefficientSource", "LaggedSource", "PeriodAveragedSource", "WindowAveragedSource"]


class CoefficientSource:
    """The protocol (module docstring); the base answers with the network's own coefficients at ``(t, T)``."""

    #: the coefficients are means over each step (:meth:`mean`) rather than values at its end (:meth:`at`)
    averaged: bool = False
    #: :meth:`at` is the network's own ``coefficients`` (so a network of static coefficients is evaluated once)
    own: bool = True
    masses: np.ndarray | None = None
    start_masses: np.ndarray | None = None
    transfer: Callable | None = None

    def __init__(self, system):
        self.system = system

    def at(self, t: float, T):
        return self.system.coefficients(t, T)

    def mean(self, t0: float, t1: float, T):
        return self.at(t1, T)


class LaggedSource(CoefficientSource):
    """The network's own coefficients, lagged (evaluated at the new time with the extrapolated temperatures);
    ``start_masses``: the liquid masses at the start where they are not ``M0``."""

    def __init__(self, system, start_masses=None):
        super().__init__(system)
        self.start_masses = None if start_masses is None else np.asarray(start_masses, float)


class PeriodAveragedSource(CoefficientSource):
    """The period means of the coefficients: ``averager(t, T)`` (re-averaging as it decides), masses fixed at
    their period means ``masses``."""

    own = False

    def __init__(self, system, averager: Callable, masses=None):
        super().__init__(system)
        self.averager = averager
        self.masses = None if masses is None else np.asarray(masses, float)

    def at(self, t: float, T):
        return self.averager(t, T)


class WindowAveragedSource(CoefficientSource):
    """The means over each step of the sliding-window averages: ``interval(t0, t1, T)``; ``transfer(t, T)``, the
    mass every stream has moved (window means), and the masses at the start, where the network has streams."""

    averaged = True

    def __init__(self, system, interval: Callable, transfer: Callable | None = None, start_masses=None):
        super().__init__(system)
        self.interval = interval
        self.transfer = transfer
        self.start_masses = None if start_masses is None else np.asarray(start_masses, float)

    def mean(self, t0: float, t1: float, T):
        return self.interval(t0, t1, T)
