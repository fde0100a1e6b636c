"""References: the 3-D mission's derivatives, its phases, the virtual circle of positioning."""

import math

import numpy as np
import pytest

from airshipsim.guidance.mission import MissionGeometry, mission_3d
from airshipsim.guidance.paths import straight_line
from airshipsim.guidance.positioning import circle_reference


@pytest.fixture(scope="module")
def mission():
    return mission_3d(0.01, wind_from_deg=30.0)


def test_mission_derivatives_match_finite_differences(mission):
    t = mission.t
    p_dot_fd = np.gradient(mission.eta[:, :3], t, axis=0)
    assert np.abs(p_dot_fd - mission.eta_dot[:, :3])[2:-2].max() < 1e-3
    p_ddot_fd = np.gradient(mission.eta_dot[:, :3], t, axis=0)
    jumps = np.abs(p_ddot_fd - mission.eta_ddot[:, :3]).max(axis=1) > 1e-2
    assert jumps.mean() < 1e-3  # only where a leg meets a turn (curvature steps)
    q_dot_fd = np.gradient(mission.eta[:, 3:], t, axis=0)
    assert np.abs(q_dot_fd - mission.eta_dot[:, 3:])[2:-2].max() < 1e-3  # a continuous attitude reference
    q_ddot_fd = np.gradient(mission.eta_dot[:, 3:], t, axis=0)
    assert np.abs(q_ddot_fd - mission.eta_ddot[:, 3:])[2:-2].max() < 1e-6  # of a peak near 1e-2 (1/s^2)


def test_mission_phases_take_off_oval_altitude_change_landing(mission):
    g = MissionGeometry()
    t, N, E, D = mission.t, mission.eta[:, 0], mission.eta[:, 1], mission.eta[:, 2]
    assert D[0] == 0.0 and D[np.searchsorted(t, 56.0)] == pytest.approx(-50.0)
    climb_rate = -mission.eta_dot[(t > 10) & (t < 45), 2]
    assert climb_rate == pytest.approx(np.full_like(climb_rate, g.climb_speed), abs=1e-9)
    cruise = (t > 80) & (t < 420)
    speed = np.hypot(*mission.eta_dot[cruise, :2].T)
    assert np.median(speed) == pytest.approx(5.0, abs=1e-6)
    changing = np.abs(mission.eta_dot[:, 2]) > 1e-3
    window = t[changing & cruise]
    assert 80.0 < window[0] < window[-1] < 200.0 and 80.0 < window.mean() < 160.0
    assert np.ptp(E[(t >= window[0]) & (t <= window[-1])]) < 1e-9  # East constant during the change
    assert D.min() == pytest.approx(-60.0)
    assert N[-1] == pytest.approx(0.0, abs=1e-6)
    landing = t > t[-1] - 2 * g.ramp_vertical
    ground = landing & (D >= 0.0)  # the landing meets the ground still descending, at the touchdown speed
    assert t[np.argmax(ground)] == pytest.approx(g.touchdown_time, abs=0.01)
    assert mission.eta_dot[np.argmax(ground), 2] == pytest.approx(g.touchdown_speed, abs=1e-6)  # m/s down
    assert D[-1] == pytest.approx(g.touchdown_speed * (g.duration - g.touchdown_time), abs=0.01)  # on below it
    psi = 2 * np.arctan2(mission.eta[:, 6], mission.eta[:, 3])
    assert math.degrees(psi[0]) == pytest.approx(30.0)  # into the wind at take-off
    assert math.degrees(psi[np.searchsorted(t, 100.0)]) == pytest.approx(0.0, abs=1e-6)  # along the northbound leg


def test_straight_line_is_constant_velocity_along_its_heading():
    ref = straight_line(0.01, 10.0, [0.0, 0.0, -50.0], [3.0, 4.0, 0.0])
    np.testing.assert_allclose(ref.eta[-1, :3], [30.0, 40.0, -50.0])
    assert 2 * math.atan2(ref.eta[0, 6], ref.eta[0, 3]) == pytest.approx(math.atan2(4.0, 3.0))
    assert not ref.eta_ddot.any()


def test_virtual_circle_reference():
    target = np.array([0.0, 0.0, -50.0])
    eta = np.array([-10.0, 0.0, -48.0, 1.0, 0.0, 0.0, 0.0])
    eta_d = np.empty(7)
    psi = circle_reference(target, 2.5, eta, 0.3, eta_d)
    np.testing.assert_allclose(eta_d[:3], [-2.5, 0.0, -50.0])  # nearest point of the circle
    assert psi == pytest.approx(0.0)  # nose towards the point of interest (North)
    inside = np.array([1.0, 1.0, -50.0, 1.0, 0.0, 0.0, 0.0])
    psi = circle_reference(target, 2.5, inside, 0.3, eta_d)
    np.testing.assert_allclose(eta_d[:2], inside[:2])  # no horizontal error inside the circle
    assert psi == pytest.approx(math.atan2(-1.0, -1.0))
    at_point = np.array([0.1, 0.0, -50.0, 1.0, 0.0, 0.0, 0.0])
    assert circle_reference(target, 2.5, at_point, 0.3, eta_d) == 0.3  # heading held at the point


