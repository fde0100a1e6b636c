"""Scenario files: what to fly, in which wind, with which controller and configuration.

A scenario is a TOML file (or the name of a bundled one, ``airshipsim scenarios``) validated
here; every key can be overridden by its dotted path (``--set wind.speed=3``).  The two
configurations of the paper are presets of the ``[configuration]`` table:

* ``ideal``: pure sign switching, no saturation, no lag, true state and wind, the law evaluated
  in continuous time;
* ``actual``: ``sat`` smoothing, the force limits, the 0.5 s lag, sensors and the Kalman wind
  estimator, the law sampled at the step rate.

Keys given in the scenario's own ``[configuration]`` table win over the preset.
"""

import json
import os
import tomllib
import types
import typing
from importlib import resources
from pathlib import Path
from typing import Annotated, ClassVar, Literal

from pydantic import BaseModel, BeforeValidator, Field, SerializeAsAny, ValidationError, field_validator, model_validator
from pydantic_core import PydanticCustomError

from airshipsim.control.framework import PAPER_GAINS
from airshipsim.control.registry import CONTROLLERS
from airshipsim.estimators.registry import NAVIGATORS, navigation_kinds
from airshipsim.io.errors import InputError, read_toml, validate
from airshipsim.io.tables import Strict, WithAdded, integer, key, plain, within
from airshipsim.model.ranges import (
    MAX_AIRSPEED,
    MAX_ALTITUDE,
    MAX_ANGLE_DEG,
    MAX_DISTANCE,
    MAX_DURATION,
    MAX_GAIN,
    MAX_RATE,
    MAX_SEED,
    MAX_WIND,
    MIN_DT,
    MIN_RATE,
)
from airshipsim.plugin import import_named
from airshipsim.sensors.barometer import Barometer
from airshipsim.sensors.registry import SENSORS
from airshipsim.sim.blocks.reference import mission_kinds
from airshipsim.sim.record import RESULT_VARIABLES
from airshipsim.wind.registry import WIND_MODELS

CONFIG_PRESETS = {
    "ideal": dict(control="continuous", sensing="ideal", saturation=False, lag=False, switching="sign",
                  estimator=False),
    "actual": dict(control="sampled", sensing="measured", saturation=True, lag=True, switching="sat",
                   estimator=True),
}


def _seven(value):
    """A scalar gain becomes seven equal diagonal entries."""
    if isinstance(value, (int, float)):
        return [float(value)] * 7
    return value


class ModelError(Strict):
    """What the law's model gets wrong (0 and 1: the exact model); see
    ``airshipsim.model.airship.model_params``.  The framework's laws use this model; the LQR
    baseline is designed on it; the PID has none."""

    weighting_mass: float = key(0.0, "kg", "added to the law's weighting mass m_w (buoyancy error; within 100 kg, "
                                "twice the airship's displaced air)", ge=-100, le=100)
    aerodynamics_scale: float = key(1.0, "1", "factor on the law's F_a1 coefficients", gt=0, le=10)
    mass_scale: float = key(1.0, "1", "factor on the law's rigid-body mass (an inertia error: the static "
                            "balance keeps weighting_mass)", gt=0, le=10)
    inertia_scale: float = key(1.0, "1", "factor on the law's inertia J_CV", gt=0, le=10)
    added_mass_scale: float = key(1.0, "1", "factor on the law's added masses (hull and fins)", ge=0, le=10)
    cg_offset: list[float] = key([0.0, 0.0, 0.0], "m", "added to the law's centre of gravity (body x, y, z)",
                                 min_length=3, max_length=3)

    @field_validator("cg_offset")
    @classmethod
    def _within_the_hull(cls, value):
        if any(abs(v) > 5.0 for v in value):
            raise ValueError("a CG offset beyond 5 m is outside any airship of this kind")
        return value


SEVEN = "diagonal over N, E, D, q0..q3 (a number: all seven; each from 0 to 1e4)"
GAINS = list[within(0, MAX_GAIN)]


