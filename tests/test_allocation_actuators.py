"""Control allocation, actuator saturation and lag."""

import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from airshipsim.model.airship import load_airship
from airshipsim.model.allocation import (ALLOCATION_GAMMA, GROUPINGS, allocate, allocate_wrench,
                                         allocation_normal_equations, bounded_least_squares,
                                         bounded_normal_least_squares, grouped_bounds, grouping_matrix,
                                         make_allocation_work)
from airshipsim.model.propulsion import actuator_wrench, effectiveness_matrix
from airshipsim.sim.open_loop import fly, initial_state

CRUISE = np.array([5.0, 0.0, 0.2, 0.0, 0.0, 0.0])


def test_active_set_matches_scipy_bounded_least_squares(rng):
    for _ in range(50):
        A = rng.standard_normal((12, 6))
        b = rng.standard_normal(12) * 3
        lower, upper = -rng.uniform(0.1, 1, 6), rng.uniform(0.1, 1, 6)
        x = np.zeros(6)
        bounded_least_squares(A, b, lower, upper, x, make_allocation_work())
        ref = lsq_linear(A, b, bounds=(lower, upper), method="bvls", tol=1e-14).x
        np.testing.assert_allclose(x, ref, atol=1e-9)


def test_the_allocations_normal_equations_are_the_stacked_problems_bit_for_bit(rng):
    """The allocation forms ``A'A + gamma diag(1/upper^2)`` and ``A'rhs`` from the six wrench rows
    alone, each symmetric pair once: the very sums of the stacked least-squares matrix (wrench
    rows over the penalty's diagonal rows), which the general solver forms, and the same solution."""
    for n in (2, 6, 10):
        A, rhs = rng.standard_normal((6, n)), rng.standard_normal(6) * 10
        A[:, 0] = 0.0  # a tail surface without airspeed: its column is zero
        gamma, upper = 1e-6, rng.uniform(0.2, 30.0, n)
        stacked = np.vstack([A, np.diag(np.sqrt(gamma) / upper)])
        general, own = make_allocation_work(), make_allocation_work()
        x = np.zeros(n)
        bounded_least_squares(stacked, np.concatenate([rhs, np.zeros(n)]), -upper, upper, x, general)
        H, c = allocation_normal_equations(A, rhs, gamma, upper, own)
        np.testing.assert_array_equal(H[:n, :n], general.H[:n, :n])
        np.testing.assert_array_equal(c[:n], general.c[:n])
        y = np.zeros(n)
        bounded_normal_least_squares(H, c, n, -upper, upper, y, own)
        np.testing.assert_array_equal(y, x)


@pytest.mark.parametrize("grouping", ["independent", "collective"])
def test_a_warm_started_allocation_is_the_cold_one_bit_for_bit(P, rng, grouping):
    """Each step's allocation starts from the last one's solution and active set: along a random
    walk of the asked wrench into and out of saturation, every allocation equals the one started
    afresh (all inputs free at 0), bit for bit."""
    G = grouping_matrix(grouping)
    lower, upper = grouped_bounds(P, G)
    warm, f, saturated = make_allocation_work(), np.array([10.0, 0.0, -5.0, 0.0, 2.0, 0.0]), 0
    for _ in range(400):
        f = f + rng.standard_normal(6) * np.array([8.0, 4.0, 8.0, 2.0, 8.0, 4.0])
        results = []
        for AW in (warm, make_allocation_work()):
            u, error = np.zeros(10), np.zeros(6)
            allocate(P, CRUISE, 1.2, f, G, np.ones(6), ALLOCATION_GAMMA, lower, upper, np.zeros((6, 10)), u, error, AW)
            results.append((u, error))
        np.testing.assert_array_equal(results[0][0], results[1][0])
        np.testing.assert_array_equal(results[0][1], results[1][1])
        saturated += np.any(warm.state[: G.shape[1]] != 0)
    assert 50 < saturated < 350  # the walk spends time both saturated and free


def _allocate(P, f, grouping="independent", x=CRUISE):
    return allocate_wrench(P, x, 1.2, f, grouping)


def _wrench(P, u, x=CRUISE):
    out = np.empty(6)
    actuator_wrench(P, x, 1.2, u, np.zeros((6, 10)), np.zeros(10), out)
    return out


def test_round_trip_is_exact_where_feasible(P):
    f = np.array([20.0, 3.0, -10.0, 1.0, 5.0, -4.0])
    u, error = _allocate(P, f)
    assert np.abs(error).max() < 1e-6
    np.testing.assert_allclose(_wrench(P, u), f, atol=1e-6)
    assert np.all(u >= P.u_min - 1e-12) and np.all(u <= P.u_max + 1e-12)


def test_infeasible_request_reports_the_residual_and_respects_the_limits(P):
    f = np.array([400.0, 0.0, 0.0, 0.0, 0.0, 30.0])  # beyond the total thrust
    u, error = _allocate(P, f)
    np.testing.assert_allclose(error, f - _wrench(P, u), atol=1e-9)
    assert error[0] > 100.0
    assert np.all(u[2:6] <= P.u_max[2] + 1e-9)
    hover = np.zeros(6)
    _, error_collective = _allocate(P, np.array([0.0, 0.0, 0.0, 0.0, 0.0, 20.0]), "collective", hover)
    assert error_collective[5] == pytest.approx(20.0)  # thrusters alike cannot yaw, the rudder has no air
    _, error_cruise = _allocate(P, np.array([0.0, 0.0, 0.0, 0.0, 0.0, 20.0]), "collective")
    assert abs(error_cruise[5]) < 2.0 < abs(error_cruise[1])  # at 5 m/s the rudder yaws, with side force


