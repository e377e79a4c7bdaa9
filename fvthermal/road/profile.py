"""Road micro-profiles as time signals at the wheels (docs/model.md §10; docs/data.md §7).

Two modes, one representation: a sum of harmonics on the grid of a discrete
Fourier transform, synthesised exactly by an inverse FFT,
``z(t) = sum_k A_k sin(2 pi f_k t + eps_k)`` with ``f_k = k / (N h)`` (``N``
samples of step ``h``), independent seeded phases ``eps = 2 pi (U - 1/2)``
(Demić & Diligenski 2016, eq. 22) for the left and the right track.

* **ISO 8608** (the physical default): the displacement PSD
  ``G_d(n) = G_d(n0) (n / n0)^-2`` with ``n0 = 0.1`` cycle/m and the class's
  geometric mean ``G_d(n0)`` (classes A–H, docs/data.md §7), over the standard's
  band 0.011–2.83 cycle/m. At the speed ``v`` a spatial frequency ``n`` is the
  temporal ``f = v n``; on the FFT grid ``dn = 1/(v N h)`` and each harmonic has
  the amplitude ``A_k = sqrt(2 G_d(n_k) dn)`` (one-sided PSD; the spectral
  representation method).
* **paper** (Demić & Diligenski 2016, eqs. 20–22): ``NH`` harmonics spread
  evenly over 0.015–35 Hz (each moved to the nearest FFT bin), with the
  amplitude law ``A(f) = (A0 + B0 f_p) / v`` (eq. 21), ``f_p = f / v`` the
  spatial frequency. The paper gives neither A0, B0 nor the frequency grid; the
  amplitudes fall as 1/v, which docs/model.md §10 flags as unphysical (a road's
  PSD in time scales as ``S(n)/v``): a mode kept for the paper's trends.

The rear wheels follow the front ones on the same track with the delay
``L / v`` (eq. 23, whose typo is corrected), applied as the exact phase shift
``-2 pi f L / v`` of every harmonic.

>>> spec = road_spectrum("C", speed=20.0, h=0.01, n_samples=1000, seed=1)
>>> z = spec.synthesize()
>>> z.shape
(4, 1000)
>>> bool(abs(spectral_amplitudes(z[0], spec.bins)[5] - spec.amplitudes[5]) < 1e-12)
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError

__all__ = [
    "ISO8608_GD_N0",
    "ISO8608_N0",
    "ISO8608_BAND",
    "ROAD_CLASSES",
    "PaperRoad",
    "RoadSpectrum",
    "RoadStream",
    "Coherence",
    "road_spectrum",
    "spectral_amplitudes",
    "CORNERS",
]

#: ISO 8608 class geometric means G_d(n0) [m^3] at n0 = 0.1 cycle/m, waviness w = 2 (docs/data.md §7).
ISO8608_GD_N0 = {"A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6, "F": 16384e-6, "G": 65536e-6,
                 "H": 262144e-6}
ISO8608_N0 = 0.1  # cycle/m
ISO8608_BAND = (0.011, 2.83)  # cycle/m, the standard's spatial-frequency range
ROAD_CLASSES = tuple(ISO8608_GD_N0) + ("paper",)
#: The wheels in the order of every corner array: front left, front right, rear left, rear right.
CORNERS = ("fl", "fr", "rl", "rr")


@dataclass(frozen=True)
class PaperRoad:
    """The paper's polyharmonic micro-profile (eqs. 20–22); A0 [m^2/s], B0 [m^3/s], band [Hz] (data: [A])."""

    n_harmonics: int = 100
    f_min_Hz: float = 0.015
    f_max_Hz: float = 35.0
    A0: float = 0.005
    B0: float = 0.0

    def __post_init__(self):
        if int(self.n_harmonics) != self.n_harmonics or self.n_harmonics < 1:
            raise ConfigError(f"road.paper.n_harmonics = {self.n_harmonics!r}, allowed: a whole number >= 1")
        if not (0 < self.f_min_Hz < self.f_max_Hz and math.isfinite(self.f_max_Hz)):
            raise ConfigError(f"road.paper band [{self.f_min_Hz!r}, {self.f_max_Hz!r}] Hz, allowed: 0 < f_min < f_max")
        for name in ("A0", "B0"):
            if not math.isfinite(getattr(self, name)):
                raise ConfigError(f"road.paper.{name} = {getattr(self, name)!r}, allowed: finite")


