"""The 3-D mission flies: the attitude keeps its priority over a saturated force, and the
least-crab heading keeps the nose on the path where the Fy limit allows (issue 7, item 10)."""

import math

import numpy as np
import pytest

import airshipsim
from airshipsim.metrics.run import distance_to_path
from airshipsim.sim.blocks import reference as ref
from airshipsim.sim.blocks.actuation import attitude_priority, priority_matrix
from airshipsim.sim.blocks.signals import make_signals
from airshipsim.sim.integrate import saturate


def _angular_acceleration_change(M, priority, f, low, high):
    """``M^-1 (f_applied - f)``: how the body's accelerations differ from the law's request."""
    command = f.copy()
    attitude_priority(priority, low, high, command)
    applied = np.empty(6)
    saturate(command, low, high, applied)
    return np.linalg.solve(M, applied - f)


def test_attitude_priority_delivers_the_commanded_angular_acceleration(P):
    """With the law's mass matrix, a wrench whose forces are clipped still gives the angular
    acceleration the law asked for; per-axis clipping changes it (the CG offset couples them)."""
    M, high = P.M, P.wrench_max
    f = np.array([20.0, 40.0, -40.0, 0.5, 3.0, -2.0])  # Fy and Fz beyond their limits
    change = _angular_acceleration_change(M, priority_matrix(M, True), f, -high, high)
    assert np.abs(change[3:]).max() < 1e-12  # the corrected moments stay within their limits here
    clipped = np.array([0.0, 30.0 - 40.0, -35.0 + 40.0])
    np.testing.assert_allclose(change[:3], np.linalg.solve(M[:3, :3], clipped), rtol=1e-12, atol=1e-15)
    per_axis = _angular_acceleration_change(M, priority_matrix(M, False), f, -high, high)
    assert np.abs(per_axis[3]) > 1e-2  # rad/s^2: the roll the lost side force leaves behind
    within = np.array([20.0, 10.0, -5.0, 0.5, 3.0, -2.0])
    command = within.copy()
    attitude_priority(priority_matrix(M, True), -high, high, command)
    assert np.array_equal(command, within)


def _rms_distance_and_saturation(ds, limits):
    distance = distance_to_path(ds)
    saturated = (np.abs(ds.force.values) >= 0.999 * limits).mean(axis=0)
    return math.sqrt(np.mean(distance**2)), saturated


def test_calm_mission_keeps_roll_authority_only_with_attitude_priority(P):
    """Without turbulence, the nose on the path needs more than the 30 N of Fy in the crosswind;
    per-axis clipping then leaves the roll moment that goes with the lost side force, and Mx
    (10 N m) saturates most of the flight; with the priority it hardly saturates."""
    runs = {sat: airshipsim.simulate("mission-3d", controller="bs", wind__turbulence__sigma=0.0,
                                     mission__heading="path", actuation__saturation=sat)
            for sat in ("per-axis", "attitude-priority")}
    rms = {k: _rms_distance_and_saturation(ds, P.wrench_max) for k, ds in runs.items()}
    assert rms["per-axis"][1][3] > 0.5 and rms["attitude-priority"][1][3] < 0.05
    assert rms["attitude-priority"][0] < 0.5 * rms["per-axis"][0]


def _crab_case(wind_east, gain, floor=0.0):
    """A northbound reference at 5 m/s, nose north, in a wind blowing toward the east."""
    empty = np.zeros((1, 7))
    reference = ref.ReferenceParams(ref.SAMPLED_PATH, np.zeros(3), 0.0, empty, empty, empty, ref.HEADING_LEAST_CRAB,
                                    0.0, 0.0, gain, floor)
    bus, RW = make_signals(), ref.ReferenceWork(np.zeros(3))
    bus.eta_d[3] = 1.0
    bus.eta_d_dot[0] = 5.0
    bus.eta_d_dot[5] = 0.01  # a yaw rate the path heading keeps and a set point drops
    RW.crab_wind[1] = wind_east
    ref.crab_heading(reference, bus, RW)
    return 2.0 * math.atan2(bus.eta_d[6], bus.eta_d[3]), bus.eta_d_dot[5]


def test_least_crab_keeps_the_path_heading_until_the_sideslip_limit():
    gain = 0.1 * 26.0  # beta_max = 0.1 rad at |v_a|^2 = 26 (m/s)^2
    psi, rate = _crab_case(-0.3, gain)  # sideslip 0.06 rad < beta_max: the path's heading and rate
    assert psi == 0.0 and rate == 0.01
    psi, rate = _crab_case(-1.0, gain)  # sideslip atan(1/5) = 0.197 rad > beta_max
    psi_a = math.atan2(1.0, 5.0)
    assert psi == pytest.approx(psi_a - 0.1, abs=1e-12) and rate == 0.0


def test_least_crab_on_the_actuators_keeps_a_constant_sideslip_band():
    """On the actuators the band is the floor alone: the same at 5 m/s as a gain would give at 26."""
    psi, _ = _crab_case(-1.0, 0.0, floor=0.1)
    assert psi == pytest.approx(math.atan2(1.0, 5.0) - 0.1, abs=1e-12)


@pytest.mark.parametrize("actuators", [False, True])
def test_sideslip_limit_takes_the_stated_share_of_fy(airship, actuators):
    """At the limit the linear side force ``2 (potential_area + fin_lift) qbar beta`` is the share
    of the Fy limit: the paper's 30 N, or the rudders' reach at that airspeed."""
    from airshipsim.model.allocation import wrench_reach

    share, P = 0.5, airship.params
    for speed in (3.0, 6.0):
        gain, floor = ref.sideslip_limits(airship, share, actuators)
        beta_max = gain / speed**2 + floor
        side_force = 2.0 * (P.potential_area + P.fin_lift) * 0.5 * airship.rho_ref * speed**2 * beta_max
        limit = wrench_reach(P, [speed, 0, 0, 0, 0, 0], airship.rho_ref)[1] if actuators else P.wrench_max[1]
        assert side_force == pytest.approx(share * limit, rel=1e-12)


def test_auto_heading_is_least_crab_on_the_papers_limits_and_crab_on_the_actuators():
    assert ref.resolved_heading("auto", False) == "least-crab"
    assert ref.resolved_heading("auto", True) == "crab"
    assert ref.resolved_heading("path", True) == "path"


@pytest.mark.slow
def test_mission_3d_tracks_within_20_m_in_every_seed(P):
    """The bundled 3-D mission (least-crab heading) over 10 turbulence seeds, each controller:
    the RMS distance to the path stays under 20 m (before the attitude priority about half of
    the seeds were above; benchmarks/bench_mission_seeds.py runs 40)."""
    for seed in range(1, 11):
        for controller in ("bs", "smc", "bsmc"):
            ds = airshipsim.simulate("mission-3d", controller=controller, seed=seed)
            assert ds.attrs["status"] == "touched down"
            rms, _ = _rms_distance_and_saturation(ds, P.wrench_max)
            assert rms < 20.0, (seed, controller, rms)
