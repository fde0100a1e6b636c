"""RK4 against solve_ivp, quaternion norm, divergence handling, determinism."""

import numpy as np

from airshipsim.model.inputs import ACTUATOR_MODE, WRENCH_MODE
from airshipsim.sim.integrate import reference_solution
from airshipsim.sim.open_loop import fly, initial_state
from airshipsim.wind import DrydenTurbulence, wind_vector

FORCES = np.array([25.0, 4.0, -12.0, 1.5, 8.0, 6.0])


def test_rk4_agrees_with_solve_ivp_on_the_same_flight(airship):
    X0 = initial_state(phi=0.1, theta=-0.05, psi=0.3, ground_velocity_ned=(3.0, 1.0, 0.0),
                       wind_ned=wind_vector(2.0, 30.0))
    wind = wind_vector(2.0, 30.0)
    n = 3000
    flight = fly(X0, np.tile(FORCES, (n, 1)), airship=airship, wind_ned=wind, lag=False, saturate=False)
    ref = reference_solution(airship.plant(), X0, FORCES, WRENCH_MODE, wind, 30.0, t_eval=flight.t[::100])
    assert ref.success
    assert np.abs(flight.X[::100].T - ref.y).max() < 1e-6
    assert np.abs(flight.X[-1, 6:9] - X0[6:9]).max() > 10.0  # it really flew


def test_rk4_agrees_with_solve_ivp_in_actuator_mode(airship):
    u = np.array([0.1, -0.05, 10.0, 12.0, 9.0, 11.0, 0.2, 0.3, 0.1, 0.2])
    X0 = initial_state(ground_velocity_ned=(4.0, 0.0, 0.0))
    flight = fly(X0, np.tile(u, (1000, 1)), mode="actuator", airship=airship, lag=False)
    ref = reference_solution(airship.plant(), X0, u, ACTUATOR_MODE, np.zeros(3), 10.0, t_eval=flight.t[::100])
    assert np.abs(flight.X[::100].T - ref.y).max() < 1e-7


def test_quaternion_norm_is_kept_over_a_long_flight(airship):
    n = 30000
    forces = np.zeros((n, 6))
    forces[:, 5] = 5.0 * np.sin(np.arange(n) * 0.002)
    forces[:, 3] = 2.0
    flight = fly(initial_state(), forces, airship=airship)
    assert flight.completed
    assert np.abs(np.linalg.norm(flight.X[:, 9:13], axis=1) - 1.0).max() < 1e-14


def test_divergence_stops_with_time_and_state_and_keeps_the_history(airship):
    forces = np.zeros((5000, 6))
    forces[:, 0] = 5e4
    flight = fly(initial_state(), forces, airship=airship, saturate=False, lag=False)
    assert not flight.completed
    assert "diverged at t =" in flight.message and "u_a=" in flight.message
    assert 1 < len(flight.t) < 5000
    assert np.all(np.isfinite(flight.X[:-1]))


def test_same_seed_gives_a_bit_identical_flight(airship):
    def run(seed):
        gusts = DrydenTurbulence.at_altitude(50.0, sigma=1.0).sample(2001, 0.01, np.random.default_rng(seed))
        wind = wind_vector(2.0, 90.0) + gusts
        return fly(initial_state(wind_ned=wind[0]), np.tile(FORCES * 0.2, (2000, 1)), airship=airship, wind_ned=wind).X

    assert np.array_equal(run(11), run(11))
    assert not np.array_equal(run(11), run(12))
