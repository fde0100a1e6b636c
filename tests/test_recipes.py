"""docs/architecture.md's recipes, each followed from this file, outside the package: a block is
added through its registry, never by editing airshipsim."""

from typing import NamedTuple

import numba
import numpy as np
import pytest

import airshipsim
from airshipsim.estimators.registry import NAVIGATORS, NavigationEstimator, register_navigation
from airshipsim.guidance.paths import assemble, half_step_times
from airshipsim.io.errors import InputError
from airshipsim.io.tables import Strict, key
from airshipsim.model.state import DOWN
from airshipsim.sensors.registry import SENSORS, SensorModel, register_sensor
from airshipsim.sim.blocks import reference
from airshipsim.sim.build import build_loop, shape_of_scenario
from airshipsim.sim.closed_loop import shape_of
from airshipsim.sim.scenario import load_scenario
from airshipsim.wind.registry import WIND_MODELS, WindModel, register_wind_model

CLIMB_M, CLIMB_S = 10.0, 40.0  # the climb's height and time


def climb(scenario, target, dt, duration):
    """A mission of this file: from the target, climb ``CLIMB_M`` in ``CLIMB_S`` on a quintic
    (rest to rest), the nose North."""
    t = half_step_times(dt, duration)
    x = np.clip(t / CLIMB_S, 0.0, 1.0)
    s = x**3 * (10 - 15 * x + 6 * x**2)
    s_dot = 30 * x**2 * (1 - x) ** 2 / CLIMB_S
    s_ddot = 60 * x * (1 - x) * (1 - 2 * x) / CLIMB_S**2
    up = np.array([0.0, 0.0, -CLIMB_M])
    zero = np.zeros(len(t))
    return assemble(t, target + s[:, None] * up, s_dot[:, None] * up, s_ddot[:, None] * up, zero, zero, zero)


@pytest.fixture
def climb_mission():
    reference.register_mission("climb", climb)
    yield "climb"
    del reference.SAMPLED_MISSIONS["climb"]


def test_a_mission_from_a_test_file_is_one_function_and_one_registry_line(climb_mission):
    with pytest.raises(ValueError, match="already registered"):
        reference.register_mission("climb", climb)
    scenario = load_scenario("positioning-ideal", {"mission": {"kind": climb_mission}, "simulation.duration": 60.0,
                                                    "initial.north": 0.0})
    result = airshipsim.simulate(scenario, controller="bsmc")
    assert result.attrs["status"] == "completed"
    t = result.time.values
    expected = -(50.0 + CLIMB_M * np.clip(t / CLIMB_S, 0, 1) ** 3 * (10 - 15 * np.clip(t / CLIMB_S, 0, 1)
                                                                      + 6 * np.clip(t / CLIMB_S, 0, 1) ** 2))
    np.testing.assert_allclose(result.D_ref.values, expected, atol=1e-9)  # the loop flies this file's reference
    late = t > CLIMB_S + 10.0
    assert np.max(np.abs(result.D.values[late] - result.D_ref.values[late])) < 0.5  # and the law follows it up
    assert float(-result.D.values[-1]) == pytest.approx(50.0 + CLIMB_M, abs=0.5)


def test_a_kind_nobody_registered_is_refused_naming_the_key_and_the_kinds():
    with pytest.raises(InputError, match=r"mission.kind': expected one of 'positioning', 'mission-3d'"):
        load_scenario("positioning-ideal", {"mission.kind": "climb"})


# --- a sensor: a laser rangefinder looking down (the ground is flat at ground.altitude) ---

class Rangefinder(Strict):
    """``[sensors.rangefinder]``: this file's sensor."""

    noise: float = key(0.05, "m", "white noise of a reading, standard deviation", ge=0)
    rate: float = key(5.0, "Hz", "readings per second", gt=0)


class RangefinderParams(NamedTuple):
    ground: float  # the ground's altitude, m
    every: int  # steps between readings
    noise: np.ndarray  # (n + 1,) the noise of each step's reading, m