def test_differential_thrust_groupings_add_authority(P):
    B = np.zeros((6, 10))
    effectiveness_matrix(P, np.zeros(6), 1.2, B)  # hover: tail surfaces have no effect
    ranks = [np.linalg.matrix_rank(B @ grouping_matrix(c)) for c in GROUPINGS]
    # hover, no air on the tail: collective gives Fx and Fz (its My is tied to Fx), front/rear adds
    # My, right/left adds Mx and Mz instead, independent gives all but Fy
    assert ranks == [2, 3, 4, 5]
    with pytest.raises(ValueError, match="unknown thrust grouping"):
        grouping_matrix("diagonal")


def test_tilt_and_thrust_of_a_thruster_point_its_force():
    from airshipsim.model.propulsion import actuator_inputs, virtual_inputs

    u = np.array([0.1, -0.2, 5.0, 6.0, 7.0, 8.0, 0.0, math.pi / 2, -math.pi / 4, 3.0])
    nu = np.empty(10)
    virtual_inputs(u, nu)
    assert nu[4:6] == pytest.approx([0.0, -6.0], abs=1e-12)  # tilted 90 deg: pushes up (-z)
    back = np.empty(10)
    actuator_inputs(nu, back)
    np.testing.assert_allclose(back, u, atol=1e-12)


def test_lag_reaches_63_percent_after_one_time_constant(airship):
    n = 100  # 1 s at 0.01 s
    command = np.zeros((n, 6))
    command[:, 0] = 100.0
    flight = fly(initial_state(), command, airship=airship, initial_input=np.zeros(6))
    tau_steps = int(round(airship.plant().wrench_tau[0] / 0.01))
    assert flight.applied[tau_steps - 1, 0] == pytest.approx(100.0 * (1 - math.exp(-1.0)), rel=1e-12)


def test_saturation_is_never_exceeded(airship, rng):
    P = airship.plant()
    commands = rng.normal(scale=3 * P.wrench_max, size=(500, 6))
    flight = fly(initial_state(), commands, airship=airship)
    assert np.all(np.abs(flight.applied) <= P.wrench_max + 1e-12)
    u_commands = rng.uniform(-50, 50, size=(300, 10))
    flight = fly(initial_state(), u_commands, mode="actuator", airship=airship)
    assert np.all(flight.applied >= P.u_min - 1e-12) and np.all(flight.applied <= P.u_max + 1e-12)


def test_tilt_lag_turns_along_the_short_arc_across_180_deg():
    """A tilt at 170 deg commanded to -170 deg (the same direction 20 deg away) turns through
    180 deg, not back through every direction; a non-periodic channel is clipped as before."""
    from airshipsim.sim.integrate import lag_step

    y = np.array([math.radians(170.0), 0.0])
    command = np.array([math.radians(-170.0), 5.0])
    low, high = np.array([-math.pi, -1.0]), np.array([math.pi, 1.0])
    decay = np.full(2, math.exp(-0.01 / 0.5))
    path = []
    for _ in range(500):
        lag_step(y, command, low, high, decay, np.array([1, 0]))
        path.append(y.copy())
    tilt = np.degrees(np.array(path)[:, 0])
    assert np.all(np.abs(tilt) >= 169.999)  # never through 0 deg
    assert tilt[-1] == pytest.approx(-170.0, abs=0.01)
    assert path[-1][1] == pytest.approx(1.0, abs=1e-3)  # clipped to its range


def test_idle_thrusters_hold_their_tilt():
    """Hysteresis: a thruster commanded below the hold thrust keeps the tilt it has."""
    from airshipsim.sim.blocks.actuation import hold_idle_tilts

    P = load_airship().params
    u_cmd = np.array([0, 0, 0.1, 20.0, 0.0, 5.0, 2.5, 0.3, -1.0, 1.0])
    lagged = np.array([0, 0, 0.2, 20.0, 0.1, 5.0, 0.4, 0.2, 1.5, 0.9])
    hold_idle_tilts(P, u_cmd, lagged)
    np.testing.assert_array_equal(u_cmd[6:], [0.4, 0.3, 1.5, 1.0])


@pytest.mark.parametrize("seed", [1, 2])
def test_actuator_mode_tracks_within_20_percent_of_wrench_mode(seed):
    """With the tilts lagged along the short arc, flying the actuators (allocation, tilt and
    thrust lags) costs at most 20 % more mean distance to the target than flying the wrench."""
    import airshipsim

    distance = {}
    for mode in ("wrench", "actuator"):
        ds = airshipsim.simulate("positioning-actual", controller="bsmc", seed=seed, actuation__mode=mode)
        assert ds.attrs["status"] == "completed"
        distance[mode] = float(np.mean(np.hypot(ds.N.values, ds.E.values)))
    assert distance["actuator"] < 1.2 * distance["wrench"]
