"""Control allocation, actuator saturation and lag."""

import math

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from airshipsim.model.airship import load_airship
from airshipsim.model.allocation import (
    ALLOCATION_GAMMA,
    GROUPINGS,
    allocate,
    allocate_wrench,
    allocation_normal_equations,
    bounded_least_squares,
    bounded_normal_least_squares,
    grouped_bounds,
    grouping_matrix,
    make_allocation_work,
)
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
        lag_step(y, command, low, high, decay, np.array([1, 0]), np.full(2, np.inf))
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


@pytest.mark.parametrize("grouping", GROUPINGS)
def test_axis_reach_is_the_linear_programmes_optimum(P, rng, grouping):
    """The closed form ``sum |(B G)_ij| upper_j`` against scipy's linear programme over the same
    box, at random flight states."""
    from scipy.optimize import linprog

    from airshipsim.model.allocation import wrench_reach

    G = grouping_matrix(grouping)
    lower, upper = grouped_bounds(P, G)
    for _ in range(5):
        x = np.concatenate([rng.uniform(-2, 12, 1), rng.uniform(-1, 1, 2), rng.uniform(-0.2, 0.2, 3)])
        B = np.zeros((6, 10))
        effectiveness_matrix(P, x, 1.2, B)
        reach = wrench_reach(P, x, 1.2, grouping)
        for axis in range(6):
            best = linprog(-(B @ G)[axis], bounds=list(zip(lower, upper)), method="highs")
            assert reach[axis] == pytest.approx(-best.fun, rel=1e-9, abs=1e-9)


def test_the_allocation_never_delivers_beyond_the_reach(P, rng):
    """Whatever wrench is asked, each axis of the allocated wrench is within the reach."""
    from airshipsim.model.allocation import wrench_reach

    x = CRUISE
    reach = wrench_reach(P, x, 1.2)
    for _ in range(40):
        asked = rng.standard_normal(6) * np.array([300, 60, 300, 400, 600, 500])
        u, error = allocate_wrench(P, x, 1.2, asked)
        delivered = asked - error
        assert np.all(np.abs(delivered) <= reach * (1 + 1e-9) + 1e-9)


def test_actuator_mode_bounds_the_law_by_the_reach_with_the_attitude_priority(airship):
    """At hover no actuator gives Fy: the law's 100 N of Fy is bounded to 0, and the moment the
    mass matrix couples to it is taken off Mx, so the thrusters are not set against each other
    for a roll moment that goes with an acceleration the airship cannot get."""
    from airshipsim.sim.blocks import actuation
    from airshipsim.sim.blocks.actuation import allocated_command, priority_matrix
    from airshipsim.sim.blocks.signals import make_signals
    from airshipsim.sim.build import flight_context
    from airshipsim.sim.scenario import load_scenario

    P = airship.plant()
    scenario = load_scenario("positioning-actual", {"actuation.mode": "actuator", "simulation.dt": 0.01})
    act, work = actuation.make(scenario.actuation, flight_context(scenario, "bsmc"))
    bus = make_signals()
    X = np.zeros(13)
    X[8], X[9] = -50.0, 1.0
    bus.f_cmd[:] = [0.0, 100.0, 0.0, 42.0, 0.0, 0.0]
    allocated_command(act, P, X, 1, bus, work)
    priority = priority_matrix(P.M, True)
    assert work.bounded[1] == 0.0
    assert work.demand[3] == pytest.approx(42.0 - 100.0 * priority[0, 1], rel=1e-12)
    assert abs(priority[0, 1]) > 0.1  # the coupling through the CG offset is real
    np.testing.assert_allclose(work.bounded, np.clip(work.demand, work.reach_low, work.reach_high))