def make_rangefinder(table, context):
    every = max(1, round(1.0 / (table.rate * context.dt)))
    return RangefinderParams(0.0, every, table.noise * context.stream.standard_normal(context.n + 1))


@numba.njit
def read_rangefinder(t, k, X, p, out):
    if k % p.every == 0:
        out[0] = -X[DOWN] - p.ground + p.noise[k]


@pytest.fixture
def rangefinder():
    register_sensor("rangefinder", SensorModel(Rangefinder, make_rangefinder, read_rangefinder, ("height",), "m",
                                               "height above the ground (a laser rangefinder looking down)"))
    yield "rangefinder"
    del SENSORS["rangefinder"]


SHORT = {"simulation.duration": 40.0}


def test_a_sensor_from_a_test_file_reads_the_state_and_changes_no_other_draw(rangefinder):
    with pytest.raises(ValueError, match="already registered"):
        register_sensor("rangefinder", SENSORS["rangefinder"])
    without = airshipsim.simulate(load_scenario("positioning-actual", SHORT))
    flown = airshipsim.simulate(load_scenario("positioning-actual", {**SHORT, "sensors.rangefinder.noise": 0.05}))
    for name in without.data_vars:  # its own stream: every draw of the run, so the flight, is the same bits
        np.testing.assert_array_equal(flown[name].values, without[name].values, err_msg=name)
    assert set(flown.data_vars) - set(without.data_vars) == {"rangefinder"}
    assert flown.rangefinder.attrs["units"] == "m"
    error = (flown.rangefinder + flown.D).values  # the reading less the true height above the ground (at 0 m)
    sampled = np.arange(len(error)) % 20 == 0  # 5 Hz on 0.01 s steps
    assert np.isnan(error[~sampled]).all() and np.isfinite(error[sampled]).all()
    assert np.std(error[sampled]) == pytest.approx(0.05, rel=0.2) and abs(np.mean(error[sampled])) < 0.02
    ideal = airshipsim.simulate(load_scenario("positioning-ideal", {**SHORT, "sensors.rangefinder.noise": 0.05}))
    assert "rangefinder" not in ideal.data_vars  # the true state: no sensor flies


def test_only_a_flight_with_added_blocks_has_their_callbacks_in_its_kernel(rangefinder):
    """Their calls are a shape of their own (``closed_loop.Shape.added``): the bundled flights'
    kernels hold none, and a flight with an added sensor or estimator flies its own kernel."""
    with_sensor = load_scenario("positioning-actual", {**SHORT, "sensors.rangefinder.noise": 0.05})
    for scenario, added in ((with_sensor, True), (load_scenario("positioning-actual", SHORT), False),
                            (load_scenario("positioning-ideal", {**SHORT, "sensors.rangefinder.noise": 0.05}), False)):
        shape = shape_of(build_loop(scenario, "bsmc").spec)
        assert shape == shape_of_scenario(scenario) and shape.added == added  # reproduce compiles by the latter
    assert shape_of_scenario(with_sensor).kernel_name == "fly_steps_sampled_wrench_added"


def test_a_batch_stacks_an_added_sensors_readings_member_by_member(rangefinder):
    scenario = load_scenario("positioning-actual", {**SHORT, "sensors.rangefinder.noise": 0.05})
    stacked = airshipsim.batch(scenario, seeds=[1, 2], workers=1)
    assert stacked.rangefinder.dims == ("member", "time")
    for i, seed in enumerate((1, 2)):  # each member's readings are its own flight's
        alone = airshipsim.simulate(scenario.model_copy(update={"simulation": scenario.simulation.model_copy(
            update={"seed": seed})}))
        np.testing.assert_array_equal(stacked.rangefinder.values[i], alone.rangefinder.values)


