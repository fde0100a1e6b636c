"""The step API and your own law: a control period at a time from Python (sim/stepper.py)."""

import math
import time

import numba
import numpy as np
import pytest

import airshipsim
from airshipsim.io.errors import InputError
from airshipsim.model.airship import load_airship
from airshipsim.sim.blocks.law import unified_law
from airshipsim.sim.scenario import load_scenario
from airshipsim.sim.stepper import COMPLETED, DIVERGED, Simulator


@numba.njit
def _paper_law(spec):
    unified_law(spec.law.params, spec.bus, spec.law.work)


def test_the_paper_law_flown_from_outside_is_the_built_in_flight_bit_for_bit():
    """The step API adds nothing and loses nothing: the same law, stepped from Python, gives the
    very same record as the compiled loop (same seed, sensors, estimator, lag, saturation)."""
    scenario = load_scenario("positioning-actual", {"simulation.duration": 20.0})
    inside = airshipsim.simulate(scenario, controller="bsmc")
    sim = Simulator(scenario, label="bsmc")
    m, status = sim.reset(), "running"
    while status == "running":
        _paper_law(sim.loop.spec)
        m, status = sim.step(sim.loop.spec.bus.f_cmd.copy())
    outside = sim.result()
    assert status == COMPLETED
    for name in ("N", "E", "D", "force", "force_cmd", "wind_est", "lyapunov"):
        np.testing.assert_array_equal(outside[name].values, inside[name].values)


def test_a_python_law_flies_the_positioning_through_the_scenarios_actuation():
    ds = airshipsim.simulate("positioning-actual", controller=pd_law)
    assert ds.attrs["status"] == "completed" and ds.attrs["controller"] == "pd_law"
    distance = np.hypot(ds.N.values, ds.E.values)
    assert distance[0] > 70.0 and distance[-1] < 4.0  # from 71 m away to the 2.5 m circle
    limits = load_airship().params.wrench_max
    assert np.all(np.abs(ds.force.values) <= limits + 1e-9)  # saturated like the paper's law
    assert np.abs(ds.force_cmd.values[:, 0]).max() > limits[0]  # it asked for more


def test_a_diverging_law_stops_with_the_time_and_keeps_the_flight():
    ds = airshipsim.simulate("positioning-actual", controller=lambda t, m: [0.0, 0.0, 0.0, 0.0, 0.0, 1e6],
                             configuration__saturation=False)  # an unlimited yaw moment spins the airship up
    assert ds.attrs["status"] == DIVERGED and "diverged at t = " in ds.attrs["message"]
    assert 0 < len(ds.time) < 12001 and np.isfinite(ds.N.values).all()


def test_the_step_api_refuses_bad_wrenches_and_steps_after_the_end():
    sim = Simulator(load_scenario("velocity-tracking", {"simulation.duration": 0.05}))
    sim.reset()
    with pytest.raises(ValueError, match="6 values"):
        sim.step([1.0, 2.0])
    with pytest.raises(ValueError, match="finite"):
        sim.step([0.0, 0.0, math.nan, 0.0, 0.0, 0.0])
    status = "running"
    while status == "running":
        _, status = sim.step(np.zeros(6))
    assert status == COMPLETED and len(sim.result().time) == 6
    with pytest.raises(RuntimeError, match="reset"):
        sim.step(np.zeros(6))
    with pytest.raises(InputError, match="configuration.control"):
        Simulator(load_scenario("positioning-ideal")).reset()


def test_reset_draws_the_seed_s_turbulence():
    sim = Simulator(load_scenario("positioning-actual", {"simulation.duration": 2.0}))
    runs = []
    for seed in (4, 4, 5):
        sim.reset(seed=seed)
        status = "running"
        while status == "running":
            _, status = sim.step(np.zeros(6))
        runs.append(sim.result())
    assert runs[0].equals(runs[1]) and not np.array_equal(runs[0].wind.values, runs[2].wind.values)