class Controller(WithAdded):
    """``[controller]``: the unified law's gains and the law's model; a registered controller's
    gains table (``control/registry.py``: ``Controller.table``) sits under its name,
    ``[controller.pid]``, ``[controller.lqr]``."""

    added_what, registered_by = "controller's gains table", "airshipsim.control.registry.register"
    K1: GAINS = key(PAPER_GAINS["K1"], "1/s", f"K1 of eq. ganha:padrao, {SEVEN}", min_length=7, max_length=7)
    Lambda1: GAINS = key(PAPER_GAINS["Lambda1"], "1/s^2", f"Lambda1, {SEVEN}", min_length=7, max_length=7)
    Lambda2: GAINS = key(PAPER_GAINS["Lambda2"], "1/s", f"Lambda2, {SEVEN}", min_length=7, max_length=7)
    Lambda_s: GAINS = key(PAPER_GAINS["Lambda_s"], "m/s^2 or 1/s^2", f"switching gain Lambda_s, {SEVEN}",
                          min_length=7, max_length=7)
    epsilon: float = key(PAPER_GAINS["epsilon"], "m/s or 1/s", "boundary layer of the sat smoothing (eq. suavizacao)",
                         gt=0, le=10)
    variable_gain: bool = key(False, "", "the variable switching gain rho(z) = max|Lambda1 z1| + rho0")
    rho0: float = key(PAPER_GAINS["rho0"], "m/s^2", "rho0 of the variable switching gain", ge=0, le=MAX_GAIN)
    reference_acceleration: bool = key(True, "", "feed the reference acceleration eta_d'' forward")
    model_error: ModelError = ModelError()

    _broadcast = field_validator("K1", "Lambda1", "Lambda2", "Lambda_s", mode="before")(_seven)

    @classmethod
    def added_tables(cls):
        return {name: import_named(c.table) for name, c in CONTROLLERS.items() if c.table is not None}

    def gains_of(self, name: str):
        """The ``[controller.NAME]`` table of the registered controller ``name``: the scenario's, or
        its table's defaults."""
        given = self.added.get(name)
        return given if given is not None else import_named(CONTROLLERS[name].table)()



class Configuration(Strict):
    """Keys over the preset of ``config`` (unset: the preset's)."""

    control: Literal["continuous", "sampled"] | None = key(None, "", "the law at every RK4 stage on the true state, "
                                                           "or once per step on the measurement")
    sensing: Literal["ideal", "measured"] | None = key(None, "", "the true state, or GPS, air data, attitude, gyro")
    saturation: bool | None = key(None, "", "the wrench limits")
    lag: bool | None = key(None, "", "the first-order actuator lag")
    switching: Literal["sign", "sat", "none"] | None = key(None, "", "phi(sigma) of the switching term")
    estimator: bool | None = key(None, "", "the Kalman wind estimator (else the law sees the true wind)")


class Simulation(Strict):
    duration: float = key(..., "s", "simulated time (at most 11.6 days, beyond any airship mission)", gt=0,
                          le=MAX_DURATION)
    dt: float = key(0.01, "s", "step (the control period and the RK4 step; at least 0.1 ms, which the 0.5 s lag "
                    "and the sensors' rates never need)", ge=MIN_DT, le=0.1)
    seed: int = key(1, "", "seed of the turbulence and the sensor noise (a 63-bit integer, as every writer takes)",
                    ge=0, le=MAX_SEED)
    diagnostics: bool = key(True, "", "compute lyapunov and lyapunov_dot (5 to 10 % of a closed-loop step)")

    @model_validator(mode="after")
    def _at_least_one_step(self):
        if self.duration < self.dt:
            raise ValueError(f"duration {self.duration} s is shorter than one step (dt = {self.dt} s)")
        return self


class Initial(Strict):
    north: float = key(0.0, "m", "initial North position (within 100 km: a flat earth's frame)", ge=-MAX_DISTANCE,
                       le=MAX_DISTANCE)
    east: float = key(0.0, "m", "initial East position (within 100 km)", ge=-MAX_DISTANCE, le=MAX_DISTANCE)
    altitude: float = key(50.0, "m", "initial altitude, within the ISA troposphere", ge=0, le=MAX_ALTITUDE)
    roll_deg: float = key(0.0, "deg", "initial roll", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)
    pitch_deg: float = key(0.0, "deg", "initial pitch", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)
    yaw_deg: float = key(0.0, "deg", "initial yaw", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)
    ground_velocity: list[within(-MAX_AIRSPEED, MAX_AIRSPEED)] = key(
        [0.0, 0.0, 0.0], "m/s", "initial ground velocity, body axes (each within the model's airspeeds)",
        min_length=3, max_length=3)


