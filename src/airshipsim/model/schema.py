"""Schema of an airship parameter file (see ``airships/noamay.toml``).

Every numeric entry is a table ``{ value, unit, source }`` so that each default says where it
comes from; the loader refuses a value without a source.
"""

from typing import Literal

from pydantic import Field, field_validator

from airshipsim.io.tables import Strict

# The unit the code expects for every entry (list indices as ``*``): a file in other units is refused.
EXPECTED_UNITS = {
    "hull.length": "m", "hull.diameter": "m", "hull.volume": "m^3",
    "environment.reference_altitude": "m", "environment.temperature_offset": "K", "environment.gravity": "m/s^2",
    "mass.component.*.mass": "kg", "mass.component.*.position": "m",
    "aerodynamics.appendage_drag_factor": "1", "aerodynamics.drag_reference_speed": "m/s",
    "aerodynamics.crossflow_drag_coefficient": "1", "aerodynamics.separation_station": "m",
    "aerodynamics.munk_efficiency": "1", "aerodynamics.air_viscosity": "Pa s",
    "tail.fin_area": "m^2", "tail.fin_aspect_ratio": "1", "tail.fin_arm": "m", "tail.fin_efficiency": "1",
    "tail.flap_effectiveness": "1", "tail.fin_crossflow_drag_coefficient": "1", "tail.max_deflection": "deg",
    "thrusters.positions": "m", "thrusters.max_thrust": "N", "thrusters.tilt_min": "deg", "thrusters.tilt_max": "deg",
    "thrusters.tilt_hold_thrust": "N", "thrusters.tilt_rate": "deg/s", "actuators.time_constant": "s",
    "wrench_limits": "N, N, N, N m, N m, N m",
}


def unit_errors(data: dict, prefix: str = "") -> list[str]:
    """``key 'K.unit': ...`` for every entry of the raw file whose unit is not the expected one."""
    errors = []
    if isinstance(data, dict) and "unit" in data and "value" in data:
        pattern = ".".join("*" if part.isdigit() else part for part in prefix.split("."))
        expected = EXPECTED_UNITS.get(pattern)
        if expected is not None and data["unit"] != expected:
            errors.append(f"key '{prefix}.unit': {data['unit']!r}, but the code expects {expected!r}")
        return errors
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else []
    for key, value in items:
        errors += unit_errors(value, f"{prefix}.{key}" if prefix else str(key))
    return errors


class Quantity(Strict):
    """A number with its unit and the source it comes from."""

    value: float
    unit: str
    source: str = Field(min_length=3)


class Positive(Quantity):
    value: float = Field(gt=0)


class Fraction(Quantity):
    value: float = Field(gt=0, le=1)


class Vector3(Strict):
    value: list[float] = Field(min_length=3, max_length=3)
    unit: str
    source: str = Field(min_length=3)


class Positions(Strict):
    value: list[list[float]] = Field(min_length=4, max_length=4)
    unit: str
    source: str = Field(min_length=3)

    @field_validator("value")
    @classmethod
    def _three_coordinates(cls, rows):
        if any(len(row) != 3 for row in rows):
            raise ValueError("each thruster position needs three coordinates x, y, z")
        return rows


class Hull(Strict):
    length: Positive
    diameter: Positive
    volume: Positive


class Environment(Strict):
    reference_altitude: Quantity
    temperature_offset: Quantity
    gravity: Positive


class MassComponent(Strict):
    name: str
    shape: Literal["shell", "point", "thrusters"]
    mass: Positive
    position: Vector3


class Mass(Strict):
    component: list[MassComponent] = Field(min_length=1)


class Aerodynamics(Strict):
    appendage_drag_factor: Positive
    drag_reference_speed: Positive
    crossflow_drag_coefficient: Positive
    separation_station: Quantity
    munk_efficiency: Fraction
    air_viscosity: Positive


class Tail(Strict):
    layout: Literal["+"]
    fin_area: Positive
    fin_aspect_ratio: Positive
    fin_arm: Positive
    fin_efficiency: Fraction
    flap_effectiveness: Fraction
    fin_crossflow_drag_coefficient: Positive
    max_deflection: Positive


class Thrusters(Strict):
    positions: Positions
    max_thrust: Positive
    tilt_min: Quantity
    tilt_max: Quantity
    tilt_hold_thrust: Positive
    tilt_rate: Positive | None = None  # the tilt servos' rate limit; absent: none


class Actuators(Strict):
    time_constant: Positive


class WrenchLimits(Strict):
    value: list[float] = Field(min_length=6, max_length=6)
    unit: str
    source: str = Field(min_length=3)

    @field_validator("value")
    @classmethod
    def _positive(cls, limits):
        if any(limit <= 0 for limit in limits):
            raise ValueError("every wrench limit must be positive")
        return limits


class AirshipFile(Strict):
    name: str
    hull: Hull
    environment: Environment
    mass: Mass
    aerodynamics: Aerodynamics
    tail: Tail
    thrusters: Thrusters
    actuators: Actuators
    wrench_limits: WrenchLimits