def test_the_tutorial_law_in_the_docs_runs_and_reaches_the_target():
    """The snippet of docs/control.md ("Your own law") runs as written."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "control.md").read_text()
    snippet = text.split("## Your own law, and the step API", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    namespace = {}
    exec(compile(snippet, "docs/control.md", "exec"), namespace)
    ds = namespace["ds"]
    assert np.hypot(ds.N.values[-1], ds.E.values[-1]) < 4.0 and airshipsim.Simulator is Simulator


def test_a_batch_member_is_the_run_of_its_seed_and_members_stack():
    """Prepared once, drawn per seed: each member is bit for bit the single run of its seed."""
    scenario = load_scenario("positioning-actual", {"simulation.duration": 10.0})
    stacked = airshipsim.batch(scenario, controller="smc", seeds=[3, 8])
    assert stacked.sizes["member"] == 2 and list(stacked.seed.values) == [3, 8]
    for i, seed in enumerate((3, 8)):
        single = airshipsim.simulate(scenario, controller="smc", seed=seed)
        for name in single.data_vars:  # the second member flew into the first one's record
            np.testing.assert_array_equal(stacked[name].values[i], single[name].values, err_msg=name)
    assert list(stacked.status.values) == ["completed", "completed"]
    assert not np.array_equal(stacked.N.values[0], stacked.N.values[1])


def test_a_batch_is_the_same_on_one_thread_or_several():
    """Members flown on three threads at once (the compiled loop releases the GIL), each into its
    own rows, give the batch flown one after another, value for value."""
    scenario = load_scenario("mission-3d", {"config": "actual", "simulation.duration": 20.0, "mission.partial": True})
    one = airshipsim.batch(scenario, controller="bsmc", seeds=range(1, 7), workers=1)
    three = airshipsim.batch(scenario, controller="bsmc", seeds=range(1, 7), workers=3)
    for name in one.data_vars:
        np.testing.assert_array_equal(three[name].values, one[name].values, err_msg=name)
    assert len(set(one.N.values[:, -1])) == 6


@pytest.mark.parametrize("controller", ["pid", "lqr", "numba", "python"])
def test_a_batch_of_a_law_from_outside_is_its_single_runs_on_any_number_of_threads(controller):
    """A baseline, a Numba ``law(t, m)`` or a Python law in a batch: each member is bit for bit the
    ``simulate`` of its seed, whether the members fly one after another or on two threads (each
    with its own copy of a ``CompiledLaw``'s parameters: the PID's integral is state); the ideal
    preset is flown sampled, as ``simulate`` flies it."""
    law = {"numba": numba.njit(pd_law), "python": pd_law}.get(controller, controller)
    scenario = load_scenario("positioning-actual", {"simulation.duration": 8.0})
    one = airshipsim.batch(scenario, controller=law, seeds=[3, 8, 5], workers=1)
    two = airshipsim.batch(scenario, controller=law, seeds=[3, 8, 5], workers=2)
    name = controller if controller in ("pid", "lqr") else "pd_law"
    assert one.attrs["controller"] == name and list(one.status.values) == ["completed"] * 3
    for i, seed in enumerate((3, 8, 5)):
        single = airshipsim.simulate(scenario, controller=law, seed=seed)
        for variable in single.data_vars:
            np.testing.assert_array_equal(one[variable].values[i], single[variable].values, err_msg=variable)
            np.testing.assert_array_equal(two[variable].values[i], single[variable].values, err_msg=variable)
    assert not np.array_equal(one.N.values[0], one.N.values[1])  # each member its seed's noise
    ideal = airshipsim.batch("positioning-ideal", controller=law, seeds=[1], simulation__duration=1.0)
    single = airshipsim.simulate("positioning-ideal", controller=law, seed=1, simulation__duration=1.0)
    assert 'control = "sampled"' in single.attrs["scenario"]
    np.testing.assert_array_equal(ideal.force_cmd.values[0], single.force_cmd.values)


def test_on_threads_raises_a_calls_exception_and_cancels_the_calls_not_started():
    from airshipsim.sim.batch import on_threads

    started = []

    def call(i):
        started.append(i)
        if i == 1:
            raise ZeroDivisionError("member 1")
        time.sleep(0.05)
        return i

    assert on_threads(lambda i: i * i, 5, 2) == [0, 1, 4, 9, 16]
    with pytest.raises(ZeroDivisionError, match="member 1"):
        on_threads(call, 40, 2)
    assert len(started) < 10


def test_a_batch_member_that_diverged_is_its_single_run_then_nan():
    """Members that diverge (at their own times) hold their single runs' rows and NaN after them, in
    every variable; the batch's status and message are theirs."""
    changes = {"configuration.saturation": False, "configuration.lag": False, "controller.K1": [1000.0] * 7,
               "initial.north": -20.0, "simulation.duration": 5.0}
    scenario = load_scenario("positioning-actual", changes)
    stacked = airshipsim.batch(scenario, controller="bsmc", seeds=[4, 9])
    for i, seed in enumerate((4, 9)):
        single = airshipsim.simulate(scenario, controller="bsmc", seed=seed)
        end = single.sizes["time"]
        assert single.attrs["status"] == DIVERGED and end < stacked.sizes["time"]
        assert stacked.status.values[i] == DIVERGED and stacked.message.values[i] == single.attrs["message"]
        for name in single.data_vars:
            np.testing.assert_array_equal(stacked[name].values[i, :end], single[name].values, err_msg=name)
            assert np.isnan(stacked[name].values[i, end:]).all(), name
    assert stacked.attrs["controller"] == "bsmc" and "seed" not in stacked.attrs


