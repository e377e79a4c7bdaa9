"""The averaged solvers start from the period mean of the resolved state (fvthermal.periodic.initial_mean_offset).

A lumped body ``C dT/dt = -G (T - Tb) + Q0 (1 + sin w t)`` has the exact solution
``theta = Q0/G + (Q0/C)(a sin wt - w cos wt)/(a^2 + w^2) + c e^{-at}`` (``a = G/C``); its period mean centred on
``t`` is ``Q0/G + c e^{-at} sinh(aP/2)/(aP/2)``. The averaged network ``C dTbar/dt = -G Tbar + Q0`` reproduces it
only when it starts from ``Tbar(0) = T0 + (Q0/C) w/(a^2 + w^2)`` (to O(aP)): the offset of the near-identity
transformation. Started from ``T0`` it keeps an error of that size for the body's time constant.
"""

import numpy as np
import pytest

import fvthermal as fv
from fvthermal.periodic import initial_mean_offset, solve_periodic_averaged

C, G, TB, Q0, P = 1000.0, 1.0, 300.0, 100.0, 10.0
W = 2 * np.pi / P
A = G / C


def body(with_neighbour=False):
    net = fv.Network("body under a pulsing load")
    net.add(fv.Solid("body", C=C))
    net.add(fv.Boundary("amb", TB))
    net.add(fv.Conduction("body-amb", "body", "amb", G=G))
    net.add(fv.Source("q", "body", Q=lambda t, T: Q0 * (1.0 + np.sin(W * np.asarray(t)))))
    if with_neighbour:  # a volume without a fluctuating load of its own, far from the body's
        net.add(fv.Solid("far", C=50.0))
        net.add(fv.Conduction("far-amb", "far", "amb", G=2.0))
    return net.compile()


def exact_period_mean(t, T0=TB):
    c = (T0 - TB) - Q0 / G + (Q0 / C) * W / (A * A + W * W)  # theta(0) = theta_p(0) + c
    return TB + Q0 / G + c * np.exp(-A * t) * np.sinh(A * P / 2) / (A * P / 2)


def test_offset_of_a_slow_body_is_the_integral_of_its_load():
    s = body(with_neighbour=True)
    off = initial_mean_offset(s, P, 256, np.full(s.n, TB))
    want = (Q0 / C) * W / (A * A + W * W)
    assert off[s.index["body"]] == pytest.approx(want, rel=0.02)
    assert off[s.index["far"]] == 0.0  # no load of its own, and uniform temperatures carry no heat


def test_averaged_run_matches_the_resolved_period_means():
    s = body()
    t_eval = np.linspace(0.0, 3000.0, 31)
    ref = exact_period_mean(t_eval[1:])
    on = solve_periodic_averaged(s, P, (0.0, 3000.0), TB, t_eval, samples=256, max_dT=0.05, reaverage_dT=0.0, mean_start=True)
    off = solve_periodic_averaged(s, P, (0.0, 3000.0), TB, t_eval, samples=256, max_dT=0.05, reaverage_dT=0.0, mean_start=False)
    e_on = np.max(np.abs(on["body"][1:] - ref))
    e_off = np.max(np.abs(off["body"][1:] - ref))
    assert e_off > 0.1  # without: the offset (0.16 K) decays only with C/G = 1000 s
    assert e_on < 0.01 * e_off + 2e-3
    assert abs(on.ledger.residual) < 1e-9


def test_windowed_mean_start_on_a_periodic_signal_equals_the_periodic_one():
    from fvthermal.windowed import solve_windowed_averaged
    from tests.verification.test_windowed import P as PW, network

    s = network(True, C_fast=5.0)
    t_eval = np.linspace(0.0, 600.0, 31)
    per = solve_periodic_averaged(s, PW, (0.0, 600.0), 300.0, t_eval, samples=256, reaverage_dT=0.0, mean_start=True)
    win = solve_windowed_averaged(s, (0.0, 600.0), 300.0, t_eval, window_s=PW, samples_per_window=256, dt_max=60.0, max_dT=2.0,
                                  reaverage_dT=0.0, mean_start=True)
    plain = solve_periodic_averaged(s, PW, (0.0, 600.0), 300.0, t_eval, samples=256, reaverage_dT=0.0)
    assert np.max(np.abs(per.T[0] - plain.T[0])) > 1e-3  # the start moved
    assert np.max(np.abs(win.T - per.T)) < 1e-9
