"""Networks of control volumes joined by heat paths.

A :class:`Network` holds named *volumes* (the unknowns), named *boundaries*
(known temperatures) and named *heat paths* between them. It knows nothing of
dampers: the damper model in :mod:`fvthermal.damper` builds one.

Sign convention (the one of the whole engine, stated once)
    A path's heat rate ``Q`` [W] is positive from its first end ``a`` to its
    second end ``b``. A :class:`Source` has a single end; its ``Q`` is positive
    into that volume. An :class:`Advection` path's mass flow ``mdot`` [kg/s] is
    positive from ``a`` to ``b``.

Energy of a volume
    Every volume stores ``E = M u(T)`` with ``u(T) = c0 (T - T_ref) + c1/2
    (T - T_ref)^2`` so that ``c(T) = du/dT = c0 + c1 (T - T_ref)``. A solid has
    ``M = 1`` and ``c0 = C`` (its heat capacity [J/K]); a liquid has its mass
    ``M(t)`` [kg], which changes with the mass flows of its advection paths; a
    gas has its constant mass and ``c0 = c_v``; a junction stores nothing.
    Forming ``c(T) T`` with ``T`` in kelvin is never done (docs/model.md §5): energy
    is always relative to ``T_ref``.

Coefficients
    Every coefficient of a path (``G``, ``h``, ``area``, ``mdot``, ``Q``, a
    gas's volume) is a *coefficient spec*: a number, a callable ``f(t, T)`` of
    time [s] and the volume temperatures [K] (in the network's volume order),
    or a :class:`Signal`, one entry of a :class:`SignalGroup` whose single
    vectorised function serves many paths at once (this is how a model with
    10^5 paths stays fast: one call per group per step, not one per path).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import compress
from operator import attrgetter
from typing import NamedTuple

import numpy as np

from .elements import (PATH_TYPES, SIGMA, VOLUME_TYPES, Advection, Boundary, Conduction, Convection, Gas, Junction,  # noqa: F401
                       Liquid, Radiation, Signal, SignalGroup, Solid, Source, _count, _indices, axial_resistance,
                       build_many, radial_resistance)
from .errors import NetworkError

__all__ = [
    "SIGMA",
    "SignalGroup",
    "Signal",
    "Solid",
    "Liquid",
    "Gas",
    "Junction",
    "Boundary",
    "Conduction",
    "Convection",
    "Radiation",
    "Advection",
    "Source",
    "Network",
    "build_many",
    "axial_resistance",
    "radial_resistance",
]


# ---------------------------------------------------------------- network
def _end_index(index: dict, paths: list, field: str) -> np.ndarray:
    """``index[p.<field>]`` of each path, -1 for an unknown name (one C loop when every name is known)."""
    get = attrgetter(field)
    try:
        return np.fromiter(map(index.__getitem__, map(get, paths)), dtype=np.int64, count=len(paths))
    except KeyError:
        return _indices(index, map(get, paths))


def _without(items: list, at: list) -> list:
    """``items`` without the (few, ascending) positions ``at``: by slices, or by a mask when there are many."""
    if len(at) <= 16:
        out = []
        for lo, hi in zip([-1, *at], [*at, len(items)]):
            out += items[lo + 1:hi]
        return out
    keep = np.ones(len(items), dtype=bool)
    keep[at] = False
    return list(compress(items, keep.tolist()))


class _Ends(NamedTuple):
    """What :meth:`Network._validated` computed: every path and its type, the exchange paths (and their types) and the
    sources (each in the network's order), the exchange paths' end indices ``a``, ``b`` and the sources' volume indices ``s`` (volumes,
    then boundaries; -1 for an unknown name), whether any end is wrong, and the index of every name."""

    paths: list
    types: list
    ex: list
    ex_types: list
    src: list
    a: np.ndarray
    b: np.ndarray
    s: np.ndarray
    bad: bool
    index: dict


@dataclass
class Network:
    """A mutable collection of volumes, boundaries and heat paths.

    Examples
    --------
    >>> net = Network("cooling body")
    >>> _ = net.add(Solid("body", C=1000.0))
    >>> _ = net.add(Boundary("amb", T=300.0))
    >>> _ = net.add(Convection("body-amb", "body", "amb", h=10.0, area=0.1))
    >>> net.volume_names
    ['body']
    """

    title: str = "network"
    volumes: dict = field(default_factory=dict)
    boundaries: dict = field(default_factory=dict)
    paths: dict = field(default_factory=dict)

    # -- building
    def add(self, element):
        """Add a volume, boundary or path; returns it. Names must be unique."""
        if isinstance(element, VOLUME_TYPES) or isinstance(element, Boundary):
            if element.name in self.volumes or element.name in self.boundaries:
                raise NetworkError(f"duplicate name {element.name!r}: volumes and boundaries need unique names")
            (self.boundaries if isinstance(element, Boundary) else self.volumes)[element.name] = element
        elif isinstance(element, PATH_TYPES):
            if element.name in self.paths:
                raise NetworkError(f"duplicate path name {element.name!r}")
            self.paths[element.name] = element
        else:
            raise NetworkError(f"cannot add {element!r}: not a volume, boundary or path")
        return element

    def extend(self, elements) -> "Network":
        """Add many elements (as :meth:`add`, in order); a list of paths or of volumes is added in one step."""
        elements = list(elements)
        for kinds, store, taken in ((PATH_TYPES, self.paths, (self.paths,)),
                                    (VOLUME_TYPES, self.volumes, (self.volumes, self.boundaries))):
            if elements and set(map(type, elements)) <= set(kinds):
                names = list(map(attrgetter("name"), elements))
                if all(t.keys().isdisjoint(names) for t in taken):
                    n0 = len(store)
                    store.update(zip(names, elements))
                    if len(store) == n0 + len(elements):
                        return self
                    for nm in names:  # a name repeated among them (each was new): undone, then one at a time
                        store.pop(nm, None)
                break
        for e in elements:  # one at a time: a duplicate is refused by name
            self.add(e)
        return self

    # -- queries
    @property
    def volume_names(self) -> list:
        return list(self.volumes)

    @property
    def boundary_names(self) -> list:
        return list(self.boundaries)

    def index_of(self, name: str) -> int:
        """Index of volume ``name`` in the temperature vector ``T`` (insertion order)."""
        cache = self.__dict__.get("_index_cache")
        if cache is None or len(cache) != len(self.volumes):
            cache = {n: i for i, n in enumerate(self.volumes)}
            self.__dict__["_index_cache"] = cache
        try:
            return cache[name]
        except KeyError:
            raise NetworkError(f"unknown volume {name!r}; volumes: {', '.join(list(self.volumes)[:20])}...") from None

    def ends(self, path) -> tuple:
        return (path.volume,) if isinstance(path, Source) else (path.a, path.b)

    def validate(self) -> None:
        """Check names, ends and that every volume reaches a boundary (if any); raise :class:`NetworkError`."""
        self._validated()

    def _validated(self) -> "_Ends":
        """:meth:`validate`, returning what it computed (:class:`_Ends`: the paths split into exchange paths and
        sources, in the network's order, and their end indices), which the compiler reuses."""
        if not self.volumes:
            raise NetworkError(f"network {self.title!r} has no volumes")
        ends = self._end_indices()
        if ends.bad:
            self._check_paths()  # names the first bad path
        else:
            adv = {t for t in set(ends.types) if issubclass(t, Advection)}
            for p in compress(ends.paths, map(adv.__contains__, ends.types)) if adv else ():
                self._check_advection(p)
        self._check_reaches_boundary(ends.a, ends.b)
        return ends

    def _end_indices(self) -> "_Ends":
        """The exchange paths and sources (network order), the (a, b) indices of the exchange paths' ends (volumes,
        then boundaries; -1 if unknown), the source volumes' indices and whether any path fails a check of
        :meth:`_check_paths` other than the advection ones (an unknown end, a source on a boundary, a path joining
        a volume to itself or two boundaries)."""
        index = dict(zip([*self.volumes, *self.boundaries], range(len(self.volumes) + len(self.boundaries))))
        nv = len(self.volumes)
        paths = list(self.paths.values())
        types = list(map(type, paths))
        src_types = {t for t in set(types) if issubclass(t, Source)}
        ex, ex_types, src = paths, types, []
        if src_types:  # the few sources apart, by type (C loops and slices: a refined network has ~10^5 paths)
            at = np.flatnonzero(np.fromiter(map(src_types.__contains__, types), dtype=bool, count=len(types))).tolist()
            src = list(map(paths.__getitem__, at))
            ex, ex_types = _without(paths, at), _without(types, at)
        a, b, s = (_end_index(index, L, f) for f, L in (("a", ex), ("b", ex), ("volume", src)))
        bad = np.any(a < 0) or np.any(b < 0) or np.any((s < 0) | (s >= nv)) or np.any(a == b) or np.any((a >= nv) & (b >= nv))
        return _Ends(paths, types, ex, ex_types, src, a, b, s, bool(bad), index)

    def _check_advection(self, p) -> None:
        for end in (p.a, p.b):
            if not isinstance(self.volumes.get(end), Liquid):
                raise NetworkError(f"advection {p.name!r}: end {end!r} is not a liquid volume")
        la, lb = self.volumes[p.a], self.volumes[p.b]
        if (la.c0, la.c1, la.T_ref) != (lb.c0, lb.c1, lb.T_ref):
            raise NetworkError(
                f"advection {p.name!r}: liquids {p.a!r} and {p.b!r} have different u(T) "
                f"(c0, c1, T_ref) = {(la.c0, la.c1, la.T_ref)!r} and {(lb.c0, lb.c1, lb.T_ref)!r}; a stream must join volumes of one fluid"
            )

    def _check_paths(self) -> None:
        """Every path, one at a time: raises on the first whose ends are wrong."""
        known = set(self.volumes) | set(self.boundaries)
        for p in self.paths.values():
            for end in self.ends(p):
                if end not in known:
                    raise NetworkError(
                        f"{p.kind} path {p.name!r} names unknown end {end!r}; "
                        f"known volumes and boundaries: {', '.join(sorted(known))}"
                    )
            if isinstance(p, Source):
                if p.volume in self.boundaries:
                    raise NetworkError(f"source {p.name!r} heats boundary {p.volume!r}; allowed: a volume")
                continue
            if p.a == p.b:
                raise NetworkError(f"{p.kind} path {p.name!r} joins {p.a!r} to itself")
            if p.a in self.boundaries and p.b in self.boundaries:
                raise NetworkError(f"{p.kind} path {p.name!r} joins two boundaries ({p.a!r}, {p.b!r})")
            if isinstance(p, Advection):
                self._check_advection(p)

    def _check_reaches_boundary(self, a, b) -> None:
        """Every volume must reach a boundary, unless the network has none at all.

        A network without any boundary is an adiabatic (closed) system: valid,
        its energy is conserved and its temperatures rise by the input over the
        capacity (it has no steady state under a net input). With boundaries,
        a volume that reaches none is taken for a missing path and refused.
        """
        if not self.boundaries:
            return
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        # every exchange path joins its two ends (sources join nothing)
        nv, nn = len(self.volumes), len(self.volumes) + len(self.boundaries)
        _, label = connected_components(coo_matrix((np.ones(len(a)), (a, b)), shape=(nn, nn)), directed=False)
        names = list(self.volumes)
        isolated = [names[i] for i in np.flatnonzero(~np.isin(label[:nv], label[nv:])).tolist()]
        if isolated:
            raise NetworkError(
                f"volume(s) {', '.join(map(repr, isolated))} have no heat path to any boundary "
                f"({', '.join(self.boundaries)}); add a path or a boundary"
            )

    # -- presentation
    def connection_table(self, t: float = 0.0, T=None) -> str:
        """A table of every path: type, ends and current conductance [W/K] (or mdot, Q).

        ``T`` defaults to 293.15 K everywhere. This lets a person check the
        network by eye.
        """
        from .compiled import compile_network

        system = compile_network(self)
        if T is None:
            T = np.full(system.n, 293.15)
        rows = system.path_report(t, np.asarray(T, dtype=float))
        w = max(len(r[0]) for r in rows) if rows else 4
        lines = [f"{self.title}: {_count(len(self.volumes), 'volume')}, {_count(len(self.boundaries), 'boundary', 'boundaries')}, "
                 f"{_count(len(self.paths), 'path')} (t = {t:g} s)"]
        lines.append(f"{'path'.ljust(w)}  {'type':<10}  {'from':<14}  {'to':<14}  value")
        for name, kind, a, b, text in rows:
            lines.append(f"{name.ljust(w)}  {kind:<10}  {a:<14}  {b:<14}  {text}")
        return "\n".join(lines)

    def compile(self):
        """Validate and compile into a :class:`fvthermal.compiled.CompiledNetwork`."""
        from .compiled import compile_network

        return compile_network(self)

    def equations(self):
        """The symbolic energy equations, one per volume (:class:`fvthermal.symbolic.Equations`)."""
        from .symbolic import network_equations

        return network_equations(self)