def test_a_batch_too_big_to_stack_is_refused_before_it_flies():
    """300 members of the 495 s mission would stack more than 8 GiB of records: an input error that
    says how many fit (those of 8 GiB of records), raised before any member is drawn."""
    from airshipsim.sim.build import MAX_BATCH_BYTES
    from airshipsim.sim.record import record_bytes_per_step

    fit = MAX_BATCH_BYTES // (49501 * record_bytes_per_step())
    with pytest.raises(InputError, match=rf"300 members of 49500 steps stack about 1\d\.\d GB.*at most {fit} members"):
        airshipsim.batch("mission-3d", controller="bsmc", seeds=range(300), config="actual")


def test_a_reused_record_gives_a_diverged_run_as_a_fresh_one():
    """A record flown into again (a batch's next member) holds the earlier flight's values; after a
    divergence the rows the loop did not reach must read NaN as in a fresh record."""
    from airshipsim.sim.build import draw, prepare
    from airshipsim.sim.simulate import fly_loop

    scenario = load_scenario("positioning-actual", {"configuration.saturation": False, "configuration.lag": False,
                                                    "controller.K1": [1000.0] * 7, "initial.north": -20.0,
                                                    "simulation.duration": 5.0})
    prep = prepare(scenario, "bsmc")
    fresh = fly_loop(draw(prep, 4))
    used = draw(prep, 4)
    for values in used.record:
        values[...] = 7.0
    reused = fly_loop(draw(prep, 4, used.record))
    assert fresh.attrs["status"] == DIVERGED and fresh.sizes["time"] < 50
    for name in fresh.data_vars:
        np.testing.assert_array_equal(reused[name].values, fresh[name].values, err_msg=name)
    end = fresh.sizes["time"]  # the state's rows reached, one more than the law's
    assert np.isnan(used.record.f_cmd[end - 1:]).all() and not np.isnan(used.record.X[:end]).any()