def test_a_sensor_that_raises_reads_nan_and_one_whose_parameters_cannot_pass_is_refused(rangefinder):
    @numba.njit
    def failing(t, k, X, p, out):
        if t > 1.0:
            raise ValueError("no echo")
        out[0] = -X[DOWN]

    register_sensor("failing", SensorModel(Rangefinder, make_rangefinder, failing, ("height",), "m", "fails"))
    register_sensor("named", SensorModel(Rangefinder, lambda table, context: (1.0, "a name"), read_rangefinder,
                                         ("height",), "m", "a string among its parameters"))
    try:
        result = airshipsim.simulate(load_scenario("positioning-actual", {**SHORT, "sensors.failing.noise": 0.0}))
        assert result.attrs["status"] == "completed"  # nothing reads it: the flight is the sensor-free one
        early = result.time.values <= 1.0
        np.testing.assert_array_equal(result.failing.values[early], -result.D.values[early])
        assert np.isnan(result.failing.values[~early]).all()
        with pytest.raises(TypeError, match=r"sensor 'named': its make's parameters cannot pass to its read: "
                                            r"params\[1\] is a unicode_type"):
            airshipsim.simulate(load_scenario("positioning-actual", {**SHORT, "sensors.named.noise": 0.0}))
    finally:
        del SENSORS["failing"], SENSORS["named"]


def test_an_unregistered_sensor_table_is_refused_naming_the_key_and_the_registered():
    with pytest.raises(InputError, match=r"key 'sensors.sonar': not a key of this table, nor a sensor added with "
                                         r"airshipsim.sensors.registry.register_sensor"):
        load_scenario("positioning-actual", {"sensors.sonar.noise": 0.1})


# --- a navigation estimator: the rangefinder blended into the Down the law sees ---

class Blend(Strict):
    """``[estimator.blend]``: this file's estimator."""

    gain: float = key(0.3, "1", "share of the rangefinder's height taken at each of its readings", gt=0, le=1)


class BlendParams(NamedTuple):
    gain: float
    dt: float  # s
    column: int  # the rangefinder's in the readings
    down: np.ndarray  # (1,) the estimate, m (NaN until the first step)


def make_blend(table, context):
    return BlendParams(table.gain, context.dt, context.readings["rangefinder"].start, np.full(1, np.nan))


@numba.njit
def blend(m, p, eta_hat, x_hat):
    """Down predicted at the last fix's vertical speed, corrected towards the rangefinder's height
    (the ground at 0 m) at each of its readings; the rest of the dead reckoning kept."""
    height = m.readings[p.column]
    if np.isnan(p.down[0]):
        p.down[0] = eta_hat[2]
    else:
        p.down[0] += m.gps[5] * p.dt
    if not np.isnan(height):
        p.down[0] += p.gain * (-height - p.down[0])
    eta_hat[2] = p.down[0]


@pytest.fixture
def blended(rangefinder):
    register_navigation("blend", NavigationEstimator(Blend, make_blend, blend, "the rangefinder blended into Down"))
    yield "blend"
    del NAVIGATORS["blend"]


def _down_error(result) -> float:
    return float(np.mean(np.abs(result.eta_hat.sel(eta="D") - result.D)))


def test_an_estimator_from_a_test_file_gives_the_law_its_down(blended):
    with pytest.raises(ValueError, match="already registered"):
        register_navigation("blend", NAVIGATORS["blend"])
    options = {**SHORT, "sensors.rangefinder.noise": 0.05}
    for seed in (1, 2, 3):  # the GPS's 0.3 m against the rangefinder's 0.05 m: a fraction of the error, each seed
        dead = airshipsim.simulate(load_scenario("positioning-actual", {**options, "simulation.seed": seed}))
        fused = airshipsim.simulate(load_scenario("positioning-actual", {**options, "simulation.seed": seed,
                                                                         "estimator.navigation": "blend"}))
        assert fused.attrs["status"] == "completed"
        assert _down_error(fused) < 0.4 * _down_error(dead), seed
        assert fused.eta_hat.sel(eta="N")[0] == dead.eta_hat.sel(eta="N")[0]  # the rest is the dead reckoning's
    whole = airshipsim.simulate(load_scenario("positioning-actual", {**options, "estimator.navigation": "blend",
                                                                     "estimator.blend.gain": 1.0}))
    sampled = np.arange(whole.sizes["time"]) % 20 == 0  # its table's gain: all of each reading
    np.testing.assert_array_equal(whole.eta_hat.sel(eta="D").values[sampled], -whole.rangefinder.values[sampled])


