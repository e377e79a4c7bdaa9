"""The damper's one vectorised signal: every time- and temperature-dependent coefficient of a compiled layout.

Layout of the signal vector: ``[h | A | G_sliding | A_radiation | mdot | sources | gas V, dV/dt]``; the masses
the streams have moved are a second, small group (:meth:`DamperSignal.masses`).

* areas and sliding conductances are multiplier × overlap(x) of a row
  ``[s_lo + s1 x, s_hi + s1 x] ∩ [a0 + a1 x, b0 + b1 x]`` (docs/model.md §3);
  rows whose overlap cannot change over the stroke are evaluated once, the
  moving ones per sample: that time-only part (:meth:`DamperSignal.time_part`)
  is cached by the engine per sample grid, so an averaged solver that re-averages
  at new temperatures over the same period samples computes it once; at one time it is kept for the next call
  (the explicit step asks for the masses at t_n+1, then for the coefficients at t_n+1), and over an announced
  step grid it is evaluated a block of steps at a time (:class:`_StepBlocks`, the same values to the bit);
* h from :class:`fvthermal.damper.heat.ConvectionClasses` (the registered convection methods) at the current
  temperatures (oil properties at each chamber's bulk temperature, the gas at
  its temperature and mean-volume pressure);
* the streams ``mdot = rho · rate · ẋ`` (docs/model.md §4: mean or upstream density) and, in the second group, the
  mass each has moved since t = 0, ``rho · rate · (x - x(0))``: the solvers move exactly that mass per step, so the
  chamber masses follow the kinematics at any step, even one that aliases the 10 Hz wave;
* the dissipated power ``P = F ẋ`` (F from the force tables at the upstream
  chamber's temperature, or prescribed by the excitation), deposited by the
  paper's rule with the β / α_bv alternative, plus the kinetic-energy transfer
  ``K ṁ (r_o ẋ)²/2`` (docs/model.md §5) and seal/band friction;
* the gas volume ``V = A (L0 + L1 x)`` and ``dV/dt = A L1 ẋ``, exact.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ConfigError
from .heat import gas_properties
from .rows import Rows

__all__ = ["DamperSignal", "Rows", "P_ATM"]

P_ATM = 101325.0  # [Pa]


class DamperSignal:
    """Callable ``(t, T) -> (size,)`` or ``(K, size)``: the coefficients of a compiled layout, built from its frozen
    record (:class:`fvthermal.damper.record.LayoutRecord`; ``rec``)."""

    def __init__(self, rec):
        from geometry.components import overlap_extrema

        self.rec = c = rec
        nc, ns, nr = c.n_conv, c.n_slide, c.n_rad
        nl = len(c.liquids)
        self.off_h, self.off_A = 0, nc
        self.off_G = 2 * nc
        self.off_rad = self.off_G + ns
        self.off_mdot = self.off_rad + nr
        self.off_src = self.off_mdot + len(c.streams)
        self.off_gas = self.off_src + nl + len(c.friction_targets)
        self.size = max(1, self.off_gas + (2 if c.gas is not None else 0))
        (self.s_lo, self.s_hi, self.s1, self.a0, self.a1, self.b0, self.b1, self.mult,
         self.sh_lo, self.sh_hi, self.sh_s) = c.rows
        omin, omax = overlap_extrema(self.s_lo, self.s_hi, self.s1, self.a0, self.a1, self.b0, self.b1, *c.stroke)
        const = (omax - omin) <= 1e-15 * np.maximum(1.0, omax)
        shifted = ((self.sh_lo != 0) | (self.sh_hi != 0) | (self.sh_s != 0)) if c.expansion else np.zeros(len(self.mult), dtype=bool)
        self.const_val = omax * self.mult
        self.var = np.flatnonzero(~const & ~shifted)  # time-only: cached per sample grid
        self.var_T = np.flatnonzero(shifted)  # move with the oil's expansion too: evaluated every call
        if c.expansion:
            self.rho0 = float(c.oil.density(c.T_ini, check=False))
        # temperature indices and constants
        self.idx_ch = c.idx_ch
        self.idx_gas = c.idx_gas
        self.V_gas0 = float(c.gas.volume(0.0)) if c.gas is not None else None
        self.rates = np.array([s[3] for s in c.streams])
        self.up = np.array([s[1] for s in c.streams], dtype=int)
        self.down = np.array([s[2] for s in c.streams], dtype=int)
        self.consts = dict(c.consts)
        self.scale = dict(c.scale)
        self.stream_density = c.stream_density
        pw = c.power
        self.has_power, self.coef, self.kin = pw.has_power, pw.coef, pw.kin
        self.p_up, self.p_down = pw.p_up, pw.p_down
        self.includes_gas, self.gas_force_area = pw.includes_gas, pw.gas_force_area
        self._averager = None
        self._tp_t, self._tp = None, None  # the time part at the last scalar time
        # an excitation filled while it is being solved (SampledMotion.fill) may change at times already evaluated:
        # its time parts are never kept
        self._keep = not callable(getattr(c.ex, "fill", None))
        self.blocks = _StepBlocks(self._time_part)
        # the compiled h at one time (fvthermal.damper.compiled): planned after COMPILE_AFTER scalar calls (a run with a
        # few never pays numba's start-up), or at once by use_compiled(True); compiled_reason says why not
        self._compiled = self._tail = None
        self._scalar_calls = 0
        self.compiled_reason = "not planned yet"
        self.explicit_reason = "not asked yet"
        self._runners = {}  # the compiled explicit steps built (explicit_runner), per group layout

    # ------------------------------------------------------------ time-only part
    def overlaps_rows(self, x, rows, delta=0.0):
        """Multiplier × overlap of ``rows`` at extensions ``x`` (K, 1) and free-surface shift ``delta``: (K, len(rows))."""
        s1 = self.s1[rows] * x + delta * self.sh_s[rows]
        lo = np.maximum(self.s_lo[rows] + s1, self.a0[rows] + self.a1[rows] * x + delta * self.sh_lo[rows])
        hi = np.minimum(self.s_hi[rows] + s1, self.b0[rows] + self.b1[rows] * x + delta * self.sh_hi[rows])
        return np.maximum(hi - lo, 0.0) * self.mult[rows]

    def expansion_shift(self, x, Tch):
        """Rise [m] of the free surface: dV_th / A, dV_th = sum_i V_i(x) (rho_0/rho(T_i) - 1) (docs/model.md §3);
        the oil's mass is fixed, its volume follows rho(T). Shape of ``x``."""
        rho = self.rec.oil.density(Tch, check=False)
        dV = sum(f.volume(x) * (self.rho0 / rho[i] - 1.0) for i, f in enumerate(self.rec.liquids))
        return dV / self.rec.expansion["area"]

    def time_part(self, t):
        """The time-only part (x, v, the moving overlaps, a prescribed force) at times ``t``: computed once per sample
        grid by the engine's cache (:class:`fvthermal.network.SignalGroup` ``time_part``/``combine``); at a scalar
        time kept for the next call at the same time, and taken from the announced step grid's block when ``t`` is
        one of its times (:meth:`step_grid`); neither for an excitation that is filled while it is solved."""
        if np.ndim(t) == 0 and self._keep:
            t = float(t)
            if t != self._tp_t:
                self._tp = self.blocks.get(t)
                self._tp_t = t
            return self._tp
        return self._time_part(t)

    def step_grid(self, t0, dt, n):
        """Announce that the next scalar calls will be at ``t0 + k dt``, k = 0..n - 1 (the explicit step's times):
        their time parts are then evaluated a block at a time (:class:`_StepBlocks`)."""
        self.blocks.announce(float(t0), float(dt), int(n) if self._keep else 0)

    def _time_part(self, t):
        x, v, F_given = self.kinematics(t)
        ov = self.overlaps_rows(x, self.var) if len(self.var) else np.zeros((x.shape[0], 0))
        return (np.ndim(t) == 0, x, v, ov, F_given)

    def kinematics(self, t):
        """Extension x, speed v (K, 1) and the prescribed force (or None) at times ``t``."""
        ta = np.atleast_1d(np.asarray(t, dtype=float))
        ex = self.rec.ex
        x = np.asarray(ex.x(ta), dtype=float).reshape(-1, 1)
        v = np.asarray(ex.v(ta), dtype=float).reshape(-1, 1)
        F_given = np.asarray(ex.force(ta), dtype=float).reshape(v.shape) if getattr(ex, "has_force", False) else None
        return x, v, F_given

    def context(self, K, v, T):
        """What the convection classes read at temperatures ``T`` and speeds ``v`` (K, 1): properties, constants."""
        c, oil = self.rec, self.rec.oil
        Tch = T[self.idx_ch]
        nu, k = oil.kinematic_viscosity(Tch, check=False), oil.conductivity(Tch, check=False)
        # Pr = mu c_p / k, mu = rho nu: the operations of OilProperties.prandtl with nu and k computed once
        Pr = oil.density(Tch, check=False) * nu * oil.specific_heat(Tch, check=False) / k
        ctx = _Ctx(K, v, T, nu, k, Pr, oil.expansion_coefficient(Tch, check=False), c.T_amb, scale=self.scale, **self.consts)
        if c.gas is not None:
            species, R, cv, m_gas = c.gas_props
            Tg = T[self.idx_gas]
            p_gas = m_gas * R * Tg / self.V_gas0  # mean-volume pressure for the properties
            ctx.T_gas = Tg
            ctx.gas_nu, ctx.gas_k, ctx.gas_Pr = map(float, gas_properties("N2" if species == "N2" else "air", Tg, p_gas))
        return ctx

    #: scalar-time evaluations before the compiled h is planned (:meth:`use_compiled`)
    COMPILE_AFTER = 64

    def use_compiled(self, flag=True):
        """Evaluate h at one time with the compiled kernel (:mod:`fvthermal.damper.compiled`) if it covers this
        configuration (``flag``), or always by numpy (``flag`` False; the reference). Returns whether it is used;
        :attr:`compiled_reason` says why not."""
        self._compiled = self._tail = None
        self._scalar_calls = -1
        if not flag:
            self.compiled_reason = "turned off (use_compiled(False))"
            return False
        from .compiled import plan, plan_tail

        try:
            self._compiled, why_h = plan(self)
            self._tail, why_t = plan_tail(self)
        except Exception as exc:  # numba could not compile or cache here (no writable cache, an old LLVM...): numpy
            self._compiled = self._tail = None
            why_h, why_t = f"numba failed ({type(exc).__name__}: {exc})", None
        why = [w for w in (why_h, why_t) if w]
        some = " (the rest compiled)" if self._compiled is not None or self._tail is not None else ""
        self.compiled_reason = "compiled" if not why else f"numpy fallback: {'; '.join(why)}{some}"
        return not why

    def explicit_runner(self, main, transferred, const_main, const_transferred):
        """The compiled explicit Euler step of this signal's network (:class:`fvthermal.elements.SignalGroup`
        ``compiled``; :func:`fvthermal.damper.compiled.explicit_runner`), or None: numba absent, a configuration the
        kernels do not cover, or :meth:`use_compiled` turned off. :attr:`explicit_reason` says which."""
        if self.compiled_reason.startswith("turned off"):
            self.explicit_reason = self.compiled_reason
            return None
        from .compiled import explicit_runner

        key = tuple((id(g), d.tobytes(), None if i is None else i.tobytes()) for g, d, i in (*main, *transferred))
        key += (np.asarray(const_transferred).tobytes(),)
        got = self._runners.get(key)
        if got is None:
            try:
                got = explicit_runner(self, main, transferred, const_main, const_transferred)
            except Exception as exc:  # numba could not compile or cache here: the numpy step
                got = None, f"numba failed ({type(exc).__name__}: {exc})"
            self._runners[key] = got
        run, why = got
        self.explicit_reason = "compiled" if run is not None else f"numpy step: {why}"
        return run

    def _h_one(self, K, v, T):
        """h of every path at one time: the compiled kernel where it covers the configuration, else numpy."""
        if self._scalar_calls >= 0:
            self._scalar_calls += 1
            if self._scalar_calls >= self.COMPILE_AFTER:
                self.use_compiled(True)
        if self._compiled is not None:
            return self._compiled(v[0, 0], T)
        return self.rec.classes.h(self.context(K, v, T))

    # ------------------------------------------------------------ the signal
    def stream_rho(self, v, Tch):
        """The streams' oil density [kg/m³] (docs/model.md §4): at the chambers' mean temperature, or upstream's."""
        if self.stream_density == "mean":
            return float(self.rec.oil.density(float(Tch.sum() / len(Tch)), check=False))  # np.mean's operations
        return self.rec.oil.density(np.where(v >= 0, Tch[self.up], Tch[self.down]), check=False)

    def masses(self, t, T):
        """The mass [kg] each stream has moved since t = 0, ``rho · rate · (x(t) - x(0))`` (docs/model.md §4): the
        antiderivative of its flow, so that a step moves exactly the mass the kinematics move. The second signal
        group (the solvers ask for it at t_n+1, where the coefficients are not needed): (n_streams,) or (K, n_streams)."""
        scalar = np.ndim(t) == 0
        _, x, v = self.time_part(t)[:3] if scalar else (False, *self.kinematics(t)[:2])
        T = np.asarray(T, dtype=float)
        if scalar and self._tail is not None and len(self.rates):
            return self._tail.masses(x[0, 0], v[0, 0], T)
        m = self.stream_rho(v, T[self.idx_ch]) * self.rates * (x - self.rec.x0)
        return m[0] if scalar else m

    def __call__(self, t, T):
        return self.combine(self.time_part(t), T)

    def combine(self, tp, T):
        """The signal from its time-only part ``tp`` and the temperatures ``T``."""
        c = self.rec
        scalar, x, v, ov, F_given = tp
        K = x.shape[0]
        out = np.empty((K, self.size))
        out[:, self.off_A:self.off_mdot] = self.const_val
        if len(self.var):
            out[:, self.off_A + self.var] = ov
        T = np.asarray(T, dtype=float)
        delta = self.delta(x, T)
        if len(self.var_T):
            out[:, self.off_A + self.var_T] = self.overlaps_rows(x, self.var_T, delta)
        nc = c.n_conv
        if nc:
            out[:, self.off_h:self.off_h + nc] = self._h_one(K, v, T) if scalar and K == 1 else c.classes.h(self.context(K, v, T))
        if not (scalar and K == 1 and F_given is None and self._tail is not None
                and self._tail(x[0, 0], v[0, 0], T, np.asarray(delta).flat[0], out[0, self.off_mdot:])):
            out[:, self.off_mdot:] = self.tail(x, v, F_given, T, delta)
        return out[0] if scalar else out

    def delta(self, x, T):
        """The free-surface excursion of the expanding oil at extensions ``x`` (0 without thermal expansion)."""
        return self.expansion_shift(x, T[self.idx_ch]) if self.rec.expansion is not None else 0.0

    def tail(self, x, v, F_given, T, delta):
        """The entries after the areas, ``[mdot | sources | gas V, dV/dt]``, at extensions ``x`` and speeds
        ``v`` (K, 1): what does not grow with the subdivision, (K, size - off_mdot)."""
        c = self.rec
        K = x.shape[0]
        out = np.empty((K, self.size - self.off_mdot))
        o_src, o_gas = self.off_src - self.off_mdot, self.off_gas - self.off_mdot
        Tch = T[self.idx_ch]
        if c.gas is not None:
            species, R, cv, m_gas = c.gas_props
            Tg = T[self.idx_gas]
        ns = len(self.rates)
        if ns:
            out[:, :ns] = self.stream_rho(v, Tch) * self.rates * v
        nl = len(self.idx_ch)
        q = 0.0
        out[:, o_src + nl:o_gas] = 0.0
        if self.has_power:
            reb = v >= 0
            if F_given is not None:
                F = F_given
            else:
                F = c.force.force(v, np.where(reb, Tch[self.p_up], Tch[self.p_down]))
            if self.includes_gas:  # the gas pushes the rod out: hydraulic = measured + (p - p_atm) A_r (docs/model.md §5)
                V = c.gas.volume(x)
                if c.expansion is not None and c.expansion["gas"] == c.gas.name:
                    V = V - c.gas.area * delta  # the expanded oil's level rise shrinks the gas (docs/model.md §3)
                F = F + (m_gas * R * Tg / V - P_ATM) * self.gas_force_area
            F_h = F
            fr = c.force.friction if c.friction_targets else 0.0
            if fr:
                F_h = F - fr * np.sign(v)
            P = np.maximum(F_h * v, 0.0)
            q = np.where(reb, self.coef[0], self.coef[1]) * P
            if self.kin is not None:
                ik, Kk, r_o = self.kin
                ek = np.where(reb[:, 0], -Kk, Kk) * np.abs(out[:, ik]) * 0.5 * (r_o * v[:, 0]) ** 2  # leaves upstream
                q[:, self.up[ik]] += ek
                q[:, self.down[ik]] -= ek
            if fr:
                pf = fr * np.abs(v[:, 0]) / len(c.friction_targets)
                out[:, o_src + nl:o_gas] = pf[:, None]
        out[:, o_src:o_src + nl] = q
        if c.gas is not None:
            V_gas = c.gas.volume(x[:, 0])
            if c.expansion is not None and c.expansion["gas"] == c.gas.name:
                V_gas = V_gas - c.gas.area * np.broadcast_to(delta, x.shape)[:, 0]  # quasi-static: dV/dt keeps A dL/dx x'
                if np.any(V_gas <= 0):
                    raise ConfigError(f"oil.thermal_expansion: the expanding oil fills the gas space {c.gas.name!r} "
                                      f"(oil temperatures {np.round(Tch - 273.15, 1).tolist()} °C)")
            out[:, o_gas] = V_gas
            out[:, o_gas + 1] = c.gas.dV_dx * v[:, 0]
        return out

    def averager(self, ts, T, weights, pairs, columns, rows=None):
        """Period means for the engine (:class:`fvthermal.network.SignalGroup` ``averager``): overlaps averaged
        analytically against each shared h(t) (:mod:`fvthermal.damper.averaging`); with ``rows`` also over
        ``ts[rows]``, from the same samples."""
        if self._averager is None:
            from .averaging import OverlapAverager

            self._averager = OverlapAverager(self)
        return self._averager(ts, T, weights, pairs, columns, rows=rows)