def test_stacked_members_read_nan_after_their_end_and_where_none_was_added():
    """A member shorter than the stack (it diverged) reads NaN after its last row, one never added
    reads NaN throughout: the stack's arrays are not filled before the members are written."""
    from airshipsim.sim.batch import MemberStack

    short = airshipsim.simulate("positioning-actual", controller="bsmc", configuration__saturation=False,
                                configuration__lag=False, controller__K1=[1000.0] * 7, initial__north=-20.0,
                                simulation__duration=5.0)
    whole = airshipsim.simulate("positioning-actual", controller="bsmc", simulation__duration=5.0)
    assert short.attrs["status"] == DIVERGED and short.sizes["time"] < whole.sizes["time"]
    stack = MemberStack(whole, 3)
    stack.add(0, whole)
    stack.add(2, short)
    stacked = stack.dataset("case", ["whole", "none", "short"])
    end = short.sizes["time"]
    for name in whole.data_vars:
        np.testing.assert_array_equal(stacked[name].values[0], whole[name].values, err_msg=name)
        np.testing.assert_array_equal(stacked[name].values[2, :end], short[name].values, err_msg=name)
        assert np.isnan(stacked[name].values[2, end:]).all() and np.isnan(stacked[name].values[1]).all(), name
    assert list(stacked.status.values) == ["completed", "", DIVERGED]


@pytest.mark.parametrize("name", ["pid", "lqr"])
def test_a_baselines_cached_callback_flies_as_its_law_stepped_from_python(name):
    """A baseline brings its own C callback, cached on disk (compiled once for every process); it
    flies the run of the callback compiled around its function for any law, and the run of the
    step API with its function called from Python at each step, value for value."""
    from airshipsim.control.registry import law_of

    scenario = load_scenario("positioning-actual", {"simulation.duration": 10.0})
    cached = law_of(name, scenario)  # each law anew: the PID's integral is state
    assert cached.callback is not None
    flown = airshipsim.simulate(scenario, controller=cached)
    generic = airshipsim.simulate(scenario, controller=law_of(name, scenario)._replace(callback=None))
    law, sim = law_of(name, scenario), Simulator(scenario, label=name)
    m, status = sim.reset(), "running"
    while status == "running":
        m, status = sim.step(law.function(m.t, m, law.params))
    stepped = sim.result()
    assert flown.attrs["status"] == stepped.attrs["status"] == "completed" and flown.attrs["controller"] == name
    for variable in flown.data_vars:
        np.testing.assert_array_equal(flown[variable].values, generic[variable].values, err_msg=variable)
        np.testing.assert_array_equal(flown[variable].values, stepped[variable].values, err_msg=variable)


def test_a_laws_parameters_reach_its_callback_as_they_are():
    """``pack_params`` words rebuild the named tuple in compiled code: numbers of each kind, arrays
    of any dimension and strides (views of the caller's memory: a write stays), nested tuples; a
    field of another kind, or parameters of another type than the callback reads, are refused by
    name."""
    from collections import namedtuple

    from airshipsim.callbacks import pack_params, unpack_params

    Inner = namedtuple("Inner", "scale flag")
    Params = namedtuple("Params", "gain count on cube column inner pair")
    cube = np.arange(24.0).reshape(2, 3, 4)
    params = Params(-0.1, -7, True, cube, cube[:, 1, ::2], Inner(np.float32(2.5), False), (1.5, np.arange(3.0)))
    kind = numba.typeof(params)

    @numba.njit
    def read(address):
        p = unpack_params(address, kind)
        seen = (p.gain, p.count, p.on, p.cube.sum(), p.cube[1, 2, 3], p.column.shape, p.column[1, 1],
                p.inner.scale, p.inner.flag, p.pair[0], p.pair[1][2])
        p.column[1, 1] = -1.0
        return seen

    words = pack_params(params)
    assert read(words.ctypes.data) == (-0.1, -7, True, 276.0, 23.0, (2, 2), 18.0, 2.5, False, 1.5, 2.0)
    assert cube[1, 1, 2] == -1.0  # the law's write is in the caller's array
    with pytest.raises(TypeError, match="params.inner.flag is a unicode"):
        pack_params(params._replace(inner=Inner(1.0, "no")))
    from airshipsim.control.law_contract import CompiledLaw

    named = CompiledLaw(_gained_pd, namedtuple("Gains", "gain out name")(1.0, np.zeros(6), "soft"), "pd")
    with pytest.raises(TypeError, match="params.name is a unicode"):  # before any callback is compiled
        airshipsim.simulate("positioning-actual", controller=named, simulation__duration=1.0)
    with pytest.raises(TypeError, match="where its callback reads"):
        pack_params(params._replace(gain=np.zeros(2)), kind)


