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
import tomllib
from importlib import resources
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from airshipsim.control.framework import PAPER_GAINS
from airshipsim.io.errors import InputError, read_toml, validate

CONFIG_PRESETS = {
    "ideal": dict(control="continuous", sensing="ideal", saturation=False, lag=False, switching="sign",
                  estimator=False),
    "actual": dict(control="sampled", sensing="measured", saturation=True, lag=True, switching="sat",
                   estimator=True),
}


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


def _seven(value):
    """A scalar gain becomes seven equal diagonal entries."""
    if isinstance(value, (int, float)):
        return [float(value)] * 7
    return value


class ModelError(Strict):
    """What the law's model gets wrong (0 and 1: the exact model); see
    :func:`airshipsim.model.airship.model_params`.  The framework's laws use this model; the LQR
    baseline is designed on it; the PID has none."""

    weighting_mass: float = Field(default=0.0, description="kg the law adds to m_w (buoyancy error)")
    aerodynamics_scale: float = Field(default=1.0, gt=0, le=10, description="factor on the law's F_a1")
    mass_scale: float = Field(default=1.0, gt=0, le=10, description="factor on the law's rigid-body mass (inertia only)")
    inertia_scale: float = Field(default=1.0, gt=0, le=10, description="factor on the law's inertia J_CV")
    added_mass_scale: float = Field(default=1.0, ge=0, le=10, description="factor on the law's added masses M_A")
    cg_offset: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3,
                                   description="m added to the law's centre of gravity (body x, y, z)")

    @field_validator("cg_offset")
    @classmethod
    def _within_the_hull(cls, value):
        if any(abs(v) > 5.0 for v in value):
            raise ValueError("a CG offset beyond 5 m is outside any airship of this kind")
        return value


class PIDGains(Strict):
    """The cascaded PID baseline's gains (baselines/pid.py); the defaults fly every bundled scenario."""

    position_gain: float = Field(default=0.2, ge=0, description="1/s, position error to velocity command")
    max_speed: float = Field(default=5.0, gt=0, description="m/s, horizontal velocity command limit")
    max_climb: float = Field(default=1.0, gt=0, description="m/s, vertical velocity command limit")
    velocity_gain: float = Field(default=40.0, ge=0, description="N s/m, velocity error to force")
    velocity_integral: float = Field(default=4.0, ge=0, description="N/m, integral of the velocity error")
    integral_limit: float = Field(default=30.0, ge=0, description="N, the integral term's bound (anti-windup)")
    attitude_gain: list[float] = Field(default_factory=lambda: [20.0, 200.0, 60.0], min_length=3, max_length=3,
                                       description="N m/rad on roll, pitch, yaw error")
    rate_gain: list[float] = Field(default_factory=lambda: [40.0, 400.0, 200.0], min_length=3, max_length=3,
                                   description="N m s/rad on p, q, r")


class LQRWeights(Strict):
    """The LQR baseline's schedule and Bryson weights (baselines/lqr.py)."""

    airspeeds: list[float] = Field(default_factory=lambda: [0.0, 2.0, 4.0, 6.0, 8.0], min_length=1,
                                   description="m/s, the trim airspeeds of the gain schedule")
    max_velocity_error: float = Field(default=1.0, gt=0, description="m/s, Bryson's largest velocity error")
    max_rate_error: float = Field(default=0.2, gt=0, description="rad/s")
    max_position_error: float = Field(default=5.0, gt=0, description="m")
    max_angle_error: float = Field(default=0.2, gt=0, description="rad")

    @field_validator("airspeeds")
    @classmethod
    def _non_negative(cls, value):
        if any(v < 0 for v in value):
            raise ValueError("trim airspeeds must be non-negative")
        return value


class Controller(Strict):
    K1: list[float] = Field(default_factory=lambda: list(PAPER_GAINS["K1"]), min_length=7, max_length=7)
    Lambda1: list[float] = Field(default_factory=lambda: list(PAPER_GAINS["Lambda1"]), min_length=7, max_length=7)
    Lambda2: list[float] = Field(default_factory=lambda: list(PAPER_GAINS["Lambda2"]), min_length=7, max_length=7)
    Lambda_s: list[float] = Field(default_factory=lambda: list(PAPER_GAINS["Lambda_s"]), min_length=7, max_length=7)
    epsilon: float = Field(default=PAPER_GAINS["epsilon"], gt=0)
    variable_gain: bool = False
    rho0: float = Field(default=PAPER_GAINS["rho0"], ge=0)
    reference_acceleration: bool = True
    model_error: ModelError = ModelError()
    pid: PIDGains = PIDGains()
    lqr: LQRWeights = LQRWeights()

    _broadcast = field_validator("K1", "Lambda1", "Lambda2", "Lambda_s", mode="before")(_seven)

    @field_validator("K1", "Lambda1", "Lambda2", "Lambda_s")
    @classmethod
    def _non_negative(cls, value):
        if any(v < 0 for v in value):
            raise ValueError("gains must be non-negative")
        return value


