"""The 7-DOF car: its equations conserve energy without damping (the derivation), the damper forces' work is the
energy they take out, RK4 converges at its order, the degradation and the load act as the paper says."""

import math

import numpy as np
import pytest

from fvthermal.errors import ConfigError
from fvthermal.road.profile import PaperRoad, road_spectrum
from fvthermal.road.vehicle import CornerForce, VehicleSim, degradation_factor, load_vehicle

STILL = np.zeros((4, 2 * 2000 + 1))


def _car(**vehicle):
    tree = {"tyre": {"lift_off": False, "linear_below_m": -1.0, "linear_above_m": 1.0}}
    if vehicle:
        tree["vehicle"] = vehicle
    return load_vehicle(tree=tree)


def _energy(car, y):
    """Mechanical energy [J] of the car about static equilibrium (road at rest at z0 = 0)."""
    Ix, Iy, Iz = car.inertia
    z, ph, th = y[0], y[1], y[2]
    cor = car.corner_array()
    E = 0.5 * car.sprung_mass * y[7] ** 2 + 0.5 * (Ix * y[8] ** 2 + (Iy * math.cos(ph) ** 2 + Iz * math.sin(ph) ** 2) * y[9] ** 2)
    c1, c2, c3 = car.tyre_coefficients
    for i in range(4):
        D = z + cor[0, i] * math.sin(th) + cor[1, i] * math.sin(ph) * math.cos(th)
        d = D - y[3 + i]
        e = y[3 + i]
        E += 0.5 * cor[2, i] * y[10 + i] ** 2 + 0.5 * cor[3, i] * d**2 + 0.25 * cor[4, i] * d**4
        E += 0.5 * c1 * e**2 + c2 * e**3 / 3 - 0.25 * c3 * e**4
    return E


Y0 = np.array([0.02, 0.01, -0.008, 0.005, -0.004, 0.003, -0.006, 0.1, 0.2, -0.15, 0.3, -0.2, 0.25, -0.1])


def test_undamped_car_conserves_energy_with_roll_pitch_coupling():
    car = _car(inertia_z_kgm2=2900.0)  # I_z != I_y: the gyroscopic terms of the derivation act
    sim = VehicleSim(car, dt=2.5e-4, control="passive")
    sim.y[:] = Y0
    E0 = _energy(car, sim.y)
    road = np.zeros((4, 2 * 8000 + 1))
    w = sim.advance(road, [CornerForce.linear(0.0)] * 4)
    assert np.all(w.force == 0.0)
    assert abs(_energy(car, sim.y) - E0) < 1e-9 * E0
    assert np.ptp(w.deflection) > 0.01  # it moved


def test_damper_work_is_the_energy_they_take_out():
    car = _car()
    sim = VehicleSim(car, dt=2.5e-4, control="skyhook")
    sim.y[:] = Y0
    E0 = _energy(car, sim.y)
    w = sim.advance(np.zeros((4, 2 * 8000 + 1)), [CornerForce.linear(2500.0)] * 4)
    work = float(w.work.sum())
    assert work > 0.5 * E0
    assert E0 - _energy(car, sim.y) == pytest.approx(work, rel=1e-9)
    assert 0.05 < w.on_fraction.min() and w.on_fraction.max() < 0.99  # the on-off law switched


def test_at_rest_on_a_flat_road_the_car_stays_at_rest():
    sim = VehicleSim(load_vehicle(), dt=1e-3)
    w = sim.advance(STILL, [CornerForce.linear(3000.0)] * 4)
    assert np.all(sim.y == 0.0) and np.all(w.deflection == 0.0) and np.all(w.work == 0.0)


def _road_at(spec, t):
    out = np.empty((4, len(t)))
    f = spec.frequencies
    for k in range(4):
        track, rear = k % 2, k // 2
        arg = 2 * np.pi * f[:, None] * (t[None, :] - (spec.delay if rear else 0.0)) + spec.phases[track][:, None]
        out[k] = np.sum(spec.amplitudes[:, None] * np.sin(arg), axis=0)
    return out


