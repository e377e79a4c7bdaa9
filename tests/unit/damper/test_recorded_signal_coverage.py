"""A recorded signal (issue 20): it must cover the test (or be repeated on request), its interpolant never
overshoots the samples, and its velocity is the derivative of the displacement it gives."""

import numpy as np
import pytest

from fvthermal.damper import build_model, load_config, run_model
from fvthermal.errors import ConfigError
from fvthermal.excitation import RecordedSignal


def _write(path, t, x):
    path.write_text("time_s,x_m\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(t, x)))


def test_a_recording_shorter_than_the_test_is_refused(tmp_path):
    t = np.linspace(0.0, 0.4, 41)
    _write(tmp_path / "short.csv", t, 0.02 * np.sin(2 * np.pi * 5 * t))
    (tmp_path / "c.toml").write_text('[test]\nduration_s = 6000.0\nsignal_csv = "short.csv"\n')
    model = build_model(load_config(tmp_path / "c.toml"))
    with pytest.raises(ConfigError, match=r"short\.csv.*covers 0 \.\. 0\.4 s.*runs 0 \.\. 6000 s.*signal_repeat = true"):
        run_model(model)
    with pytest.raises(ConfigError, match=r"covers 0 \.\. 0\.4 s.*runs 0 \.\. 1 s"):
        run_model(model, "implicit", duration=1.0)
    run_model(model, "implicit", duration=0.4, output_interval=0.1)  # exactly covered: runs


def test_a_repeated_recording_is_the_periodic_wave(tmp_path):
    """One period of a sine recorded and repeated dissipates what the configured wave does over many periods."""
    f, A = 2.0, 0.02
    t = np.linspace(0.0, 1.0 / f, 401)
    _write(tmp_path / "one.csv", t, A * np.sin(2 * np.pi * f * t))
    (tmp_path / "c.toml").write_text('[test]\nduration_s = 20.0\nsignal_csv = "one.csv"\nsignal_repeat = true\n')
    model = build_model(load_config(tmp_path / "c.toml"))
    ex = model.excitation
    tt = np.linspace(0.0, 20.0, 2001)
    np.testing.assert_allclose(ex.x(tt), A * np.sin(2 * np.pi * f * tt), atol=2e-6)
    np.testing.assert_allclose(ex.v(tt), A * 2 * np.pi * f * np.cos(2 * np.pi * f * tt), atol=2e-3)
    res = run_model(model, "implicit", dt=0.01, output_interval=5.0)
    assert abs(res.solution.ledger.residual) < 1e-6 and res.solution.ledger.input_J > 0
    # a recording that does not close its loop is not repeated (the jump would be a velocity impulse)
    _write(tmp_path / "open.csv", t, A * np.sin(2 * np.pi * f * t) + t * 0.01)
    (tmp_path / "d.toml").write_text('[test]\nduration_s = 20.0\nsignal_csv = "open.csv"\nsignal_repeat = true\n')
    with pytest.raises(ConfigError, match=r"open\.csv.*signal_repeat = true but the last sample .* does not return"):
        build_model(load_config(tmp_path / "d.toml"))


def test_no_overshoot_and_the_velocity_is_the_derivative_of_x():
    """Samples of +-5 m with a step: a cubic spline overshoots to [-5.2, 7.2] m; the monotone interpolant stays
    within the samples, and v integrates back to x (the same interpolant)."""
    t = np.arange(12.0)
    x = np.array([-5, -5, -5, 5, 5, 5, -5, -5, 5, -5, 5, 5], dtype=float)
    s = RecordedSignal(t, x)
    tt = np.linspace(0, 11, 110001)
    xs = s.x(tt)
    assert xs.min() >= -5.0 - 1e-12 and xs.max() <= 5.0 + 1e-12
    assert s.x_range() == (-5.0, 5.0)
    # between two equal samples the rod stands still
    assert np.all(s.v(np.linspace(0.0, 2.0, 50)) == 0.0)
    # v is dx/dt: the trapezoidal integral of v is x
    v = s.v(tt)
    xi = x[0] + np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(tt))])
    np.testing.assert_allclose(xi, xs, atol=1e-6)
    assert s.max_speed() == pytest.approx(np.abs(v).max(), rel=1e-6)
    # held beyond the recording: the position and a zero velocity, consistent
    assert float(s.x(20.0)) == 5.0 and float(s.v(20.0)) == 0.0 and float(s.v(-1.0)) == 0.0


def test_road_refuses_a_damper_whose_recorded_csv_has_nan(tmp_path, capsys):
    from fvthermal.cli import main

    (tmp_path / "nan.csv").write_text("time_s,x_m\n0,0\n0.1,nan\n0.2,0\n0.3,0\n")
    (tmp_path / "d.toml").write_text('[test]\nsignal_csv = "nan.csv"\n')
    assert main(["road", str(tmp_path / "d.toml"), "--duration", "1", "--quiet", "--out",
                 str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert "nan.csv" in err and "x_m = 'nan'" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "out").exists()