def test_an_estimator_nobody_registered_is_refused_and_one_that_raises_stops_the_flight(blended):
    with pytest.raises(InputError, match=r"estimator.navigation': expected one of 'dead-reckoning', "
                                         r"'gps-barometer', 'blend'"):
        load_scenario("positioning-actual", {"estimator.navigation": "ekf"})

    @numba.njit
    def failing(m, p, eta_hat, x_hat):
        if m.t > 1.0:
            raise ValueError("no fix")

    register_navigation("failing", NavigationEstimator(Blend, make_blend, failing, "fails after a second"))
    try:
        result = airshipsim.simulate(load_scenario("positioning-actual", {**SHORT, "estimator.navigation": "failing",
                                                                          "sensors.rangefinder.noise": 0.05}))
    finally:
        del NAVIGATORS["failing"]
    assert result.attrs["status"] == "diverged"
    assert 1.0 < float(result.time[-1]) < 1.1  # stopped at the step it raised, what was flown kept


# --- a wind model: a breeze that swings East and West ---

class Breeze(Strict):
    """``[wind.breeze]``: this file's wind model."""

    amplitude: float = key(1.0, "m/s", "the East wind's amplitude", ge=0)
    period: float = key(60.0, "s", "its period", gt=0)


def breeze(table, t, stream):
    wind = np.zeros((len(t), 3))
    wind[:, 1] = table.amplitude * np.sin(2 * np.pi * t / table.period)
    return wind


@pytest.fixture
def breezy():
    register_wind_model("breeze", WindModel(Breeze, breeze, "a sine breeze"))
    yield "breeze"
    del WIND_MODELS["breeze"]


def test_a_wind_model_from_a_test_file_blows_on_the_flight_and_the_estimator_follows(breezy):
    with pytest.raises(ValueError, match="already registered"):
        register_wind_model("breeze", WIND_MODELS["breeze"])
    options = {"simulation.duration": 60.0, "wind.turbulence.sigma": 0.5}
    calm = airshipsim.simulate(load_scenario("positioning-actual", options))
    windy = airshipsim.simulate(load_scenario("positioning-actual", {**options, "wind.breeze.amplitude": 2.0}))
    t = windy.time.values
    expected = calm.wind.values + np.outer(2.0 * np.sin(2 * np.pi * t / 60.0), [0.0, 1.0, 0.0])
    np.testing.assert_allclose(windy.wind.values, expected, atol=1e-12)  # added to the same gusts (their draws)
    late = t > 10.0
    error = windy.wind_est.sel(ned="E").values[late] - windy.wind.sel(ned="E").values[late]
    assert np.sqrt(np.mean(error**2)) < 0.5  # the Kalman filter follows a breeze it has no model of
    assert windy.attrs["status"] == "completed"


def test_a_wind_model_that_samples_the_wrong_shape_is_refused_naming_its_key(breezy):
    register_wind_model("broken", WindModel(Breeze, lambda table, t, stream: np.zeros((len(t), 2)), "broken"))
    try:
        with pytest.raises(InputError, match=r"key 'wind.broken': its model's sample gave an array of shape"):
            airshipsim.simulate(load_scenario("positioning-actual", {**SHORT, "wind.broken.amplitude": 1.0}))
    finally:
        del WIND_MODELS["broken"]