@pytest.mark.parametrize("law, min_order", [("linear", 3.6), ("table", 1.7)])
def test_rk4_converges_with_step_size(law, min_order):
    """Observed order of the car's state after 1 s of the same road at dt = 2, 1, 0.5 ms against 0.125 ms.

    RK4 is fourth order for a smooth force law; a piecewise-linear table (kinks in F(v)) costs it orders."""
    car = load_vehicle(tree={"tyre": {"linear_below_m": -1.0, "linear_above_m": 1.0, "law": "literal"}})  # the trajectory the table law's order was measured on
    spec = road_spectrum("paper", speed=20.0, h=1e-4, n_samples=20001, seed=2,
                         paper=PaperRoad(n_harmonics=40, f_min_Hz=0.5, f_max_Hz=25.0, A0=0.01))
    if law == "linear":
        forces = [CornerForce.linear(2500.0)] * 4
    else:  # the reference damper's digressive table (piecewise linear: kinks)
        v = np.array([0, 0.05, 0.13, 0.26, 0.39, 0.52, 1.0, 1.5])
        forces = [CornerForce(v, np.array([0, 300, 700, 1050, 1300, 1500, 2100, 2600.0]),
                              np.array([0, 150, 300, 420, 500, 570, 800, 1000.0]))] * 4
    states = {}
    for dt in (2e-3, 1e-3, 5e-4, 1.25e-4):
        n = int(round(1.0 / dt))
        sim = VehicleSim(car, dt=dt, control="passive")
        w = sim.advance(_road_at(spec, np.arange(2 * n + 1) * 0.5 * dt), forces)
        assert np.all(w.lift_off_steps == 0)
        states[dt] = sim.y.copy()
    ref = states[1.25e-4]
    err = [np.max(np.abs(states[dt] - ref) / (np.abs(ref).max())) for dt in (2e-3, 1e-3, 5e-4)]
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert orders.min() > min_order, (err, orders)
    assert err[-1] < 1e-5


def test_linear_damping_power_scales_exactly_with_k():
    """With the aged force applied to the new dampers' motion (the paper's Table 2: ratios = k), a linear damper's
    mean power is k times the new one's; with the aged force acting on the car (the default) it is not."""
    car = load_vehicle()
    n = 3000
    z = road_spectrum("C", speed=20.0, h=5e-4, n_samples=2 * n + 1, seed=4).synthesize()
    f = [CornerForce.linear(3000.0)] * 4

    def power(k, dyn):
        sim = VehicleSim(car, dt=1e-3, degradation=k, degradation_in_dynamics=dyn)
        return sim.advance(z, f).work / (n * 1e-3)

    k = degradation_factor(200000.0)
    assert k == pytest.approx(0.83, rel=1e-12)
    np.testing.assert_allclose(power(k, False) / power(1.0, False), k, rtol=1e-12)
    ratio = power(k, True) / power(1.0, True)
    assert np.all(np.abs(ratio - k) > 1e-3)


def test_load_factor_scales_sprung_mass_and_inertias():
    car = load_vehicle()
    part = car.loaded(0.75)
    assert part.sprung_mass == 0.75 * 1500.0
    assert part.inertia == (0.75 * 750.0, 0.75 * 2160.0, 0.75 * 2160.0)
    assert part.wheel_mass == car.wheel_mass
    W = car.static_wheel_loads()
    assert W.sum() == pytest.approx((1500.0 + 4 * 59.0) * 9.80665, rel=1e-12)
    assert W[0] * 2 * 3.1 == pytest.approx(1500.0 * 9.80665 * 1.7 + 2 * 59.0 * 9.80665 * 3.1)


@pytest.mark.parametrize("call, match", [
    (lambda: load_vehicle().loaded(0.0), r"--load 0.0: allowed: 0 < load <= 1.5"),
    (lambda: load_vehicle().loaded(1.6), r"--load 1.6"),
    (lambda: degradation_factor(1.2e6), r"--mileage 1200000.0 km makes .* k = .* <= 0; allowed: 0 <= mileage < 1.17647e\+06"),
    (lambda: degradation_factor(-1.0), r"--mileage -1.0 km"),
    (lambda: VehicleSim(load_vehicle(), control="active"), r"damping.control = 'active'"),
    (lambda: VehicleSim(load_vehicle(), dt=1e-3, control_period=1.5e-3), r"control_period_s"),
    (lambda: load_vehicle(tree={"vehicle": {"wheelbase_m": 3.0}}), r"wheelbase_m = 3.0: must equal"),
    (lambda: load_vehicle(tree={"vehicle": {"sprung_mass_kg": -5.0}}), r"vehicle.sprung_mass_kg = -5.0"),
    (lambda: load_vehicle(tree={"spring": {"front_k2": 1.0}}), r"\[spring\] unknown key"),
])
def test_bad_vehicle_inputs_are_refused(call, match):
    with pytest.raises(ConfigError, match=match):
        call()