def test_envelope_alone_contains_the_allocations_reach_and_fy_grows_with_airspeed_squared(airship):
    """The thrust disc holds the allocation's inscribed square: its reach lies between the
    square's and sqrt(2) times it on the thrusters' axes; Fy is the rudders' alone, 0 at hover and
    growing as V^2; an axis's range with the others held at trim lies within its reach alone."""
    from airshipsim.analysis.envelope import AXES, wrench_envelope

    rows = wrench_envelope([0.0, 3.0, 6.0], airship)
    by = {(r["airspeed_m_s"], r["axis"]): r for r in rows}
    for r in rows:
        assert r["allocation"] <= r["alone"] * (1 + 1e-12)
        assert r["alone"] <= math.sqrt(2) * r["allocation"] * (1 + 1e-12)
        if r["low_at_trim"] == r["low_at_trim"]:
            assert -r["alone"] * (1 + 1e-9) <= r["low_at_trim"] <= r["high_at_trim"] <= r["alone"] * (1 + 1e-9)
    assert by[(0.0, "Fy")]["alone"] == 0.0
    assert by[(6.0, "Fy")]["alone"] == pytest.approx(4.0 * by[(3.0, "Fy")]["alone"], rel=1e-12)
    assert by[(0.0, "Mx")]["alone"] > 10 * by[(0.0, "Mx")]["paper_limit"]
    assert {r["axis"] for r in rows} == set(AXES)


def test_wrench_mode_on_the_actuators_limits_clips_to_the_reach():
    """With ``actuation.limits = "actuators"`` the acting wrench (a lag of the clipped commands)
    stays within the largest reach met so far at the measured state, on every axis; Fy meets the
    rudders' reach where it is below the paper's 30 N."""
    import airshipsim
    from airshipsim.model.allocation import wrench_reach
    from airshipsim.model.dynamics import air_density

    ds = airshipsim.simulate("positioning-actual", controller="bsmc", seed=1, actuation__limits="actuators",
                             simulation__duration=40.0)
    assert ds.attrs["status"] == "completed" and ds.attrs["limits_flown"] == "actuators"
    P = load_airship().plant()
    X = np.column_stack([ds.u, ds.v, ds.w, ds.p, ds.q, ds.r, ds.N, ds.E, ds.D, np.zeros((ds.time.size, 4))])
    reach = np.array([wrench_reach(P, x_hat, air_density(P, state)) for x_hat, state in zip(ds.x_hat.values, X)])
    bound = np.maximum.accumulate(reach, axis=0)
    assert np.all(np.abs(ds.force.values) <= bound * (1 + 1e-9) + 1e-9)
    below_paper = bound[:, 1] < 30.0  # the rudders give less than the paper's Fy there, and the limit binds
    assert below_paper.any() and np.any(np.abs(ds.force.values[below_paper, 1]) > 0.95 * bound[below_paper, 1])


def test_the_tilt_servo_turns_no_faster_than_its_rate_limit(airship):
    """A tilt commanded through 180 deg turns at the servo's 120 deg/s (the lag alone would start
    at 360 deg/s), along the short arc, and reaches the command; thrust is not rate limited."""
    from airshipsim.model.inputs import ACTUATOR_MODE
    from airshipsim.sim.integrate import lag_step, max_steps, periodic_channels

    P, dt = airship.plant(), 0.01
    steps, periodic = max_steps(P, ACTUATOR_MODE, dt), periodic_channels(P, ACTUATOR_MODE)
    assert steps[6:] == pytest.approx(math.radians(120.0) * dt) and np.all(np.isinf(steps[:6]))
    y, command = np.zeros(10), np.zeros(10)
    y[6], command[6], command[2] = math.radians(-90.0), math.radians(90.0) - 1e-9, 40.0
    decay = np.full(10, math.exp(-dt / 0.5))
    tilts, thrusts = [], []
    for _ in range(500):
        lag_step(y, command, P.u_min, P.u_max, decay, periodic, steps)
        tilts.append(y[6])
        thrusts.append(y[2])
    rates = np.abs(np.diff(np.unwrap(tilts))) / dt
    assert rates.max() == pytest.approx(math.radians(120.0), rel=1e-9)
    assert math.degrees(tilts[-1]) == pytest.approx(90.0, abs=0.5)
    assert thrusts[0] == pytest.approx(40.0 * (1 - decay[2]))  # the lag alone


def test_a_tilt_rate_on_tilts_that_stop_short_of_the_full_circle_is_refused():
    """The rate limit acts on the full-circle tilts' shortest arc; on a bounded tilt range it would
    be silently ignored, so it is refused, naming the key, before anything flies."""
    import airshipsim
    from airshipsim.io.errors import InputError

    with pytest.raises(InputError, match="thrusters.tilt_rate"):
        airshipsim.simulate("positioning-actual", actuation__mode="actuator", simulation__duration=0.1,
                            airship_changes={"thrusters.tilt_min": -90.0, "thrusters.tilt_max": 90.0})