class Configuration(Strict):
    control: Literal["continuous", "sampled"] | None = None
    sensing: Literal["ideal", "measured"] | None = None
    saturation: bool | None = None
    lag: bool | None = None
    switching: Literal["sign", "sat", "none"] | None = None
    estimator: bool | None = None


class Simulation(Strict):
    duration: float = Field(gt=0)
    dt: float = Field(default=0.01, gt=0, le=0.1)
    seed: int = Field(default=1, ge=0)
    diagnostics: bool = Field(default=True, description="compute lyapunov and lyapunov_dot (about 0.25 us a step)")

    @model_validator(mode="after")
    def _at_least_one_step(self):
        if self.duration < self.dt:
            raise ValueError(f"duration {self.duration} s is shorter than one step (dt = {self.dt} s)")
        return self


class Initial(Strict):
    north: float = 0.0
    east: float = 0.0
    altitude: float = Field(default=50.0, ge=0, le=11000, description="m, within the ISA troposphere")
    roll_deg: float = 0.0
    pitch_deg: float = 0.0
    yaw_deg: float = 0.0
    ground_velocity: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3)


class Mission(Strict):
    kind: Literal["positioning", "mission-3d", "velocity", "hold"]
    target: list[float] = Field(default_factory=lambda: [0.0, 0.0, 50.0], min_length=3, max_length=3,
                                description="north, east (m), altitude (m)")
    radius: float = Field(default=2.5, ge=0)
    velocity: list[float] = Field(default_factory=lambda: [5.0, 0.0, 0.0], min_length=3, max_length=3)
    heading_deg: float = 0.0
    turn_radius: float = Field(default=100.0, gt=0, description="m, the 3-D mission's turns (the paper's "
                               "figure: about 100 m)")
    heading: Literal["path", "crab", "least-crab"] = Field(
        default="path", description="3-D mission heading in cruise: 'path', the nose on the path (the paper's); "
        "'crab', the nose along the reference air velocity in the mean wind (zero sideslip in a steady wind); "
        "'least-crab', the nose on the path unless the sideslip's side force would pass sideslip_force_share "
        "of the Fy limit, then turned into the wind just enough")
    partial: bool = Field(default=False, description="3-D mission: allow a duration shorter than the mission "
                          "(the run is its beginning; by default a shorter duration is refused)")
    sideslip_force_share: float = Field(
        default=0.5, gt=0, le=1, description="least-crab: the share of the Fy limit the steady sideslip may "
        "take (assumption: the other half is left to the gusts and the turns)")


MAX_WIND = 20.0  # m/s: the aerodynamic model is built for airspeeds of an 11 m airship (docs/model.md)


class Shift(Strict):
    time: float = Field(ge=0)
    speed: float = Field(ge=0, le=MAX_WIND)
    from_deg: float
    duration: float = Field(default=0.0, ge=0)
    form: Literal["air-mass", "frozen"] = Field(
        default="air-mass", description="how the shift acts (docs/model.md, gust forms): 'air-mass', the wind "
        "changes in time everywhere, so the air mass accelerates as a whole (pressure-gradient push); 'frozen', "
        "a wind front the airship flies through (its ground momentum is kept)")


class Turbulence(Strict):
    sigma: float = Field(ge=0, le=5.0, description="m/s, horizontal intensity (the paper's standard deviation); "
                         "vertical from the MIL-F-8785C ratio; at most 5 m/s, beyond the standard's severe "
                         "low-altitude intensities")
    altitude: float = Field(default=50.0, gt=0, le=304.8, description="m, for the MIL-F-8785C scale lengths (its "
                            "low-altitude forms hold below 1000 ft)")
    convection_speed: float = Field(default=0.0, ge=0, le=2 * MAX_WIND, description="m/s; 0: the gust field is convected at the "
                                    "airspeed of the reference motion, |v_d - v_w| (MIL-F-8785C, Taylor), floored "
                                    "at 2 m/s for hover")


class Wind(Strict):
    speed: float = Field(default=0.0, ge=0, le=MAX_WIND)
    from_deg: float = 0.0
    shift: Shift | None = None
    turbulence: Turbulence | None = None


