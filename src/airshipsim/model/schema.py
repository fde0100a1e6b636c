"""Schema of an airship parameter file (see ``airships/noamay.toml``).

Every numeric entry is a table ``{ value, unit, source }`` so that each default says where it
comes from; the loader refuses a value without a source, in another unit than the code's
(``EXPECTED_UNITS``), outside its physical range (``RANGES``) or breaking a relation between
entries (``relation_errors``, ``balance_errors``), each with its reason.
"""

import math
from typing import Literal

from pydantic import Field, field_validator

from airshipsim.io.tables import Strict
from airshipsim.model.ranges import MAX_AIRSPEED, MAX_ALTITUDE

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


# The physical range of each entry (low, high, reason), checked after the types and units and before
# anything is derived; every bound holds for any airship the model describes, not only NOAMAY.
RANGES = {
    "hull.length": (0.5, 300.0, "from a model airship to beyond the largest ever built (the Hindenburg, 245 m)"),
    "hull.diameter": (0.05, 60.0, "the Hindenburg's 41 m with margin"),
    "hull.volume": (0.01, 3.0e5, "the Hindenburg's 200 000 m^3 with margin"),
    "environment.reference_altitude": (-430.0, MAX_ALTITUDE, "the Dead Sea shore to the top of the ISA "
                                       "troposphere, the atmosphere model's reach"),
    "environment.temperature_offset": (-50.0, 50.0, "ISA deviations on Earth stay within +-40 K"),
    "environment.gravity": (9.76, 9.84, "Earth's gravity from the equator to the poles, sea level to 11 km: "
                            "the atmosphere and the buoyancy are Earth's ISA"),
    "aerodynamics.appendage_drag_factor": (1.0, 3.0, "appendages add to the hull's drag, at most twice it "
                                           "(physics.md 1.4(c): 50-150 %)"),
    "aerodynamics.drag_reference_speed": (0.1, MAX_AIRSPEED, "an airspeed the aerodynamics are built for"),
    "aerodynamics.crossflow_drag_coefficient": (0.05, 2.0, "a circular cylinder's is 1.2 (Hoerner)"),
    "aerodynamics.air_viscosity": (1.3e-5, 2.0e-5, "air's dynamic viscosity from -60 to +50 C (Sutherland)"),
    "tail.fin_aspect_ratio": (0.1, 10.0, "from a strake to a sailplane's wing"),
    "tail.fin_crossflow_drag_coefficient": (0.05, 2.0, "a flat plate's normal drag is 1.2 to 2 (Hoerner)"),
    "tail.max_deflection": (0.1, 45.0, "beyond 45 deg a control surface is stalled, where the linear flap model "
                            "does not reach"),
    "thrusters.max_thrust": (0.01, 1.0e4, "N: a thruster of an airship of at most 300 m"),
    "thrusters.tilt_min": (-180.0, 180.0, "a tilt is an angle within one turn"),
    "thrusters.tilt_max": (-180.0, 180.0, "a tilt is an angle within one turn"),
    "thrusters.tilt_rate": (0.1, 3600.0, "from a slow servo to ten turns a second"),
    "actuators.time_constant": (0.01, 60.0, "a lag below 10 ms is none at the loop's rates; above a minute no "
                                "actuator of a flying vehicle"),
}


def _entries(spec: AirshipFile):
    """``(dotted key, Quantity)`` of every scalar entry of ``spec``."""
    for table in type(spec).model_fields:
        node = getattr(spec, table)
        if isinstance(node, Strict):
            for key in type(node).model_fields:
                entry = getattr(node, key)
                if isinstance(entry, Quantity):
                    yield f"{table}.{key}", entry


def range_errors(spec: AirshipFile) -> list[str]:
    """``key 'K': ...`` for every entry outside its physical range (``RANGES``)."""
    errors = []
    for key, entry in _entries(spec):
        if key in RANGES:
            low, high, reason = RANGES[key]
            if not low <= entry.value <= high:
                errors.append(f"key '{key}': {entry.value:g} {entry.unit}, expected {low:g} to {high:g} "
                              f"{entry.unit} ({reason})")
    return errors