class Ground(Strict):
    altitude: float = key(0.0, "m", "the ground's altitude: a flight that comes down to it ends there (the "
                          "missions take off from altitude 0)", ge=0, le=11000)
    landing_speed: float = key(
        1.0, "m/s", "the fastest descent a touchdown may have; faster is a crash (assumption: the 3-D mission's "
        "own 1 m/s landing speed, results.tex IV.C)", gt=0, le=5)


class MissionBase(Strict):
    """What every ``[mission]`` has: its kind, which selects its table (``MISSION_TABLES``), and its
    target."""

    kind: str = key(..., "", "`positioning` on a virtual circle, the paper's 3-D mission (`mission-3d`), `velocity` "
                    "tracking, `hold` a point, or a kind added with sim/blocks/reference.py::register_mission; "
                    "each kind has its own keys")
    target: list[within(-MAX_DISTANCE, MAX_DISTANCE)] = key(
        [0.0, 0.0, 50.0], "m", "north, east, altitude of the target (positioning, hold) or the start (velocity); "
        "within 100 km, the altitude within the troposphere", min_length=3, max_length=3)


class Positioning(MissionBase):
    """``kind = "positioning"``: the virtual circle around the target, computed in flight (results.tex IV.A)."""

    kind: Literal["positioning"] = key(..., "", "positioning")
    radius: float = key(2.5, "m", "positioning: radius of the virtual circle", ge=0, le=1000)


class SampledMission(MissionBase):
    """A reference sampled before the flight and flown with a heading law (``sim/blocks/reference.py``):
    the 3-D mission, velocity tracking, a hold, a registered kind (``kind`` any of
    ``register_mission``'s)."""

    heading: Literal["path", "crab", "least-crab", "auto"] = key(
        "path", "", "sampled missions' heading law in cruise: 'path', the nose on the path (the paper's); "
        "'crab', the nose along the reference air velocity in the mean wind (zero sideslip in a steady wind); "
        "'least-crab', the nose on the path unless the sideslip's side force would pass sideslip_force_share "
        "of the Fy limit, then turned into the wind just enough; 'auto', least-crab under the paper's fixed "
        "limits and crab on the actuators' own reach (actuator mode, or actuation.limits = 'actuators'), whose "
        "Fy comes from the rudders alone and vanishes at low airspeed")
    sideslip_force_share: float = key(
        0.5, "1", "least-crab: the share of the Fy limit the steady sideslip may take (assumption: the other "
        "half is left to the gusts and the turns)", gt=0, le=1)


class Mission3D(SampledMission):
    """``kind = "mission-3d"``: the paper's take-off, climb, ovals and landing (results.tex IV.C)."""

    kind: Literal["mission-3d"] = key(..., "", "mission-3d")
    turn_radius: float = key(100.0, "m", "the 3-D mission's turns (the paper's figure: about 100 m)", gt=0, le=10000)
    partial: bool = key(False, "", "3-D mission: allow a duration shorter than the mission (the run is its "
                        "beginning; by default a shorter duration is refused)")


class VelocityTracking(SampledMission):
    """``kind = "velocity"``: a straight line from the target at a constant ground velocity."""

    kind: Literal["velocity"] = key(..., "", "velocity")
    velocity: list[within(-MAX_WIND, MAX_WIND)] = key(
        [5.0, 0.0, 0.0], "m/s", "velocity tracking: the reference ground velocity (NED; each within 20 m/s)",
        min_length=3, max_length=3)


class Hold(SampledMission):
    """``kind = "hold"``: the target held at a heading."""

    kind: Literal["hold"] = key(..., "", "hold")
    heading_deg: float = key(0.0, "deg", "hold: the reference heading", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)


MISSION_TABLES = {"positioning": Positioning, "mission-3d": Mission3D, "velocity": VelocityTracking, "hold": Hold}
# mission.kind -> its table; a kind added with register_mission has the keys of SampledMission


def mission_table(value):
    """The ``[mission]`` table ``value`` validated by its kind's table (``MISSION_TABLES``;
    ``SampledMission`` for a registered kind): a key of another kind is refused by name."""
    if not isinstance(value, dict):
        return value
    kind = value.get("kind")
    if kind not in mission_kinds():
        raise _at_key("kind", kind, f"expected one of {', '.join(repr(k) for k in mission_kinds())}")
    table = MISSION_TABLES.get(kind, SampledMission)
    for name in value:
        if name not in table.model_fields:
            owners = [k for k, t in MISSION_TABLES.items() if name in t.model_fields]
            if owners:
                raise _at_key(name, value[name], f"not a key of a {kind!r} mission (a key of {', '.join(owners)}); "
                              "to change a scenario's kind, give its whole table: --set 'mission={kind=...}'")
    return table.model_validate(value)


