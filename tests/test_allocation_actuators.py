"""Control allocation, actuator saturation and lag."""

import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from airshipsim.model.allocation import (CONFIGURATIONS, allocate_wrench, bounded_least_squares, grouping_matrix,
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


def _allocate(P, f, configuration="independent", x=CRUISE):
    return allocate_wrench(P, x, 1.2, f, configuration)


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


def test_differential_thrust_configurations_add_authority(P):
    B = np.zeros((6, 10))
    effectiveness_matrix(P, np.zeros(6), 1.2, B)  # hover: tail surfaces have no effect
    ranks = [np.linalg.matrix_rank(B @ grouping_matrix(c)) for c in CONFIGURATIONS]
    # hover, no air on the tail: collective gives Fx and Fz (its My is tied to Fx), front/rear adds
    # My, right/left adds Mx and Mz instead, independent gives all but Fy
    assert ranks == [2, 3, 4, 5]
    with pytest.raises(ValueError, match="unknown thrust configuration"):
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
