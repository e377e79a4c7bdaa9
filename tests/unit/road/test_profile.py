"""Road profiles: the harmonics generated are those prescribed (ISO 8608 and the paper's law), rear wheels lag
by L/v exactly, the seed fixes the road bit for bit, bad inputs are refused (docs/model.md §10, docs/data.md §7)."""

import numpy as np
import pytest

from fvthermal.errors import ConfigError
from fvthermal.road.profile import ISO8608_GD_N0, PaperRoad, road_spectrum, spectral_amplitudes


def _direct_sum(spec, t, track, delay=0.0):
    f = spec.frequencies
    return np.sum(spec.amplitudes[:, None] * np.sin(2 * np.pi * f[:, None] * (t[None, :] - delay)
                                                    + spec.phases[track][:, None]), axis=0)


@pytest.mark.parametrize("road", ["A", "C", "F"])
def test_iso_amplitudes_follow_the_class_psd(road):
    speed, h, n = 25.0, 0.002, 20000
    spec = road_spectrum(road, speed=speed, h=h, n_samples=n, seed=3)
    # the prescribed law, computed independently: A = sqrt(2 G_d(n) dn), G_d(n) = G_d(n0) (n/n0)^-2
    dn = 1.0 / (speed * spec.n_fft * h)
    nk = spec.frequencies / speed
    expected = np.sqrt(2.0 * ISO8608_GD_N0[road] * (0.1 / nk) ** 2 * dn)
    np.testing.assert_allclose(spec.amplitudes, expected, rtol=1e-12)
    assert nk.min() >= 0.011 - dn and nk.max() <= min(2.83, 1 / (8 * h) / speed) + dn
    # the synthesised signal holds exactly those harmonics (its DFT over one FFT period)
    full = road_spectrum(road, speed=speed, h=h, n_samples=spec.n_fft, seed=3).synthesize()
    for track in range(4):
        np.testing.assert_allclose(spectral_amplitudes(full[track], spec.bins), spec.amplitudes, rtol=1e-9, atol=1e-15)
    # and its variance is the PSD's integral over the band (Parseval): sum A^2/2
    assert np.var(full[0]) == pytest.approx(0.5 * np.sum(spec.amplitudes**2), rel=1e-9)


def test_iso_rms_grows_by_two_per_class():
    a = road_spectrum("B", speed=20.0, h=0.002, n_samples=30000, seed=1)
    b = road_spectrum("C", speed=20.0, h=0.002, n_samples=30000, seed=1)
    assert b.rms / a.rms == pytest.approx(2.0, rel=1e-12)  # G_d quadruples from class to class


def test_paper_amplitudes_follow_eq21_and_fall_as_one_over_speed():
    p = PaperRoad(n_harmonics=100, f_min_Hz=0.015, f_max_Hz=35.0, A0=0.02, B0=0.004)
    for v in (5.0, 30.0):
        spec = road_spectrum("paper", speed=v, h=0.0005, n_samples=4000, seed=7, paper=p)
        f = spec.frequencies
        assert len(f) == 100 and len(np.unique(spec.bins)) == 100
        np.testing.assert_allclose(spec.amplitudes, (0.02 + 0.004 * f / v) / v, rtol=1e-12)
        # the grid is the paper's band, each harmonic within 1/8 of the spacing of its target
        target = np.linspace(0.015, 35.0, 100)
        assert np.max(np.abs(f - target)) <= (35.0 - 0.015) / 99 / 8
        z = road_spectrum("paper", speed=v, h=0.0005, n_samples=spec.n_fft, seed=7, paper=p).synthesize()
        np.testing.assert_allclose(spectral_amplitudes(z[1], spec.bins), spec.amplitudes, rtol=1e-9, atol=1e-15)


def test_rear_wheels_lag_by_wheelbase_over_speed():
    spec = road_spectrum("paper", speed=12.0, h=0.001, n_samples=3000, seed=5, wheelbase=3.1)
    z = spec.synthesize()
    t = np.arange(3000) * 0.001
    for track in (0, 1):
        np.testing.assert_allclose(z[track], _direct_sum(spec, t, track), atol=1e-12)
        np.testing.assert_allclose(z[2 + track], _direct_sum(spec, t, track, delay=3.1 / 12.0), atol=1e-12)
    assert not np.allclose(z[0], z[1])  # left and right tracks are independent


def test_same_seed_same_road_bit_for_bit_other_seed_other_road():
    a = road_spectrum("D", speed=15.0, h=0.001, n_samples=5000, seed=11).synthesize()
    b = road_spectrum("D", speed=15.0, h=0.001, n_samples=5000, seed=11).synthesize()
    c = road_spectrum("D", speed=15.0, h=0.001, n_samples=5000, seed=12).synthesize()
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


@pytest.mark.parametrize("kw, match", [
    (dict(road="Z"), r"--road 'Z'.*allowed: A, B"),
    (dict(speed=-1.0), r"--speed -1.0 m/s.*> 0"),
    (dict(speed=0.0), r"--speed 0.0 m/s"),
    (dict(seed=-2), r"--seed -2"),
    (dict(seed=1.5), r"--seed 1.5"),
])
def test_bad_road_inputs_are_refused(kw, match):
    args = dict(road="C", speed=10.0, h=0.001, n_samples=1000, seed=0)
    args.update(kw)
    road = args.pop("road")
    with pytest.raises(ConfigError, match=match):
        road_spectrum(road, **args)


def test_bad_paper_road_data_refused():
    with pytest.raises(ConfigError, match="n_harmonics"):
        PaperRoad(n_harmonics=0)
    with pytest.raises(ConfigError, match="A0 \\+ B0 f_p < 0"):
        road_spectrum("paper", speed=5.0, h=0.001, n_samples=100, seed=0, paper=PaperRoad(A0=0.01, B0=-0.1))