def _at_key(name: str, value, message: str) -> ValidationError:
    """A validation error of the key ``name`` of the table being validated."""
    return ValidationError.from_exception_data("mission", [
        {"type": PydanticCustomError("mission_key", message), "loc": (name,), "input": value}])


Mission = SerializeAsAny[Annotated[MissionBase, BeforeValidator(mission_table)]]  # dumped with its kind's keys


class Shift(Strict):
    time: float = key(..., "s", "when the wind shift starts", ge=0, le=MAX_DURATION)
    speed: float = key(..., "m/s", "the mean wind after the shift", ge=0, le=MAX_WIND)
    from_deg: float = key(..., "deg", "direction the wind blows from after the shift", ge=-MAX_ANGLE_DEG,
                          le=MAX_ANGLE_DEG)
    duration: float = key(0.0, "s", "the shift's ramp (0: a step)", ge=0, le=MAX_DURATION)
    form: Literal["air-mass", "frozen"] = key(
        "air-mass", "", "how the shift acts (docs/model.md, gust forms): 'air-mass', the wind changes in time "
        "everywhere, so the air mass accelerates as a whole (pressure-gradient push); 'frozen', a wind front the "
        "airship flies through (its ground momentum is kept)")


class Turbulence(Strict):
    sigma: float = key(..., "m/s", "horizontal intensity (the paper's standard deviation); vertical from the "
                       "MIL-F-8785C ratio; at most 5 m/s, beyond the standard's severe low-altitude intensities",
                       ge=0, le=5.0)
    altitude: float = key(50.0, "m", "for the MIL-F-8785C scale lengths (its low-altitude forms hold below "
                          "1000 ft)", gt=0, le=304.8)
    convection_speed: float = key(0.0, "m/s", "0: the gust field is convected at the airspeed of the reference "
                                  "motion, |v_d - v_w| (MIL-F-8785C, Taylor), floored at 2 m/s for hover",
                                  ge=0, le=2 * MAX_WIND)


class Wind(WithAdded):
    """``[wind]``; a wind model added with ``wind/registry.py::register_wind_model`` flies with its
    ``[wind.NAME]`` table."""

    added_what, registered_by = "wind model", "airshipsim.wind.registry.register_wind_model"
    speed: float = key(0.0, "m/s", "mean wind speed", ge=0, le=MAX_WIND)
    from_deg: float = key(0.0, "deg", "direction the mean wind blows from", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)
    shift: Shift | None = None
    turbulence: Turbulence | None = None

    @classmethod
    def added_tables(cls):
        return {name: model.table for name, model in WIND_MODELS.items()}


class Sensors(WithAdded):
    """``[sensors]``; a sensor added with ``sensors/registry.py::register_sensor`` flies with its
    ``[sensors.NAME]`` table (measured sensing)."""

    added_what, registered_by = "sensor", "airshipsim.sensors.registry.register_sensor"
    removed_keys: ClassVar[dict[str, str]] = {
        "pitot_rate": "the air data is sampled every step and the wind filter updates at each GPS fix "
                      "(sensors.gps_rate)"}
    gps_rate: float = key(4.0, "Hz", "GPS fixes (physics.md 4; from one in 100 s to 1000 a second)", ge=MIN_RATE,
                          le=MAX_RATE)
    gps_position_noise: float = key(0.3, "m", "GPS position noise, standard deviation per axis (at most 100 m)",
                                    ge=0, le=100)
    gps_velocity_noise: float = key(0.1, "m/s", "GPS velocity noise, standard deviation per axis (at most 10 m/s)",
                                    ge=0, le=10)
    pitot_noise: float = key(0.1, "m/s", "Pitot noise (also the air-data probe's, per axis; at most 10 m/s)", ge=0,
                             le=10)
    air_data: bool = key(True, "", "a three-axis air-data probe gives the law v_a (the paper's x) and the "
                         "estimator every wind component; false: Pitot only, v_a = S (v_g - w_hat)")
    attitude_noise_deg: float = key(0.2, "deg", "attitude noise, standard deviation per axis (at most 30 deg)", ge=0,
                                    le=30)
    gyro_noise: float = key(0.005, "rad/s", "gyro noise, standard deviation per axis (at most 1 rad/s)", ge=0, le=1)
    barometer: Barometer | None = None

    @classmethod
    def added_tables(cls):
        return {name: model.table for name, model in SENSORS.items()}

    @model_validator(mode="after")
    def _added_sensors_name_new_variables(self):
        taken = {v.name for v in RESULT_VARIABLES}
        for name in self.added:
            if name in taken:
                raise ValueError(f"sensor {name!r} would be a result variable the result already has: register "
                                 f"it by another name")
        return self