@pytest.mark.parametrize("baseline", ["pid", "lqr"])
def test_each_baseline_flies_every_bundled_scenario_with_its_default_gains(baseline):
    """``controller="pid"`` or ``"lqr"``: positioning ends on the circle, the wind shift is
    rejected, the velocity is tracked, the 3-D mission stays near its path (the ideal preset is
    flown sampled)."""
    from airshipsim.metrics.run import distance_to_path
    from airshipsim.sim.scenario import bundled_scenarios

    limits = load_airship().params.wrench_max
    for name in sorted(bundled_scenarios()):
        ds = airshipsim.simulate(name, controller=baseline)
        ended = "touched down" if name == "mission-3d" else COMPLETED  # the 3-D mission lands on the ground
        assert ds.attrs["status"] == ended and ds.attrs["controller"] == baseline, name
        if ds.attrs["config"] == "actual":
            assert np.all(np.abs(ds.force.values) <= limits + 1e-9), name
        if name.startswith("positioning") or name == "windshift":
            assert np.hypot(ds.N.values[-1], ds.E.values[-1]) < 3.5, name  # the 2.5 m circle + 1 m
        elif name == "velocity-tracking":
            error = np.linalg.norm(ds.v_ground.values - ds.v_ref.values, axis=1)
            assert error[-500:].mean() < 0.5, name
        else:
            assert np.sqrt(np.mean(distance_to_path(ds)**2)) < 20.0, name


def test_the_pid_velocity_loop_and_its_anti_windup():
    from airshipsim.baselines.pid import pid_params, pid_wrench, velocity_command
    from airshipsim.baselines.tables import PIDGains
    from airshipsim.control.law_contract import Measurement

    g = PIDGains()
    p = pid_params(g, 0.01)
    level = np.array([0.0, 0.0, -50.0, 1.0, 0.0, 0.0, 0.0])
    m = Measurement(0.0, np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.0]), level, np.zeros(3), level.copy(), np.zeros(7),
                    np.zeros(7))
    f = pid_wrench(0.0, m, p)  # at the reference, moving north at 1 m/s in calm air, nose north
    assert f[0] == pytest.approx(-g.velocity_gain * 1.0 - g.velocity_integral * 0.01) and abs(f[1]) < 1e-12
    for _ in range(100_000):
        pid_wrench(0.0, m, p)
    assert np.abs(p.integral).max() * g.velocity_integral == pytest.approx(g.integral_limit)  # bounded
    far = m._replace(eta_d=np.array([1000.0, 0.0, -50.0, 1.0, 0.0, 0.0, 0.0]))
    v = np.empty(3)
    velocity_command(far, p, v)
    assert np.hypot(*v[:2]) == pytest.approx(g.max_speed)


def test_the_lqr_schedule_stabilises_the_linearised_airship_at_every_airspeed(airship):
    """Each gain of the schedule makes ``A - B K`` of its own linearisation stable."""
    from airshipsim.analysis.linearize import linearize
    from airshipsim.baselines.lqr import schedule
    from airshipsim.baselines.tables import LQRWeights

    weights = LQRWeights()
    speeds, K, f_trim = schedule(airship, weights)
    assert K.shape == (len(weights.airspeeds), 6, 12) and f_trim.shape == (len(weights.airspeeds), 6)
    for V, gain in zip(speeds, K):
        system = linearize(airspeed=V, airship=airship)
        open_loop = np.linalg.eigvals(system.A).real.max()
        closed_loop = np.linalg.eigvals(system.A - system.B @ gain).real.max()
        assert open_loop >= -1e-9 and closed_loop < -1e-3, V  # position integrates: not stable alone


