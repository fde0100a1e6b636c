"""Scenario files: what to fly, in which wind, with which controller and configuration.

A scenario is a TOML file (or the name of a bundled one, ``airshipsim scenarios``) validated
here; every key can be overridden by its dotted path (``--set wind.speed=3``).  The two
configurations of the paper are presets of the ``[configuration]`` table:

* ``ideal``: pure sign switching, no saturation, no lag, true state and wind, the law evaluated
  in continuous time;
* ``actual``: ``sat`` smoothing, the force limits, the 0.5 s lag, sensors and the Kalman wind
  estimator, the law sampled at the step rate.

Keys given in the scenario's own ``[configuration]`` table win over the preset.

This module composes the tables: each block owns its own, in its module (``[mission]`` in
``sim/blocks/reference.py``, ``[sensors]`` in ``sim/blocks/sensors.py``, ``[estimator]`` in
``sim/blocks/estimator.py``, ``[actuation]`` in ``sim/blocks/actuation.py``, ``[wind]`` in
``wind/tables.py``, ``[controller]`` in ``control/tables.py``); the flight's own tables
(``[simulation]``, ``[initial]``, ``[ground]``, ``[configuration]``) are here.
"""

import json
import os
import tomllib
import types
import typing
from importlib import resources
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, Field, ValidationError, model_validator

from airshipsim.control.tables import Controller
from airshipsim.io.errors import InputError, read_toml, validate
from airshipsim.io.tables import Strict, WithAdded, integer, key, plain, within
from airshipsim.model.ranges import (
    MAX_AIRSPEED,
    MAX_ALTITUDE,
    MAX_ANGLE_DEG,
    MAX_DISTANCE,
    MAX_DURATION,
    MAX_SEED,
    MIN_DT,
)
from airshipsim.sim.blocks.actuation import Actuation
from airshipsim.sim.blocks.estimator import Estimator
from airshipsim.sim.blocks.ground import Ground
from airshipsim.sim.blocks.reference import MISSION_TABLES, Mission, MissionBase, SampledMission
from airshipsim.sim.blocks.sensors import Sensors
from airshipsim.wind.tables import Wind

CONFIG_PRESETS = {
    "ideal": dict(control="continuous", sensing="ideal", saturation=False, lag=False, switching="sign",
                  estimator=False),
    "actual": dict(control="sampled", sensing="measured", saturation=True, lag=True, switching="sat",
                   estimator=True),
}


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