class Estimator(WithAdded):
    """``[estimator]``; a navigation estimator added with ``estimators/registry.py::register_navigation``
    may have its ``[estimator.NAME]`` table."""

    added_what, registered_by = "navigation estimator", "airshipsim.estimators.registry.register_navigation"
    removed_keys: ClassVar[dict[str, str]] = {
        "q_air_data": "the wind filter takes the gusts' rates from [wind.turbulence]; estimator.q_horizontal "
                      "and q_vertical add the mean wind's drift"}
    q_horizontal: float = key(1e-3, "(m/s)^2/s", "random walk of the horizontal mean wind, beyond the turbulence's "
                              "own rates, which the filter takes from [wind.turbulence] (an assumption: 0.3 m/s of "
                              "drift in 100 s)", gt=0, le=100)
    q_vertical: float = key(1e-3, "(m/s)^2/s", "random walk of the vertical mean wind, beyond the turbulence's",
                            gt=0, le=100)
    r_vertical: float = key(0.25, "(m/s)^2", "variance of the vertical pseudo-measurement (Pitot only)", gt=0,
                            le=400)
    initial_sigma: float = key(0.5, "m/s", "initial standard deviation of the estimate beyond the gusts' (a start "
                               "from the mean wind adds their variances; at most 20 m/s)", gt=0, le=MAX_WIND)
    initial: Literal["mean-wind", "zero"] = key(
        "mean-wind", "", "start from the mean wind (converged during a pre-flight hover) or from 0")
    navigation: str = key(
        "dead-reckoning", "", "the position the law sees: the last GPS fix advanced at its velocity "
        "('dead-reckoning'), or with its Down fused with a barometer's in a Kalman filter ('gps-barometer', needs "
        "[sensors.barometer]; sim/blocks/navigation.py), or an estimator added with "
        "estimators/registry.py::register_navigation")

    @field_validator("navigation")
    @classmethod
    def _a_known_navigation(cls, name):
        if name not in navigation_kinds():
            raise ValueError(f"expected one of {', '.join(repr(k) for k in navigation_kinds())}")
        return name

    @classmethod
    def added_tables(cls):
        return {name: estimator.table for name, estimator in NAVIGATORS.items()}


class Actuation(Strict):
    mode: Literal["wrench", "actuator"] = key("wrench", "", "the law's wrench acts directly (limits, lag), or is "
                                              "allocated to the ten actuators")
    thrust_grouping: Literal["collective", "longitudinal", "lateral", "independent"] = key(
        "independent", "", "actuator mode: how the four thrusters are grouped in the allocation (the thrusters "
        "of a group are commanded alike)")
    saturation: Literal["attitude-priority", "per-axis"] = key(
        "attitude-priority", "", "wrench mode: 'per-axis' clips each axis (the paper); 'attitude-priority' also "
        "takes off the moments the part the mass matrix couples to the force lost, so that a saturated force "
        "does not tip the airship (sim/blocks/actuation.py::attitude_priority)")
    limits: Literal["paper", "actuators"] = key(
        "paper", "", "wrench mode: the wrench limits are the paper's fixed ones ('paper'), or what the "
        "actuators can give each axis at the measured airspeed and rates ('actuators': `airshipsim airship "
        "--envelope`); in actuator mode the law's wrench is always bounded by the actuators' reach")

    @property
    def on_actuators(self) -> bool:
        """The wrench is bounded by the actuators' reach (actuator mode, or wrench mode with
        ``limits = "actuators"``) rather than by the paper's fixed limits."""
        return self.mode == "actuator" or self.limits == "actuators"

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data):
        if isinstance(data, dict) and "thrust_configuration" in data:
            raise ValueError("'thrust_configuration' is now 'thrust_grouping' (the same values): 'config' names the "
                             "preset, [configuration] its settings, and the thrusters are grouped")
        return data


