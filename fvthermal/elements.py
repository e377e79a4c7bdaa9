"""The elements of a network: volumes, boundaries, heat paths, coefficient signals, and the builders of many.

They hold data and check it; :class:`fvthermal.network.Network` collects them and is compiled by
:mod:`fvthermal.compiled` and written as equations by :mod:`fvthermal.symbolic`, which import this module,
never the network (no import circle). The sign convention and the energy of a volume are stated once, in
:mod:`fvthermal.network`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Union

import numpy as np

from .errors import NetworkError

__all__ = ["SIGMA", "SignalGroup", "Signal", "Solid", "Liquid", "Gas", "Junction", "Boundary", "Conduction", "Convection", "Radiation", "Advection", "Source", "build_many", "axial_resistance", "radial_resistance"]

#: Stefan–Boltzmann constant [W/m² K⁴] (CODATA 2018).
SIGMA = 5.670374419e-8


@dataclass(frozen=True, eq=False)
class SignalGroup:
    """A vectorised coefficient function shared by ``size`` paths.

    Parameters
    ----------
    name : str
        Readable name, shown in connection tables.
    func : callable
        ``func(t, T) -> ndarray``. With a scalar ``t`` it returns shape
        ``(size,)``. If ``vectorized_time`` is true it must also accept a 1-D
        array ``t`` of shape ``(K,)`` and return ``(K, size)`` (the periodic
        solver averages over a period that way).
    size : int
        Number of entries.
    vectorized_time : bool
        Whether ``func`` accepts an array of times.
    time_part, combine : callable, optional
        A split of ``func`` into a part that depends on time only and the rest:
        ``func(t, T) == combine(time_part(t), T)``. ``time_part(t)`` takes the
        same ``t`` as ``func`` (a scalar, or with ``vectorized_time`` an array of
        times) and returns anything ``combine`` accepts (an array, a tuple, a
        dict). The engine then computes ``time_part`` once per sample grid and
        caches it (:class:`fvthermal.coefficients.TimePartCache`): an averaging
        solver that re-averages at new temperatures over the same times only
        calls ``combine``. ``func`` is still required (the reference the split
        must reproduce); give both or neither.
    averager : callable, optional
        ``averager(ts, T, weights, pairs, columns) -> (means, samples)``: what a
        period averaging needs of this group, computed the way the group knows
        best (:mod:`fvthermal.averaged`). ``pairs`` (P, 2) asks for the mean over
        the times ``ts`` (weighted by ``weights`` (K,) summing to 1, or plain
        where ``weights`` is None) of ``sig[i] * sig[j]`` per row, of ``sig[i]``
        alone where ``j == -1``; ``columns`` (C,) for the values of those entries
        at each time, ``(K, C)``. It must equal the sample means of ``func`` to
        round-off, or return None to decline; the engine uses it when every averaged coefficient comes from
        groups that have one. An averager that takes the keyword ``rows`` (indices of ``ts``; plain means) answers
        a coarse rule nested in the full one from the same evaluation: the pair of answers over ``ts`` and over
        ``ts[rows]`` (:meth:`fvthermal.compiled_means.CoefficientMeans.coefficients_mean`'s ``subset``).
    step_grid : callable, optional
        ``step_grid(t0, dt, n)``: told by a fixed-step solver (explicit Euler)
        that its next scalar calls will be at ``t0 + k dt``, k < n, so that the
        group can evaluate their time-only parts in blocks; ``n = 0`` ends it.
        The values must not change (a group that cannot block ignores it).
    compiled : object, optional
        A compiled form of the group for the explicit Euler step (:mod:`fvthermal.explicit_numba`): an object with
        ``explicit_runner(main, transferred, const_main, const_transferred)`` returning a block runner or None.
        Every group of the network must offer the same one (the whole step then runs compiled), else the numpy
        step runs.
    """

    name: str
    func: Callable
    size: int
    vectorized_time: bool = False
    time_part: Callable | None = None
    combine: Callable | None = None
    averager: Callable | None = None
    step_grid: Callable | None = None
    compiled: object = None

    def __post_init__(self):
        if not isinstance(self.size, (int, np.integer)) or self.size < 1:
            raise NetworkError(f"signal group {self.name!r}: size={self.size!r}, allowed: integer >= 1")
        if (self.time_part is None) != (self.combine is None):
            raise NetworkError(f"signal group {self.name!r}: time_part and combine must be given together (got only "
                               f"{'time_part' if self.combine is None else 'combine'})")

    def __getitem__(self, i: int) -> "Signal":
        if not 0 <= i < self.size:
            raise NetworkError(f"signal group {self.name!r}: index {i} outside 0..{self.size - 1}")
        return Signal(self, int(i))

    def __iter__(self):
        return (Signal(self, i) for i in range(self.size))

    def entries(self, start: int, stop: int) -> list:
        """The entries ``start .. stop - 1`` as a list of :class:`Signal` (one range check for all)."""
        if not 0 <= start <= stop <= self.size:
            raise NetworkError(f"signal group {self.name!r}: entries {start}..{stop - 1} outside 0..{self.size - 1}")
        return _signals(self, range(start, stop))


@dataclass(frozen=True, slots=True)
class Signal:
    """Entry ``index`` of a :class:`SignalGroup`."""

    group: SignalGroup
    index: int

    def __repr__(self) -> str:
        return f"{self.group.name}[{self.index}]"


Coefficient = Union[float, int, Callable, Signal]


def _check_constant(owner: str, field_name: str, value, *, positive: bool = False, allow_zero: bool = True):
    """Refuse NaN/inf and negative constants; callables and signals pass (checked at run time)."""
    if callable(value) or isinstance(value, Signal):
        return
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise NetworkError(f"{owner}: {field_name}={value!r} is not a number, a callable f(t, T) or a Signal") from None
    if not math.isfinite(v):
        raise NetworkError(f"{owner}: {field_name}={v!r}, allowed: a finite number")
    if positive and (v < 0 or (v == 0 and not allow_zero)):
        rng = "> 0" if not allow_zero else ">= 0"
        raise NetworkError(f"{owner}: {field_name}={v!r}, allowed: {rng}")


def _count(n: int, one: str, many: str | None = None) -> str:
    """``"1 boundary"``, ``"2 boundaries"``: a count with its noun in the right number."""
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _check_name(kind: str, name) -> None:
    if not isinstance(name, str) or not name.strip():
        raise NetworkError(f"{kind} name {name!r}: a non-empty string is required")


def _check_fields(obj) -> None:
    """The checks of a volume or path declared in its ``_checks``: (field, label, positive, allow_zero)."""
    _check_name("path" if obj.kind in _PATH_KINDS else obj.kind, obj.name)
    for f, label, positive, allow_zero in obj._checks:
        _check_constant(f"{obj.kind} {obj.name!r}", label, getattr(obj, f), positive=positive, allow_zero=allow_zero)


_PATH_KINDS = ("conduction", "convection", "radiation", "advection", "source")


# ---------------------------------------------------------------- volumes
@dataclass(frozen=True)
class Solid:
    """A solid control volume of constant heat capacity ``C`` [J/K] (docs/model.md §5, eqs. 22–25)."""

    name: str
    C: float
    kind = "solid"
    _checks = (("C", "C [J/K]", True, False),)

    def __post_init__(self):
        _check_fields(self)

    @classmethod
    def from_mass(cls, name: str, mass: float, cp: float) -> "Solid":
        """A solid of ``mass`` [kg] and specific heat ``cp`` [J/kg K]."""
        _check_constant(f"solid {name!r}", "mass [kg]", mass, positive=True, allow_zero=False)
        _check_constant(f"solid {name!r}", "cp [J/kg K]", cp, positive=True, allow_zero=False)
        return cls(name, float(mass) * float(cp))


@dataclass(frozen=True)
class Liquid:
    """An open liquid volume: mass ``mass0`` [kg] at t = 0, changed by its advection paths.

    Specific heat ``c(T) = c0 + c1 (T - T_ref)`` [J/kg K]; energy
    ``m u(T)`` with ``u = c0 (T - T_ref) + c1/2 (T - T_ref)^2`` (docs/model.md §5,
    eq. 16: ``m c(T) dT/dt = sum_in mdot [u(T_up) - u(T)] + sum Q``).
    """

    name: str
    mass0: float
    c0: float
    c1: float = 0.0
    T_ref: float = 293.15
    kind = "liquid"

    def __post_init__(self):
        _check_name("liquid", self.name)
        own = f"liquid {self.name!r}"
        _check_constant(own, "mass0 [kg]", self.mass0, positive=True, allow_zero=False)
        _check_constant(own, "c0 [J/kg K]", self.c0, positive=True, allow_zero=False)
        _check_constant(own, "c1 [J/kg K^2]", self.c1)
        _check_constant(own, "T_ref [K]", self.T_ref, positive=True, allow_zero=False)


@dataclass(frozen=True)
class Gas:
    """A closed ideal-gas volume (docs/model.md §5, eqs. 17–21).

    ``m c_v dT/dt = sum Q - p dV/dt`` with ``p V = m R T``, so the compression
    work is ``-m R T dV/dt / V``; ``volume`` and ``volume_rate`` are coefficient
    specs of time giving V [m³] and dV/dt [m³/s].
    """

    name: str
    mass: float
    cv: float
    R: float
    volume: Coefficient
    volume_rate: Coefficient = 0.0
    kind = "gas"

    def __post_init__(self):
        _check_name("gas", self.name)
        own = f"gas {self.name!r}"
        _check_constant(own, "mass [kg]", self.mass, positive=True, allow_zero=False)
        _check_constant(own, "cv [J/kg K]", self.cv, positive=True, allow_zero=False)
        _check_constant(own, "R [J/kg K]", self.R, positive=True, allow_zero=False)
        _check_constant(own, "volume [m3]", self.volume, positive=True, allow_zero=False)
        _check_constant(own, "volume_rate [m3/s]", self.volume_rate)


@dataclass(frozen=True)
class Junction:
    """A massless node: its heat rates balance at every instant."""

    name: str
    kind = "junction"

    def __post_init__(self):
        _check_name("junction", self.name)


@dataclass(frozen=True)
class Boundary:
    """A boundary at a fixed temperature ``T`` [K] or a prescribed ``T(t)`` (callable of t)."""

    name: str
    T: Union[float, Callable[[float], float]]
    kind = "boundary"

    def __post_init__(self):
        _check_name("boundary", self.name)
        if not callable(self.T):
            _check_constant(f"boundary {self.name!r}", "T [K]", self.T, positive=True, allow_zero=False)

    def temperature(self, t):
        return float(self.T(t)) if callable(self.T) else float(self.T)


# ---------------------------------------------------------------- paths
@dataclass(frozen=True)
class Conduction:
    """Conduction ``Q = G (T_a - T_b)``, ``G`` [W/K] a coefficient spec.

    Use :meth:`from_resistances` for series resistances (docs/model.md §5, eq. 24:
    two half-lengths plus an optional contact resistance).
    """

    name: str
    a: str
    b: str
    G: Coefficient
    kind = "conduction"
    _checks = (("G", "G [W/K]", True, True),)

    def __post_init__(self):
        _check_fields(self)

    @classmethod
    def from_resistances(cls, name: str, a: str, b: str, *resistances: float) -> "Conduction":
        """Series resistances [K/W] -> one conduction path of ``G = 1 / sum(R)``."""
        for i, r in enumerate(resistances):
            _check_constant(f"conduction {name!r}", f"resistance[{i}] [K/W]", r, positive=True)
        total = float(sum(resistances))
        if total <= 0:
            raise NetworkError(f"conduction {name!r}: total resistance {total!r} K/W, allowed: > 0")
        return cls(name, a, b, 1.0 / total)


@dataclass(frozen=True)
class Convection:
    """Convection ``Q = h A (T_a - T_b)``: ``h`` [W/m² K] and ``area`` [m²] coefficient specs."""

    name: str
    a: str
    b: str
    h: Coefficient
    area: Coefficient
    kind = "convection"
    _checks = (("h", "h [W/m2 K]", True, True), ("area", "area [m2]", True, True))

    def __post_init__(self):
        _check_fields(self)


@dataclass(frozen=True)
class Radiation:
    """Grey radiation ``Q = sigma F A (T_a^4 - T_b^4)``.

    ``F`` is the radiative exchange factor (ε for a small surface in large
    surroundings; ``1/(1/ε_i + (A_i/A_o)(1/ε_o - 1))`` between concentric
    cylinders, Incropera eq. 13.20), ``area`` [m²] the area ``A`` it refers to.
    """

    name: str
    a: str
    b: str
    area: Coefficient
    exchange_factor: Coefficient
    kind = "radiation"
    _checks = (("area", "area [m2]", True, True), ("exchange_factor", "exchange_factor [-]", True, True))

    def __post_init__(self):
        _check_fields(self)


@dataclass(frozen=True)
class Advection:
    """Upwind enthalpy flow carried by a signed mass flow ``mdot`` [kg/s], positive a -> b.

    Both ends are liquids of the same fluid. The stream carries the upstream
    liquid's ``u(T_up)`` (docs/model.md §4): ``Q = max(mdot, 0) u(T_a) + min(mdot, 0) u(T_b)``,
    and moves ``mdot`` of mass, so oil mass is conserved to round-off.

    ``transferred`` (optional) is the *antiderivative* of ``mdot``: the net mass
    [kg] moved a -> b since t = 0, ``m(t) = int_0^t mdot dt'`` (for a damper's
    chamber stream, ``rho A (x(t) - x(0))``), a coefficient spec like ``mdot``.
    When it is given, a time step from ``t_n`` to ``t_{n+1}`` does not sample
    ``mdot`` but moves exactly ``m(t_{n+1}) - m(t_n)`` (its mass flow over the
    step is the secant, or for BDF2 the BDF derivative of ``m``), so the liquid
    masses equal ``M0 + sum of m(t)`` to round-off at any step, even one that
    aliases a fast wave. The enthalpy the stream carries uses the same flow,
    so the energy ledger still closes. ``mdot`` is still used where a rate at
    an instant is needed (averaging, Jacobians of resolved checks).
    """

    name: str
    a: str
    b: str
    mdot: Coefficient
    transferred: Coefficient | None = None
    kind = "advection"

    def __post_init__(self):
        _check_name("path", self.name)
        _check_constant(f"advection {self.name!r}", "mdot [kg/s]", self.mdot)
        if self.transferred is not None:
            _check_constant(f"advection {self.name!r}", "transferred [kg]", self.transferred)


@dataclass(frozen=True)
class Source:
    """A heat source ``Q`` [W] into ``volume``: a constant, ``Q(t, T)`` or a Signal (e.g. a damper's F·ẋ)."""

    name: str
    volume: str
    Q: Coefficient
    kind = "source"

    def __post_init__(self):
        _check_name("path", self.name)
        _check_constant(f"source {self.name!r}", "Q [W]", self.Q)


VOLUME_TYPES = (Solid, Liquid, Gas, Junction)
PATH_TYPES = (Conduction, Convection, Radiation, Advection, Source)


_MAKERS: dict = {}
_NUMBERS = {float, int, np.float64, np.int64}


def _instances(cls, fields, rows) -> list:
    """Instances of the frozen dataclass ``cls`` from tuples of field values, without running ``__init__`` (the
    caller has checked them). The loop is generated per class, as ``dataclasses`` generates ``__init__``, so that it
    stores each field by name without an inner loop (about 0.3 us per instance against 1.5 us through ``__init__``)."""
    make = _MAKERS.get((cls, fields))
    if make is None:
        args = ", ".join(f"v{i}" for i in range(len(fields)))
        body = "".join(f"        d[{f!r}] = v{i}\n" for i, f in enumerate(fields))
        src = (f"def make(new, cls, rows):\n    out = []\n    ap = out.append\n    for {args}, in rows:\n"
               f"        o = new(cls)\n        d = o.__dict__\n{body}        ap(o)\n    return out\n")
        ns: dict = {}
        exec(src, ns)  # noqa: S102 - a fixed template over the dataclass's own field names
        make = _MAKERS[(cls, fields)] = ns["make"]
    return make(object.__new__, cls, rows)


def _signals(group: SignalGroup, indices: range) -> list:
    """``[Signal(group, i) for i in indices]`` without ``__init__`` (the caller checked the range): each slot stored by
    its descriptor (a refined damper makes ~4 x 10^5 entries)."""
    new, cls, set_group, set_index = object.__new__, Signal, Signal.group.__set__, Signal.index.__set__
    out = []
    ap = out.append
    for i in indices:
        o = new(cls)
        set_group(o, group)
        set_index(o, i)
        ap(o)
    return out


def _column_ok(values, positive: bool, allow_zero: bool) -> bool:
    """Whether every value passes :func:`_check_constant` (all Signals, or all finite numbers in range); anything
    else (callables, other number types, a mix) is left to the one-at-a-time checks."""
    types = set(map(type, values))
    if types == {Signal}:
        return True
    if not types <= _NUMBERS:
        return False
    a = np.asarray(values, dtype=float)
    if a.ndim != 1 or not np.all(np.isfinite(a)):
        return False
    return not positive or bool(np.all(a >= 0) if allow_zero else np.all(a > 0))


def _indices(index: dict, names) -> np.ndarray:
    """``index[name]`` of each name, -1 for a name not in ``index``."""
    names = list(names)
    try:
        return np.fromiter(map(index.__getitem__, names), dtype=np.int64, count=len(names))
    except KeyError:  # an unknown name: -1 for it
        return np.array([index.get(n, -1) for n in names], dtype=np.int64)


def build_many(cls, **columns) -> list:
    """Many volumes or paths of one type (:class:`Solid`, :class:`Conduction`, :class:`Convection`,
    :class:`Radiation`) from columns: one equally long sequence per field (a plain value is repeated).

    The checks of one instance are applied column by column; when any fails, the instances are built one at a time,
    so that the first bad one is refused with its own message. Same objects as ``[cls(...) for ...]``, built about
    five times faster (a 10^5-volume damper makes ~4 x 10^5 of them)."""
    fields = tuple(f.name for f in dataclasses.fields(cls))
    if set(columns) != set(fields) or not hasattr(cls, "_checks"):
        raise NetworkError(f"build_many({cls.__name__}): fields {sorted(columns)}, required: {list(fields)}")
    seqs = [c for c in columns.values() if isinstance(c, (list, tuple, np.ndarray, range))]
    n = len(seqs[0]) if seqs else 1
    if any(len(c) != n for c in seqs):
        raise NetworkError(f"build_many({cls.__name__}): columns of lengths {sorted({len(c) for c in seqs})}, allowed: one length")
    cols = {f: (list(columns[f]) if isinstance(columns[f], (list, tuple, np.ndarray, range)) else [columns[f]] * n) for f in fields}
    names = cols["name"]
    ok = set(map(type, names)) <= {str} and all(map(str.strip, names)) and all(
        _column_ok(cols[f], positive, zero) for f, _, positive, zero in cls._checks)
    rows = zip(*(cols[f] for f in fields))
    return _instances(cls, fields, rows) if ok else [cls(*row) for row in rows]


def axial_resistance(length: float, k: float, area: float) -> float:
    """Axial conduction resistance ``L / (k A)`` [K/W] of a bar (half-lengths: pass L/2), docs/model.md eq. 24."""
    for nm, v in (("length", length), ("k", k), ("area", area)):
        if not (math.isfinite(v) and v > 0):
            raise NetworkError(f"axial_resistance: {nm}={v!r}, allowed: finite > 0")
    return length / (k * area)


def radial_resistance(r_in: float, r_out: float, k: float, length: float) -> float:
    """Radial resistance of a cylindrical shell ``ln(r_out/r_in) / (2 pi k l)`` [K/W], docs/model.md §5."""
    if not (0 < r_in < r_out and math.isfinite(r_out)):
        raise NetworkError(f"radial_resistance: r_in={r_in!r}, r_out={r_out!r}, allowed: 0 < r_in < r_out")
    if not (k > 0 and length > 0):
        raise NetworkError(f"radial_resistance: k={k!r}, length={length!r}, allowed: > 0")
    return math.log(r_out / r_in) / (2 * math.pi * k * length)