@dataclass(frozen=True)
class RoadSpectrum:
    """Harmonics on an FFT grid of ``n_fft`` samples of step ``h`` [s]; the signal is read on ``n_samples``.

    ``bins`` (int), ``amplitudes`` [m] and ``phases`` (shape (2, nb): left, right track) [rad]; ``delay``
    [s] is the rear wheels' lag behind the front ones.
    """

    road: str
    speed: float
    h: float
    n_samples: int
    n_fft: int
    bins: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray
    delay: float
    right_amplitudes: np.ndarray | None = None  # with a left/right coherence: the right track's amplitudes

    @property
    def frequencies(self) -> np.ndarray:
        """Temporal frequencies f_k [Hz] of the harmonics."""
        return self.bins / (self.n_fft * self.h)

    @property
    def rms(self) -> float:
        """Root mean square elevation of one track [m] (sum of A_k^2/2)."""
        return float(np.sqrt(0.5 * np.sum(self.amplitudes**2)))

    def synthesize(self) -> np.ndarray:
        """The elevations z_0 [m] at the wheels (fl, fr, rl, rr) at ``t = j h``, shape (4, n_samples)."""
        n = self.n_fft
        w = 2 * np.pi * self.frequencies
        out = np.empty((4, self.n_samples))
        for track in (0, 1):
            amp = self.amplitudes if (track == 0 or self.right_amplitudes is None) else self.right_amplitudes
            for rear in (0, 1):
                phase = self.phases[track] - (w * self.delay if rear else 0.0) - 0.5 * np.pi
                X = np.zeros(n // 2 + 1, dtype=complex)
                X[self.bins] = 0.5 * n * amp * np.exp(1j * phase)
                out[2 * rear + track] = np.fft.irfft(X, n)[: self.n_samples]
        return out

    def describe(self) -> str:
        f = self.frequencies
        kind = "paper polyharmonic" if self.road == "paper" else f"ISO 8608 class {self.road}"
        coh = "; left/right coherent at long wavelengths" if self.right_amplitudes is not None else ""
        return (f"{kind} road at {self.speed:g} m/s: {len(f)} harmonics, {f.min():.3g}-{f.max():.3g} Hz, "
                f"rms {1e3 * self.rms:.3g} mm per track{coh}")


def spectral_amplitudes(z, bins) -> np.ndarray:
    """Amplitudes of the harmonics ``bins`` of one period of a sampled signal ``z`` (its DFT, ``2 |X_k| / N``)."""
    z = np.asarray(z, dtype=float)
    return 2.0 * np.abs(np.fft.rfft(z)[np.asarray(bins)]) / len(z)


def _fft_length(n: int) -> int:
    """The smallest even 2^a 3^b 5^c >= n (a fast FFT length).

    >>> _fft_length(1000), _fft_length(1001), _fft_length(7)
    (1000, 1024, 8)
    """
    n = max(2, int(n))
    best = None
    p5 = 1
    while p5 < 2 * n:
        p35 = p5
        while p35 < 2 * n:
            m = 2 * p35  # even
            while m < n:
                m *= 2
            if best is None or m < best:
                best = m
            p35 *= 3
        p5 *= 5
    return best


def road_spectrum(road: str, *, speed: float, h: float, n_samples: int, seed: int, wheelbase: float = 3.1,
                  paper: PaperRoad | None = None, band=ISO8608_BAND, f_max_Hz: float | None = None,
                  coherence=None) -> RoadSpectrum:
    """The harmonics of road ``road`` (``"A"``..``"H"`` or ``"paper"``) at ``speed`` [m/s], sampled every ``h`` [s].

    ``seed`` fixes the phases (same seed, same road, bit for bit). ``f_max_Hz`` caps the temporal band
    (default: an eighth of the sampling rate ``1/h``, so that every harmonic has >= 8 samples per period).
    ``coherence`` (a :class:`Coherence`, or None: independent tracks, the default) correlates the right track
    with the left.
    """
    if road not in ROAD_CLASSES:
        raise ConfigError(f"--road {road!r}: unknown road class; allowed: {', '.join(ROAD_CLASSES)}")
    if not (math.isfinite(speed) and speed > 0):
        raise ConfigError(f"--speed {speed!r} m/s: allowed: finite > 0")
    if not (math.isfinite(h) and h > 0):
        raise ConfigError(f"road sample step {h!r} s: allowed: finite > 0")
    if int(n_samples) != n_samples or n_samples < 2:
        raise ConfigError(f"road samples {n_samples!r}: allowed: a whole number >= 2")
    if not (math.isfinite(wheelbase) and wheelbase > 0):
        raise ConfigError(f"vehicle.wheelbase_m = {wheelbase!r}: allowed: > 0")
    if isinstance(seed, bool) or int(seed) != seed or seed < 0:
        raise ConfigError(f"--seed {seed!r}: allowed: a whole number >= 0")
    f_cap = 1.0 / (8.0 * h) if f_max_Hz is None else float(f_max_Hz)
    delay = wheelbase / speed
    rng = np.random.default_rng(int(seed))
    if road == "paper":
        p = paper or PaperRoad()
        f_hi = min(p.f_max_Hz, f_cap)
        if f_hi <= p.f_min_Hz:
            raise ConfigError(f"road 'paper': band {p.f_min_Hz}-{p.f_max_Hz} Hz lies above the sampling cap {f_cap:.3g} Hz")
        f_want = np.linspace(p.f_min_Hz, f_hi, int(p.n_harmonics))
        spacing = (f_hi - p.f_min_Hz) / max(int(p.n_harmonics) - 1, 1)
        resolution = min(p.f_min_Hz, spacing if p.n_harmonics > 1 else p.f_min_Hz) / 8.0
        n_fft = _fft_length(max(n_samples, math.ceil(1.0 / (resolution * h))))
        bins = np.rint(f_want * n_fft * h).astype(np.int64)
        f = bins / (n_fft * h)
        amp = (p.A0 + p.B0 * f / speed) / speed  # eq. (21)
        if np.any(amp < 0):
            raise ConfigError(f"road.paper: A0 + B0 f_p < 0 at {f[np.argmax(amp < 0)]:.3g} Hz (A0 = {p.A0}, B0 = {p.B0}); "
                              "allowed: amplitudes >= 0 over the band")
    else:
        n_fft = _fft_length(n_samples)
        dn = 1.0 / (speed * n_fft * h)
        k_lo = max(1, math.ceil(band[0] / dn))
        k_hi = min(n_fft // 2 - 1, math.floor(min(band[1], f_cap / speed) / dn))
        if k_hi < k_lo:
            raise ConfigError(f"road {road!r} at {speed:g} m/s: the drive of {n_samples * h:g} s holds no harmonic of "
                              f"the band {band[0]}-{band[1]} cycle/m; allowed: a longer drive or a finer step")
        bins = np.arange(k_lo, k_hi + 1, dtype=np.int64)
        n = bins * dn
        amp = np.sqrt(2.0 * ISO8608_GD_N0[road] * (n / ISO8608_N0) ** -2.0 * dn)
    phases = 2.0 * np.pi * (rng.random((2, len(bins))) - 0.5)  # eq. (22), left and right independent
    amps = None
    if coherence is not None:
        gamma = coherence(bins / (n_fft * h) / speed)  # the coherence at each harmonic's spatial frequency
        phases, amps = _cohere(amp, phases, gamma)
    return RoadSpectrum(road, float(speed), float(h), int(n_samples), int(n_fft), bins, amp, phases, delay,
                        right_amplitudes=amps)


def _cohere(amp, phases, gamma):
    """The right track as ``gamma`` times the left plus ``sqrt(1 - gamma^2)`` times an independent track (both with
    the class's amplitudes and uniform phases): its expected PSD is the left's and its coherence with the left
    (``|S_LR|/S``, harmonic by harmonic in expectation) is ``gamma`` (docs/model.md §10)."""
    g = np.clip(np.asarray(gamma, float), 0.0, 1.0)
    c = g * np.exp(1j * phases[0]) + np.sqrt(1.0 - g * g) * np.exp(1j * phases[1])
    return np.vstack([phases[0], np.angle(c)]), amp * np.abs(c)


@dataclass(frozen=True)
class Coherence:
    """A left/right coherence function of the spatial frequency ``n`` [cycle/m] (docs/model.md §10).

    ``gamma(n) = (1 + (n B / a)^w)^(-p)`` with the track ``B``: a coherence of the kind measured on parallel
    wheel paths (Bogsjö, K., *Coherence of road roughness in left and right wheel-path*, Vehicle System Dynamics
    46 (2008); Johannesson, Podgórski & Rychlik 2014): the tracks coherent at long wavelengths (little roll
    excitation), independent at short ones. The form and its defaults are [A] (not fitted here): a = 0.1
    (cycles per track width), w = 2, p = 0.5, so the coherence is 1/sqrt(2) at n = a/B (0.065 cycle/m,
    15 m wavelength, on a 1.55 m track)."""

    track_m: float
    a: float = 0.1
    w: float = 2.0
    p: float = 0.5

    def __post_init__(self):
        for name in ("track_m", "a", "w", "p"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0):
                raise ConfigError(f"road.coherence.{name} = {v!r}: allowed: a finite number > 0")

    def __call__(self, n):
        return (1.0 + (np.asarray(n, float) * self.track_m / self.a) ** self.w) ** (-self.p)


class RoadStream:
    """The road at the wheels delivered window by window in constant memory (docs/model.md §10).

    A drive of at most ``block`` samples is one harmonic sum over the whole drive (:func:`road_spectrum`, exact,
    as synthesised at once). A longer one is a sequence of independent blocks of ``block`` samples (their own
    seeds from ``seed``), overlapped by half and cross-faded with ``sin`` / ``cos`` windows (``w_1^2 + w_2^2 = 1``:
    the variance stays that of the class, the PSD is the class's convolved with the window's spectrum, of width
    ``1 / (block h)``); the rear wheels read the same cross-faded road ``L/v`` later, exactly (each block's
    rear track is its front delayed by the phase shift, with the window delayed too). Only the blocks the window
    asked for overlaps are held (two for windows shorter than half a block), whatever the drive's duration. :meth:`window` is the same whether it is asked in one piece or
    in many (to round-off: the same arithmetic per sample).
    """

    def __init__(self, road, *, speed, h, n_samples, seed, block, **kw):
        if int(block) != block or block < 16:
            raise ConfigError(f"road.block_s: {block!r} samples; allowed: >= 16")
        self.road, self.speed, self.h, self.n = road, float(speed), float(h), int(n_samples)
        self.seed, self.kw = int(seed), kw
        self.delay = float(kw.get("wheelbase", 3.1)) / self.speed
        self.single = self.n <= int(block)
        self._cache = {}
        if self.single:
            self.spec = road_spectrum(road, speed=speed, h=h, n_samples=self.n, seed=self.seed, **kw)
            self.block = self.n
        else:
            B = int(block) + (int(block) % 2)
            self.block, self.hop = B, B // 2
            self.lag = int(math.ceil(self.delay / self.h)) + 1
            self.spec = self._spectrum(0)

    @property
    def blocks(self) -> int:
        return 1 if self.single else int(math.ceil(self.n / self.hop)) + 1

    def _spectrum(self, b: int) -> RoadSpectrum:
        sub = int(np.random.SeedSequence([self.seed, b + 1]).generate_state(1)[0])
        return road_spectrum(self.road, speed=self.speed, h=self.h, n_samples=self.block + self.lag, seed=sub,
                             **self.kw)

    def _block(self, b: int) -> np.ndarray:
        """Block ``b`` (from -1) windowed: (4, block + lag) samples from its start ``b hop`` (front: the first
        ``block``; rear: shifted by the delay, windowed with the delayed window)."""
        if b not in self._cache:
            z = self._spectrum(b).synthesize()
            tau = np.arange(z.shape[1]) * self.h
            Bt = self.block * self.h
            front = np.where(tau < Bt, np.sin(np.pi * tau / Bt), 0.0)
            tr = tau - self.delay
            rear = np.where((tr >= 0) & (tr < Bt), np.sin(np.pi * np.clip(tr, 0.0, Bt) / Bt), 0.0)
            z[:2] *= front
            z[2:] *= rear
            self._cache[b] = z
        return self._cache[b]

    def window(self, j0: int, j1: int) -> np.ndarray:
        """The elevations [m] at the wheels (fl, fr, rl, rr) at samples ``j0 .. j1 - 1``, shape (4, j1 - j0)."""
        if not (0 <= j0 < j1 <= self.n):
            raise ConfigError(f"road window [{j0}, {j1}) outside the drive's {self.n} samples")
        if self.single:
            if "all" not in self._cache:
                self._cache["all"] = self.spec.synthesize()
            return self._cache["all"][:, j0:j1]
        out = np.zeros((4, j1 - j0))
        width = self.block + self.lag
        b_lo = (j0 - width) // self.hop
        b_hi = (j1 - 1) // self.hop
        for b in range(max(b_lo, -1), b_hi + 1):
            s = b * self.hop
            a, e = max(j0, s), min(j1, s + width)
            if a < e:
                out[:, a - j0:e - j0] += self._block(b)[:, a - s:e - s]
        for b in [k for k in self._cache if k * self.hop + width <= j0]:
            del self._cache[b]  # a block the drive has passed (windows are asked in order)
        return out

    def synthesize(self) -> np.ndarray:
        """The whole drive at once (4, n): the unstreamed road, for tests and short drives."""
        z = self.window(0, self.n)
        if not self.single:
            self._cache.clear()
        return z