class ResolvedConfiguration(Strict):
    """The configuration a run flies: every key of ``Configuration`` set, from the preset of
    ``config`` and the scenario's own keys."""

    control: Literal["continuous", "sampled"]
    sensing: Literal["ideal", "measured"]
    saturation: bool
    lag: bool
    switching: Literal["sign", "sat", "none"]
    estimator: bool

    @model_validator(mode="after")
    def _continuous_sees_the_truth(self):
        if self.control == "continuous" and self.sensing != "ideal":
            raise ValueError("continuous control needs sensing = 'ideal' (the law sees the true state at every "
                             "RK4 stage)")
        return self


class Scenario(Strict):
    name: str = key(..., "", "the scenario's name")
    description: str = key("", "", "what it flies")
    config: Literal["ideal", "actual"] = key("actual", "", "the paper's configuration preset ([configuration] "
                                             "keys win over it)")
    simulation: Simulation
    initial: Initial = Initial()
    ground: Ground = Ground()
    mission: Mission
    wind: Wind = Wind()
    controller: Controller = Controller()
    configuration: Configuration = Configuration()
    sensors: Sensors = Sensors()
    estimator: Estimator = Estimator()
    actuation: Actuation = Actuation()
    airship: str | None = key(None, "", "airship parameter file (default NOAMAY)")
    airship_changes: dict[str, float | list[float]] = Field(
        default_factory=dict, description="dotted keys of the airship file and their new values, e.g. "
        "{'aerodynamics.munk_efficiency' = 0.3} (model/airship.py::load_airship)", json_schema_extra={"unit": ""})

    @model_validator(mode="after")
    def _starts_above_the_ground(self):
        if self.initial.altitude < self.ground.altitude:
            raise ValueError(f"initial.altitude = {self.initial.altitude:g} m is below ground.altitude = "
                             f"{self.ground.altitude:g} m: the flight would start underground")
        return self

    @model_validator(mode="after")
    def _navigation_has_its_sensors(self):
        if self.estimator.navigation == "gps-barometer" and self.sensors.barometer is None:
            raise ValueError("estimator.navigation = 'gps-barometer' needs a barometer: a [sensors.barometer] table")
        return self

    def resolved_configuration(self) -> "ResolvedConfiguration":
        """The preset of ``config`` with the scenario's own ``[configuration]`` keys on top, typed
        and checked (``ResolvedConfiguration``)."""
        resolved = dict(CONFIG_PRESETS[self.config])
        resolved.update({k: v for k, v in self.configuration.model_dump().items() if v is not None})
        try:
            return ResolvedConfiguration.model_validate(resolved)
        except ValidationError as exc:
            raise InputError(f"scenario {self.name}: key 'configuration.control': "
                             f"{exc.errors()[0]['msg'].removeprefix('Value error, ')}") from None


ScenarioLike = str | os.PathLike | Scenario  # a bundled scenario's name, a TOML file or a Scenario


def bundled_scenarios() -> dict[str, Path]:
    folder = resources.files("airshipsim") / "scenarios"
    return {Path(str(p)).stem: Path(str(p)) for p in folder.iterdir() if str(p).endswith(".toml")}


