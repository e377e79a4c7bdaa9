"""Recorded signals (time, displacement, optionally force) and the sampled motion a car hands to a damper."""

import numpy as np
import pytest

from fvthermal.errors import ConfigError
from fvthermal.excitation import RecordedSignal, SampledMotion, read_signal_csv


def _write(tmp_path, text, name="s.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_csv_with_force(tmp_path):
    p = _write(tmp_path, "# a drive\ntime_s,x_m,F_N\n0,0,0\n0.1,0.01,100\n0.2,0.02,150\n0.3,0.01,-80\n")
    t, x, F = read_signal_csv(p, with_force=True)
    assert list(F) == [0.0, 100.0, 150.0, -80.0]
    sig = RecordedSignal(t, x, force=F)
    assert sig.has_force and float(sig.force(0.15)) == pytest.approx(125.0)
    t2, x2 = read_signal_csv(p)
    assert np.array_equal(t2, t) and np.array_equal(x2, x)
    assert not RecordedSignal(t, x).has_force


@pytest.mark.parametrize("body, match", [
    ("time_s,x_m\n0,0\n0.1,0.01\n,0.02\n0.3,0.0\n", r"line 4: .*allowed: 2 numbers"),
    ("time_s,x_m\n0,0\n0.1,0.01\nnan,0.02\n0.3,0.0\n", r"line 4: time_s = 'nan'; allowed: a finite number"),
    ("time_s,x_m\n0,0\n0.2,0.01\n0.1,0.02\n0.3,0.0\n", r"line 4: time_s = 0.1 after 0.2; allowed: strictly increasing"),
    ("time_s,x_m\n0,0\n0.1,0.01\n0.1,0.02\n0.3,0.0\n", r"strictly increasing"),
    ("time_s,x_m,F_N\n0,0,1\n0.1,0.01\n0.2,0.02,1\n0.3,0.0,1\n", r"line 3: 2 cell\(s\)"),
    ("t,x\n0,0\n", r"header must be time_s,x_m or time_s,x_m,F_N"),
    ("time_s,x_m\n0,0\n0.1,0.01\n", r"2 sample\(s\); allowed: at least 4"),
    ("time_s,x_m\n0,0\n0.1,abc\n0.2,0\n0.3,0\n", r"line 3: .* not all numbers"),
])
def test_bad_csv_refused_with_the_line(tmp_path, body, match):
    with pytest.raises(ConfigError, match=match):
        read_signal_csv(_write(tmp_path, body), with_force=True)


def test_sampled_motion_steps_own_their_ends_and_midpoints():
    dt = 1e-3
    m = SampledMotion(2.0, dt, 3, x0=0.0)
    m.set_limits(-1, 1)
    m.fill(0, [0.0, 0.002, 0.001, 0.004], [5.0, -7.0, 9.0])
    ends = 2.0 + dt * np.arange(1, 4) * (1 + 1e-15)
    mids = 2.0 + dt * (np.arange(3) + 0.5)
    for t in (ends, mids):
        np.testing.assert_array_equal(m.force(t), [5.0, -7.0, 9.0])
        np.testing.assert_allclose(m.v(t), [2.0, -1.0, 3.0])
    assert float(m.x(2.0015)) == pytest.approx(0.0015)
    with pytest.raises(ConfigError, match=r"x reaches \[0, 2\] m .*allowed within \[-1, 1\] m"):
        m.fill(0, [0.0, 2.0], [1.0])