def test_a_result_carries_its_airship_s_limits_and_the_figures_draw_them():
    """With another airship's limits the saturation and the figures' limit lines follow the run,
    not the default airship."""
    from airshipsim.reproduce import figures as F

    limits = [150.0, 20.0, 35.0, 10.0, 90.0, 90.0]
    ds = airshipsim.simulate("positioning-actual", simulation__duration=10.0, airship_changes={"wrench_limits": limits})
    np.testing.assert_array_equal(ds.attrs["wrench_limits"], limits)
    assert np.abs(ds.force.sel(axis="Fy").values).max() <= 20.0 + 1e-9
    fig = F.actual_forces({f"actual-{c}": ds for c in ("bs", "smc", "bsmc")})
    assert np.isclose(np.max(np.abs(fig.axes[1].get_lines()[3].get_ydata())), 20.0)
    stopped = Simulator(load_scenario("velocity-tracking", {"simulation.duration": 1.0}))
    stopped.reset()
    stopped.step(np.zeros(6))
    assert stopped.result().attrs["status"] == "stopped"


def pd_law(t, m):
    """A cascaded PD of the tutorial: NED position error to a body-axis force, attitude held level
    (written so that Numba compiles it too: an array out)."""
    q0, q1, q2, q3 = m.eta_hat[3], m.eta_hat[4], m.eta_hat[5], m.eta_hat[6]
    S = np.array([[q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 + q0 * q3), 2 * (q1 * q3 - q0 * q2)],
                  [2 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 + q0 * q1)],
                  [2 * (q1 * q3 + q0 * q2), 2 * (q2 * q3 - q0 * q1), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3]])
    v_ground = S.T @ m.x_hat[:3] + m.wind_hat
    force = S @ (-8.0 * (m.eta_hat[:3] - m.eta_d[:3]) - 40.0 * (v_ground - m.eta_d_dot[:3]))
    phi = math.atan2(2 * (q0 * q1 + q2 * q3), 1 - 2 * (q1 * q1 + q2 * q2))
    theta = math.asin(max(-1.0, min(1.0, 2 * (q0 * q2 - q3 * q1))))
    psi = math.atan2(2 * (q0 * q3 + q1 * q2), 1 - 2 * (q2 * q2 + q3 * q3))
    yaw_error = (psi - 2 * math.atan2(m.eta_d[6], m.eta_d[3]) + math.pi) % (2 * math.pi) - math.pi
    f = np.empty(6)
    f[0:3] = force
    f[3] = -20.0 * phi - 40.0 * m.x_hat[3]
    f[4] = -200.0 * theta - 400.0 * m.x_hat[4]
    f[5] = -60.0 * yaw_error - 200.0 * m.x_hat[5]
    return f


def test_a_numba_law_flies_inside_the_compiled_loop_as_the_same_law_in_python():
    import numba

    compiled = numba.njit(pd_law)
    fast = airshipsim.simulate("positioning-actual", controller=compiled, simulation__duration=60.0)
    python = airshipsim.simulate("positioning-actual", controller=pd_law, simulation__duration=60.0)
    assert fast.attrs["status"] == "completed" and fast.attrs["controller"] == "pd_law"
    for name in ("N", "E", "D", "force_cmd", "force"):
        np.testing.assert_allclose(fast[name].values, python[name].values, rtol=0, atol=1e-9, err_msg=name)


def test_a_numba_law_that_diverges_or_returns_nan_is_reported():
    import numba

    @numba.njit
    def pushes(t, m):
        return np.array([1e6, 0.0, 0.0, 0.0, 0.0, 0.0])

    @numba.njit
    def nan_after_a_second(t, m):
        return np.full(6, np.nan) if t > 1.0 else np.zeros(6)

    ds = airshipsim.simulate("positioning-actual", controller=pushes, config="ideal", configuration__control="sampled",
                             simulation__duration=10.0)
    assert ds.attrs["status"] == "diverged" and "diverged at t = " in ds.attrs["message"]
    with pytest.raises(ValueError, match="not finite at t = 1.01 s"):
        airshipsim.simulate("positioning-actual", controller=nan_after_a_second, simulation__duration=5.0)