def parse_value(text: str):
    """A ``--set`` value: TOML syntax (numbers, booleans, arrays, quoted strings), else a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def resolve_scenario(scenario, config=None, seed=None, overrides=None) -> Scenario:
    """A bundled name, TOML path or ``Scenario`` with ``config``, ``seed`` and ``__``-keyed overrides."""
    if not isinstance(scenario, (str, os.PathLike, Scenario)):
        raise TypeError(f"scenario: expected a bundled scenario's name, a TOML path or a Scenario, got {scenario!r} "
                        f"({type(scenario).__name__})")
    dotted = {key.replace("__", "."): plain(value) for key, value in (overrides or {}).items()}
    if config is not None:
        dotted["config"] = config
    if seed is not None:
        dotted["simulation.seed"] = integer("seed", seed)
    if isinstance(scenario, Scenario):
        data = apply_overrides(scenario.model_dump(exclude_none=True), dotted, scenario.name)
        return validate(Scenario, data, scenario.name)
    return load_scenario(scenario, dotted)


def apply_overrides(data: dict, overrides: dict, source) -> dict:
    """Set each dotted key of ``overrides`` in the nested ``data`` (tables created as needed; an
    integer part indexes a list: ``controller.model_error.cg_offset.2``)."""
    for dotted, value in overrides.items():
        node = data
        parts = dotted.split(".")
        for part in parts[:-1]:
            if isinstance(node, list):
                node = _entry(node, part, dotted, value, source)
                continue
            child = node.setdefault(part, {})
            if not isinstance(child, (dict, list)):
                raise InputError(f"--set {dotted}={value!r} (over {source}): '{part}' is a value, not a table")
            node = child
        if isinstance(node, list):
            _entry(node, parts[-1], dotted, value, source)
            node[int(parts[-1])] = value
        else:
            node[parts[-1]] = value
    return data


def _entry(items: list, part: str, key: str, value, source):
    """The entry ``part`` (an index) of a list, or an error naming the key."""
    if not part.isdigit() or int(part) >= len(items):
        raise InputError(f"--set {key}={value!r} (over {source}): '{part}' is not an index of a list of "
                         f"{len(items)} entries")
    return items[int(part)]


def load_scenario(name_or_path: str | os.PathLike, overrides: dict | None = None) -> Scenario:
    """The validated scenario of a bundled name or a TOML file.

    Parameters
    ----------
    name_or_path : str or path
        A bundled scenario's name (``airshipsim scenarios``) or a TOML file.
    overrides : dict, optional
        Keys by their dotted path over the file's: ``{"wind.speed": 3.0}``.

    Returns
    -------
    Scenario
        The typed scenario (docs/scenarios.md).
    """
    bundled = bundled_scenarios()
    path = bundled.get(str(name_or_path), Path(name_or_path))
    if str(name_or_path) not in bundled and not path.exists():
        raise InputError(f"{name_or_path}: no such scenario file, and not a bundled scenario "
                         f"(bundled: {', '.join(sorted(bundled))})")
    data = apply_overrides(read_toml(path), overrides or {}, path)
    airship = data.get("airship")
    if isinstance(airship, str) and not Path(airship).is_absolute() and (path.parent / airship).exists():
        data["airship"] = str(path.parent / airship)  # a relative airship file lies beside the scenario file
    return validate(Scenario, data, path, overrides)


def scenario_toml(scenario: Scenario) -> str:
    """The fully resolved scenario as TOML text (enough to rerun it)."""
    data = scenario.model_dump(exclude_none=True)
    data["configuration"] = scenario.resolved_configuration().model_dump()
    return dump_toml(data)


def _toml_key(key: str) -> str:
    """A bare key, or a quoted one where it holds anything else (``"mass.component.2.position"``)."""
    return key if key and all(c.isalnum() or c in "_-" for c in key) else json.dumps(key)


def dump_toml(data: dict, prefix: str = "") -> str:
    """``data`` (nested dicts of TOML values) as TOML text."""
    scalars, tables = [], []
    for name, value in data.items():
        if isinstance(value, dict):
            tables.append((name, value))
        else:
            scalars.append(f"{_toml_key(name)} = {_toml_value(value)}")
    text = "\n".join(scalars)
    for name, value in tables:
        name = f"{prefix}{_toml_key(name)}"
        text += f"\n\n[{name}]\n" + dump_toml(value, name + ".")
    return text.strip() + "\n" if not prefix else text.strip()


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{_toml_key(k)} = {_toml_value(v)}" for k, v in value.items()) + " }"
    return json.dumps(str(value))  # a JSON string is a valid TOML basic string


def _bounds_text(metadata) -> str:
    """Bounds of a number as text (``0 <= x <= 5``)."""
    bounds = {}
    for item in metadata:
        for attr, symbol in (("ge", ">="), ("gt", ">"), ("le", "<="), ("lt", "<")):
            if getattr(item, attr, None) is not None:
                bounds[symbol] = getattr(item, attr)
    low = next((f"{bounds[s]:g} {'<=' if s == '>=' else '<'} " for s in (">=", ">") if s in bounds), "")
    high = next((f" {s} {bounds[s]:g}" for s in ("<=", "<") if s in bounds), "")
    return f"{low}x{high}" if low or high else ""


def _range(info) -> str:
    """The constraints of a field as text (``0 <= x <= 5``, ``3 values``, ``3 values, each 0 <= x <= 30``)."""
    length = []
    for item in info.metadata:
        for attr in ("min_length", "max_length"):
            if getattr(item, attr, None) is not None:
                length.append(getattr(item, attr))
    text = _bounds_text(info.metadata)
    if length:
        if len(length) == 2:
            count = f"{length[0]} values" if length[0] == length[1] else f"{length[0]} to {length[1]} values"
        else:
            count = f"at least {length[0]} values"
        entries = [_bounds_text([c for m in getattr(a, "__metadata__", ()) for c in (*getattr(m, "metadata", ()), m)])
                   for a in typing.get_args(info.annotation)]
        each = next((f", each {e}" for e in entries if e), "")
        text = f"{text}, {count}{each}" if text else count + each
    return text


def _type_name(annotation) -> str:
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    if typing.get_origin(annotation) is Literal:
        return " \\| ".join(f"`{a}`" for a in typing.get_args(annotation))
    if typing.get_origin(annotation) in (typing.Union, types.UnionType) and len(args) == 1:
        return _type_name(args[0])
    return getattr(annotation, "__name__", str(annotation)).replace("|", "\\|")


def _nested_model(annotation):
    for candidate in (annotation, *typing.get_args(annotation)):
        if isinstance(candidate, type) and issubclass(candidate, BaseModel):
            return candidate
    return None


def scenario_key_rows(model=None, prefix: str = "") -> list[dict]:
    """Every scenario key (dotted) with its type, unit, default, range and meaning, the tables of
    the blocks registered now among them (``WithAdded``: the baselines' gains tables)."""
    rows = []
    model = model or Scenario
    for name, info in model.model_fields.items():
        nested = _nested_model(info.annotation)
        if nested is MissionBase:  # one table per kind: their keys, each once
            kinds = [scenario_key_rows(table, f"{prefix}{name}.") for table in (MissionBase, *MISSION_TABLES.values())]
            keys = {}
            for row in (row for table_rows in kinds for row in table_rows):
                keys.setdefault(row["key"], row)
            rows.extend(keys.values())
            continue
        if nested is not None:
            rows.extend(scenario_key_rows(nested, f"{prefix}{name}."))
            continue
        default = "required" if info.is_required() else repr(info.get_default(call_default_factory=True))
        extra = info.json_schema_extra or {}
        rows.append({"key": f"{prefix}{name}", "type": _type_name(info.annotation), "unit": extra.get("unit", ""),
                     "default": default, "range": _range(info), "meaning": info.description or ""})
    for name, table in (model.added_tables() if issubclass(model, WithAdded) else {}).items():
        rows.extend(scenario_key_rows(table, f"{prefix}{name}."))
    return rows


def scenario_keys_markdown() -> str:
    """docs/scenarios.md: the bundled scenarios and every key (generated; a test keeps the file equal)."""
    lines = ["# Scenario keys", "",
             "Generated from the typed schema (`src/airshipsim/sim/scenario.py`) by "
             "`python -m airshipsim.sim.scenario > docs/scenarios.md`; `tests/test_scenario_docs.py` keeps this "
             "file equal to it. `airshipsim scenarios --show NAME` prints a bundled scenario fully resolved, a "
             "template to copy; any key can be set on the command line with `--set KEY=VALUE` (an integer part "
             "indexes a list: `controller.model_error.cg_offset.2`).", "",
             "Optional tables (`wind.shift`, `wind.turbulence`, `sensors.barometer`) exist only when the scenario "
             "gives them. A block added from outside the package has its table under its registered name, "
             "`[sensors.NAME]`, `[estimator.NAME]` or `[wind.NAME]`, with the keys of its own table "
             "(docs/architecture.md, blocks added from outside). The `[mission]` keys are those of its kind: "
             + "; ".join(f"`{kind}`: " + ", ".join(k for k in table.model_fields if k != "kind")
                         for kind, table in MISSION_TABLES.items())
             + "; a kind added with `register_mission`: " + ", ".join(k for k in SampledMission.model_fields if k != "kind")
             + "; a key of another kind is refused, so a scenario's kind is changed with its whole table: "
             "`--set 'mission={kind=\"hold\", target=[0, 0, 50]}'` (`mission={...}` from Python). The "
             "`[configuration]` keys default to the preset of `config`: " + "; ".join(
                 f"`{name}`: " + ", ".join(f"{k} = {v}" for k, v in preset.items())
                 for name, preset in CONFIG_PRESETS.items()) + ".", "",
             "| key | type | unit | default | range | meaning |", "| --- | --- | --- | --- | --- | --- |"]
    for row in scenario_key_rows():
        cells = [f"`{row['key']}`", row["type"], row["unit"], f"`{row['default']}`", row["range"],
                 row["meaning"].replace("|", "\\|")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(scenario_keys_markdown(), end="")