def relation_errors(spec: AirshipFile) -> list[str]:
    """``key 'K': ...`` for every relation between entries that does not hold, each with its reason."""
    hull, errors = spec.hull, []
    a, length, diameter, volume = hull.length.value / 2, hull.length.value, hull.diameter.value, hull.volume.value
    ellipsoid = math.pi / 6 * length * diameter**2
    if not 0.5 <= volume / ellipsoid <= 1.5:
        errors.append(f"key 'hull.volume': {volume:g} m^3 on a hull of {length:g} m by {diameter:g} m, expected "
                      f"{0.5 * ellipsoid:.3g} to {1.5 * ellipsoid:.3g} m^3 (a body of revolution holds between the "
                      "double cone and the cylinder of its length and diameter)")
    if volume >= 4 / 3 * math.pi * a**3:
        errors.append(f"key 'hull.volume': {volume:g} m^3, expected less than the sphere of the hull's length "
                      f"{length:g} m ({4 / 3 * math.pi * a**3:.3g} m^3; the hull is a prolate body)")
    inside = {"aerodynamics.separation_station": spec.aerodynamics.separation_station.value,
              "tail.fin_arm": spec.tail.fin_arm.value}
    for key, station in inside.items():
        if not abs(station) < a:
            errors.append(f"key '{key}': {station:g} m, expected inside the hull's half-length {a:g} m")
    thrusters = spec.thrusters
    if not thrusters.tilt_min.value < thrusters.tilt_max.value:
        errors.append(f"key 'thrusters.tilt_min': {thrusters.tilt_min.value:g} deg, expected below tilt_max "
                      f"({thrusters.tilt_max.value:g} deg)")
    if not thrusters.tilt_hold_thrust.value < thrusters.max_thrust.value:
        errors.append(f"key 'thrusters.tilt_hold_thrust': {thrusters.tilt_hold_thrust.value:g} N, expected below "
                      f"max_thrust ({thrusters.max_thrust.value:g} N): below it a thruster holds its tilt")
    if not spec.tail.fin_area.value <= math.pi / 4 * length * diameter:
        errors.append(f"key 'tail.fin_area': {spec.tail.fin_area.value:g} m^2, expected at most the hull's side "
                      f"view ({math.pi / 4 * length * diameter:.3g} m^2)")
    points = [(f"thrusters.positions.{i}", p) for i, p in enumerate(thrusters.positions.value)]
    points += [(f"mass.component.{i}.position", c.position.value) for i, c in enumerate(spec.mass.component)]
    for key, (x, y, z) in points:
        if not (abs(x) <= a and math.hypot(y, z) <= diameter):
            errors.append(f"key '{key}': [{x:g}, {y:g}, {z:g}] m, expected on the airship: |x| at most "
                          f"{a:g} m, within {diameter:g} m of the hull's axis")
    return errors


def balance_errors(spec: AirshipFile, mass: float, cg, displaced_mass: float) -> list[str]:
    """``key 'K': ...`` if the airship cannot float as the paper's model has it: its centre of
    gravity (m, body axes from the centre of volume, z down) below the centre of buoyancy, and its
    weight less its buoyancy within what the four thrusters can hold.  ``mass`` (kg, with the
    helium) and ``displaced_mass`` (kg, the air of the hull's volume)."""
    errors = []
    if not cg[2] > 0:
        errors.append(f"key 'mass.component': the centre of gravity is at z = {cg[2]:.3g} m, expected below the "
                      "centre of buoyancy (z > 0, body axes down): above it the airship capsizes, and the model's "
                      "restoring moment has the wrong sign")
    gravity, thrust = spec.environment.gravity.value, 4 * spec.thrusters.max_thrust.value
    heaviness = (mass - displaced_mass) * gravity
    if abs(heaviness) > thrust:
        errors.append(f"key 'mass.component': weight less buoyancy {heaviness:.4g} N ({mass:.4g} kg against "
                      f"{displaced_mass:.4g} kg of displaced air), expected within the four thrusters' "
                      f"{thrust:g} N: the airship could not hold its altitude")
    return errors