def test_a_numba_law_and_the_same_law_with_parameters_fly_alike():
    """A Numba ``law(t, m)`` and the same function in a ``CompiledLaw`` with parameters are called
    back from the paper's compiled loop, each through its own C callback (the second unpacks its
    parameters): the two flights agree bit for bit, every variable and the status."""
    from collections import namedtuple

    from airshipsim.control.law_contract import CompiledLaw

    compiled = numba.njit(pd_law)

    @numba.njit
    def with_params(t, m, params):
        return compiled(t, m)

    scenario = load_scenario("mission-3d", {"config": "actual", "simulation.duration": 40.0, "mission.partial": True})
    called_back = airshipsim.simulate(scenario, controller=compiled)
    params = namedtuple("Params", "unused")(0.0)
    stepped = airshipsim.simulate(scenario, controller=CompiledLaw(with_params, params, "pd_law"))
    assert called_back.attrs["status"] == stepped.attrs["status"] == COMPLETED
    assert called_back.attrs["controller"] == "pd_law"
    for name, values in stepped.data_vars.items():
        np.testing.assert_array_equal(called_back[name].values, values.values, err_msg=name)


def test_a_numba_law_that_raises_in_the_loop_raises_its_own_exception():
    """The callback cannot pass an exception through the compiled loop: the loop stops at the
    step, and the law, called again there from Python, raises its own."""

    @numba.njit
    def fails_after_a_second(t, m):
        if t > 1.0:
            raise ZeroDivisionError("the law's own error")
        return np.zeros(6)

    with pytest.raises(ZeroDivisionError, match="the law's own error"):
        airshipsim.simulate("positioning-actual", controller=fails_after_a_second, simulation__duration=5.0)


@numba.njit
def _gained_pd(t, m, params):
    """A PD on the position and the yaw whose gains are parameters (a ``CompiledLaw``)."""
    f = params.out
    for i in range(3):
        f[i] = -params.gain * (m.eta_hat[i] - m.eta_d[i]) - 5.0 * params.gain * m.x_hat[i]
    yaw = 2.0 * math.atan2(m.eta_hat[6], m.eta_hat[3]) - 2.0 * math.atan2(m.eta_d[6], m.eta_d[3])
    f[3], f[4] = -40.0 * m.x_hat[3], -400.0 * m.x_hat[4]
    f[5] = -60.0 * ((yaw + math.pi) % (2.0 * math.pi) - math.pi) - 200.0 * m.x_hat[5]
    return f


def test_a_compiled_law_with_parameters_is_a_controller_of_simulate():
    """``simulate(s, controller=CompiledLaw(function, params, name))`` flies it inside the compiled
    loop with those parameters; a baseline given so is the baseline named."""
    from collections import namedtuple

    from airshipsim.baselines import pid
    from airshipsim.control.law_contract import CompiledLaw

    scenario = load_scenario("positioning-actual", {"simulation.duration": 30.0})
    Gains = namedtuple("Gains", "gain out")
    soft, firm = (airshipsim.simulate(scenario, controller=CompiledLaw(_gained_pd, Gains(g, np.zeros(6)), "pd"))
                  for g in (1.0, 4.0))
    assert soft.attrs["controller"] == "pd" and soft.attrs["status"] == COMPLETED
    assert abs(firm.force_cmd.values[0, 0]) > 3.0 * abs(soft.force_cmd.values[0, 0]) > 0.0  # the gain acts
    given = airshipsim.simulate(scenario, controller=pid.law(scenario))
    named = airshipsim.simulate(scenario, controller="pid")
    np.testing.assert_array_equal(given.N.values, named.N.values)