class Sensors(Strict):
    gps_rate: float = Field(default=4.0, gt=0, description="Hz (physics.md 4)")
    gps_position_noise: float = Field(default=0.3, ge=0, description="m")
    gps_velocity_noise: float = Field(default=0.1, ge=0, description="m/s")
    pitot_rate: float = Field(default=18.0, gt=0, description="Hz")
    pitot_noise: float = Field(default=0.1, ge=0, description="m/s (also the air-data probe's, per axis)")
    air_data: bool = Field(default=True, description="a three-axis air-data probe gives the law v_a (the paper's "
                                                     "x) and the estimator every wind component; false: Pitot only, "
                                                     "v_a = S (v_g - w_hat)")
    attitude_noise_deg: float = Field(default=0.2, ge=0)
    gyro_noise: float = Field(default=0.005, ge=0, description="rad/s")


class Estimator(Strict):
    q_horizontal: float = Field(default=0.01, gt=0, description="(m/s)^2/s random walk")
    q_vertical: float = Field(default=0.01, gt=0)
    q_air_data: float = Field(default=0.5, gt=0, description="(m/s)^2/s on every axis with an air-data probe: "
                                                             "the filter then follows the turbulence")
    r_vertical: float = Field(default=0.25, gt=0, description="(m/s)^2")
    initial_sigma: float = Field(default=0.5, gt=0, description="m/s")
    initial: Literal["mean-wind", "zero"] = Field(
        default="mean-wind", description="start from the mean wind (converged during a pre-flight hover) or from 0")


class Actuation(Strict):
    mode: Literal["wrench", "actuator"] = "wrench"
    thrust_configuration: Literal["collective", "longitudinal", "lateral", "independent"] = "independent"
    saturation: Literal["attitude-priority", "per-axis"] = Field(
        default="attitude-priority", description="wrench mode: 'per-axis' clips each axis (the paper); "
        "'attitude-priority' also takes off the moments the part the mass matrix couples to the force "
        "lost, so that a saturated force does not tip the airship (closed_loop.attitude_priority)")


class Scenario(Strict):
    name: str
    description: str = ""
    config: Literal["ideal", "actual"] = "actual"
    simulation: Simulation
    initial: Initial = Initial()
    mission: Mission
    wind: Wind = Wind()
    controller: Controller = Controller()
    configuration: Configuration = Configuration()
    sensors: Sensors = Sensors()
    estimator: Estimator = Estimator()
    actuation: Actuation = Actuation()
    airship: str | None = Field(default=None, description="airship parameter file (default NOAMAY)")
    airship_changes: dict[str, float | list[float]] = Field(
        default_factory=dict, description="dotted keys of the airship file and their new values, e.g. "
        "{'aerodynamics.munk_efficiency' = 0.3} (model/airship.py::load_airship)")

    def resolved_configuration(self) -> dict:
        """The preset of ``config`` with the scenario's own ``[configuration]`` keys on top."""
        resolved = dict(CONFIG_PRESETS[self.config])
        resolved.update({k: v for k, v in self.configuration.model_dump().items() if v is not None})
        return resolved


def bundled_scenarios() -> dict[str, Path]:
    folder = resources.files("airshipsim") / "scenarios"
    return {Path(str(p)).stem: Path(str(p)) for p in folder.iterdir() if str(p).endswith(".toml")}


def parse_value(text: str):
    """A ``--set`` value: TOML syntax (numbers, booleans, arrays, quoted strings), else a string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_overrides(data: dict, overrides: dict, source) -> dict:
    """Set each dotted key of ``overrides`` in the nested ``data`` (tables created as needed; an
    integer part indexes a list: ``controller.model_error.cg_offset.2``)."""
    for key, value in overrides.items():
        node = data
        parts = key.split(".")
        for part in parts[:-1]:
            if isinstance(node, list):
                node = _entry(node, part, key, value, source)
                continue
            child = node.setdefault(part, {})
            if not isinstance(child, (dict, list)):
                raise InputError(f"--set {key}={value!r} (over {source}): '{part}' is a value, not a table")
            node = child
        if isinstance(node, list):
            _entry(node, parts[-1], key, value, source)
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


def load_scenario(name_or_path, overrides: dict | None = None) -> Scenario:
    """The validated scenario of a bundled name or a TOML path, with dotted-key overrides."""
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
    data["configuration"] = scenario.resolved_configuration()
    return dump_toml(data)


def _toml_key(key: str) -> str:
    """A bare key, or a quoted one where it holds anything else (``"mass.component.2.position"``)."""
    return key if key and all(c.isalnum() or c in "_-" for c in key) else json.dumps(key)


def dump_toml(data: dict, prefix: str = "") -> str:
    """``data`` (nested dicts of TOML values) as TOML text."""
    scalars, tables = [], []
    for key, value in data.items():
        if isinstance(value, dict):
            tables.append((key, value))
        else:
            scalars.append(f"{_toml_key(key)} = {_toml_value(value)}")
    text = "\n".join(scalars)
    for key, value in tables:
        name = f"{prefix}{_toml_key(key)}"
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