class _StepBlocks:
    """The time parts of an announced step grid ``t0 + k dt`` (k = 0..n - 1), evaluated ``size`` steps at a time.

    A fixed-step solver asks for the time part at one time per step: one at a time, that is some twenty numpy calls
    on one number each. Over an announced grid the times are computed with the solver's own expression
    ``t0 + k * dt``, evaluated as one array, and a call at exactly one of them gets its row. Elementwise numpy
    operations give an element the same bits whatever the array's length, so the values are those of the one-time
    evaluation to the bit: checked on the first row of every block (a mismatch turns the blocks off for good) and in
    tests/unit/damper/test_signal_fast.py. Any other time is evaluated on its own.
    """

    def __init__(self, evaluate, size: int = 256):
        self.evaluate, self.size = evaluate, int(size)
        self.grid, self.k0, self.block = None, 0, None
        self.exact = True
        self.hits = 0

    def announce(self, t0, dt, n):
        self.grid = (t0, dt, n) if n > 0 and self.exact and math.isfinite(t0) and dt > 0 else None
        self.block = None

    def get(self, t):
        g = self.grid
        if g is not None:
            t0, dt, n = g
            k = int(round((t - t0) / dt))
            if 0 <= k < n and t0 + k * dt == t:
                b = self.block
                if b is None or not (self.k0 <= k < self.k0 + len(b[0])):
                    b = self._fill(k)
                if b is not None:
                    i = k - self.k0
                    self.hits += 1
                    return (True, b[0][i:i + 1], b[1][i:i + 1], b[2][i:i + 1], None if b[3] is None else b[3][i:i + 1])
        return self.evaluate(t)

    def _fill(self, k):
        t0, dt, n = self.grid
        ts = t0 + np.arange(k, min(n, k + self.size)) * dt  # the solver's t0 + k * dt, element by element
        _, x, v, ov, F = self.evaluate(ts)
        one = self.evaluate(float(ts[0]))
        first = (x[:1], v[:1], ov[:1], None if F is None else F[:1])
        if not all((a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))
                   for a, b in zip(first, one[1:])):
            self.exact, self.grid, self.block = False, None, None
            return None
        self.k0, self.block = k, (x, v, ov, F)
        return self.block


class _Ctx:
    """What :meth:`ConvectionClasses.h` reads: speeds, temperatures, fluid properties, constants (``consts``: one
    attribute each, the registered methods' ``constants``)."""

    def __init__(self, K, v, T, oil_nu, oil_k, oil_Pr, oil_beta, T_amb, *, scale, **consts):
        self.K, self.v, self.T = K, v, T
        self.oil_nu, self.oil_k, self.oil_Pr, self.oil_beta = oil_nu, oil_k, oil_Pr, oil_beta
        self.T_amb, self.scale = T_amb, scale
        self.__dict__.update(consts)
        self.T_gas = self.gas_nu = self.gas_k = self.gas_Pr = None
        self.air = self.free = None