def test_every_bundled_reference_turns_slower_than_1_rad_s_and_ends_facing_the_wind():
    """No heading jump anywhere: every bundled mission's reference rates stay under 1 rad/s, and
    the 3-D mission lands with the nose into the wind (its heading 2 pi from the start: the same
    attitude, a quaternion of opposite sign)."""
    from airshipsim.sim.blocks import reference
    from airshipsim.sim.build import flight_context
    from airshipsim.sim.scenario import bundled_scenarios, load_scenario

    for name in bundled_scenarios():
        scenario = load_scenario(name)
        m, _ = reference.make(scenario.mission, flight_context(scenario, "bsmc"))
        assert np.abs(m.eta_dot[:, 3:]).max() * 2 < 1.0, name  # |q_dot| = |psi_dot| / 2 for a level reference
    ref = mission_3d(0.01, wind_from_deg=30.0)
    q_start, q_end = ref.eta[0, 3:], ref.eta[-1, 3:]
    assert abs(abs(q_start @ q_end) - 1.0) < 1e-9 and q_start @ q_end < 0


def test_a_jumping_heading_reference_is_refused():
    from airshipsim.guidance.paths import assemble

    t = np.linspace(0.0, 1.0, 101)
    psi = np.where(t < 0.5, 0.0, 2 * math.pi)
    z = np.zeros((101, 3))
    with pytest.raises(ValueError, match="heading reference rate"):
        assemble(t, z, z, z, psi, np.gradient(psi, t), np.zeros(101))


def test_the_turn_radius_sets_the_curvature_of_the_oval():
    """On the turns the reference's lateral acceleration is v^2 / R (5 m/s ground speed)."""
    for radius in (100.0, 150.0):
        ref = mission_3d(0.05, 30.0, MissionGeometry(radius=radius))
        cruising = np.abs(np.hypot(ref.eta_dot[:, 0], ref.eta_dot[:, 1]) - 5.0) < 1e-6  # off the speed ramps
        lateral = np.hypot(ref.eta_ddot[cruising, 0], ref.eta_ddot[cruising, 1])
        assert lateral.max() == pytest.approx(25.0 / radius, rel=1e-6)


def test_the_heading_smoothing_is_scipys_gaussian_filter():
    """The FFT smoothing of the 3-D mission's heading is ``gaussian_filter1d`` with
    ``mode="nearest"`` to round-off, ends included (a step, a ramp and a random walk)."""
    from scipy.ndimage import gaussian_filter1d

    from airshipsim.guidance.mission import gaussian_smooth

    t = np.linspace(0.0, 1.0, 20001)
    walk = np.cumsum(np.random.default_rng(3).standard_normal(t.size)) * 0.01
    for x in (np.where(t < 0.3, 0.0, 2.0), 5.0 * t - 1.0, walk):
        for sigma in (3.0, 400.0):
            expected = gaussian_filter1d(x, sigma, mode="nearest")
            np.testing.assert_allclose(gaussian_smooth(x, sigma), expected, rtol=0, atol=1e-13 * np.abs(x).max())


def test_the_compiled_gradient_is_numpys_bit_for_bit():
    """:func:`airshipsim.guidance.paths.gradient` gives ``np.gradient(f, t)``'s values exactly,
    on even steps (NumPy's uniform formula) and on uneven ones (its three-point formula)."""
    from airshipsim.guidance.paths import gradient

    rng = np.random.default_rng(7)
    f = np.cumsum(rng.standard_normal(1001))
    even = np.arange(1001) * 0.25
    for t in (even, np.cumsum(rng.uniform(0.1, 1.0, 1001)), even + rng.uniform(0, 1e-3, 1001)):
        out = np.empty_like(f)
        gradient(f, t, out)
        assert np.array_equal(out, np.gradient(f, t))


def test_the_path_heading_is_the_unwrapped_direction_of_the_path():
    """The 3-D mission's path heading is continuous (``np.unwrap`` leaves it as it is, value for
    value) and points along the path's horizontal velocity wherever the airship moves; it moves
    horizontally only in the cruise, at the mission's altitude or above."""
    from airshipsim.guidance.mission import _mission_path

    g = MissionGeometry()
    t, p, p_dot, p_ddot, psi_path, v_h, in_cruise = _mission_path(0.02, g, g.duration)
    assert np.array_equal(np.unwrap(psi_path), psi_path)
    assert psi_path[-1] - psi_path[0] == pytest.approx(2 * math.pi)  # once around the oval
    moving = v_h > 1e-3
    along = np.arctan2(p_dot[moving, 1], p_dot[moving, 0])
    np.testing.assert_allclose(np.angle(np.exp(1j * (along - psi_path[moving]))), 0.0, atol=1e-9)
    assert in_cruise[moving].all() and not in_cruise[0] and not in_cruise[-1]
    assert p[in_cruise, 2].max() == pytest.approx(-g.altitude)
