"""The result of a flight: the compiled loop's record as a labelled ``xarray.Dataset``."""

import math
from enum import Enum

import numpy as np
import xarray as xr

from airshipsim.jit import block, kernel
from airshipsim.memory import arrays_in_one_block
from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES
from airshipsim.model.frames import earth_to_body, euler_from_quaternion
from airshipsim.model.inputs import MODES
from airshipsim.model.state import QUATERNION
from airshipsim.sensors.registry import SENSORS, reading_columns
from airshipsim.sim.record import CONVENTIONS, RESULT_VARIABLES, TIME_ATTRIBUTES, Variable, variable_attributes
from airshipsim.sim.scenario import scenario_toml
from airshipsim.version import __version__

ETA_NAMES = ("N", "E", "D", "q0", "q1", "q2", "q3")


def airspeed(X):
    """True airspeed ``V_t = |v_a|`` (m/s) of each state row of ``X`` (k, 13)."""
    return np.sqrt(X[:, 0] ** 2 + X[:, 1] ** 2 + X[:, 2] ** 2)


class ExitStatus(str, Enum):
    """How a run ended (the result's ``status`` attribute; ``message`` says more)."""

    COMPLETED = "completed"  # the scenario's duration was flown
    TOUCHED_DOWN = "touched down"  # came down to the ground no faster than the landing limit (sim/blocks/ground.py)
    CRASHED = "crashed"  # came down to the ground faster than that (message: time and speeds)
    DIVERGED = "diverged"  # the state left the plant's validity (message: time, variable, value)
    STOPPED = "stopped"  # a step-API caller stopped before the end

    @property
    def flown(self) -> bool:
        """The flight ended as planned: its duration flown, or a landing on the ground."""
        return self in (ExitStatus.COMPLETED, ExitStatus.TOUCHED_DOWN)


def exit_status(message: str) -> ExitStatus:
    """The status of a flight of the closed loop that ended with ``message``."""
    if message == "completed":
        return ExitStatus.COMPLETED
    for status in (ExitStatus.TOUCHED_DOWN, ExitStatus.CRASHED):
        if message.startswith(status.value):
            return status
    return ExitStatus.DIVERGED


def labelled_result(scenario, controller, airship, t, wind, rec, done, mode, message,
                    status: ExitStatus | None = None) -> xr.Dataset:
    """The record of a flight as an ``xarray.Dataset`` with units, names and attributes
    (``airshipsim.sim.record.RESULT_VARIABLES``, docs/results.md)."""
    added = sensor_variables(scenario, rec)
    data = result_variables(result_values(rec, done + 1, wind, added), rec, mode, (), added)
    attrs = {**run_attributes(scenario, controller, airship), "scenario": scenario_toml(scenario),
             "seed": scenario.simulation.seed, "status": (status or exit_status(message)).value, "message": message}
    return xr.Dataset(data, coords={**result_coords(t), **sensor_coords(added)}, attrs=attrs)


def stacked_result(scenario, controller, airship, t, winds, records, mode, label: str, labels: list,
                   messages: list, ends: list) -> xr.Dataset:
    """Members flown into the rows of one stacked record (each array ``(members, len(t), ...)``,
    as ``winds`` ``(members, len(t), 3)``), member ``i`` up to its row ``ends[i]``, as one
    ``xarray.Dataset`` on a ``member`` dimension labelled by the coordinate ``label``; ``status``
    and ``message`` are per member, the attributes those of every member (not the seed, nor the
    scenario's text).  Its variables are those ``labelled_result`` gives each member, computed
    once for them all, and NaN after a member's end."""
    leading = records.X.shape[:2]
    flat = type(records)(*[values.reshape(values.shape[0] * values.shape[1], *values.shape[2:]) for values in records])
    added = sensor_variables(scenario, flat)
    data = result_variables(result_values(flat, len(flat.X), winds.reshape(-1, 3), added), flat, mode, leading, added)
    for i, end in enumerate(ends):
        for variable in data.values():
            variable.values[i, end:] = np.nan
    coords = {**result_coords(t), **sensor_coords(added), label: ("member", labels)}
    stacked = xr.Dataset(data, coords=coords, attrs=run_attributes(scenario, controller, airship))
    return stacked.assign(status=("member", [exit_status(m).value for m in messages]), message=("member", messages))


def result_variables(values: dict, rec, mode: int, leading: tuple, added: dict) -> dict:
    """The result's variables kept for the record ``rec`` in the actuation ``mode``, and those of
    the ``added`` sensors (``sensor_variables``), from the ``values`` of ``result_values``; with
    ``leading = (members, rows)`` the rows of the members one after another, given a ``member``
    dimension."""
    kept = {"always": True, "diagnostics": len(rec.V) > 0, "actuator": mode == MODES["actuator"],
            "barometer": len(rec.baro_altitude) > 0}
    dims = ("member",) if leading else ()
    return {v.name: xr.Variable((*dims, "time", *v.dims), _rows(values[v.source], leading), variable_attributes(v))
            for v in (*(v for v in RESULT_VARIABLES if kept[v.kept]), *added)}


def sensor_variables(scenario, rec) -> dict[Variable, slice]:
    """The result variable of each sensor added with ``sensors/registry.py`` that flew (its
    readings are in ``rec.readings``), named after it, and its columns of the readings."""
    if len(rec.readings) == 0:
        return {}
    added = {}
    for name, where in reading_columns(scenario.sensors.added).items():  # names new to the result (Sensors)
        model = SENSORS[name]
        dims = (f"{name}_component",) if len(model.components) > 1 else ()
        added[Variable(name, dims, model.units, model.meaning, name, "added")] = where
    return added


def sensor_coords(added: dict) -> dict:
    """The coordinates of the added sensors' components (``sensor_variables``)."""
    return {v.dims[0]: list(SENSORS[v.name].components) for v in added if v.dims}


def _rows(values: np.ndarray, leading: tuple) -> np.ndarray:
    return values.reshape(*leading, *values.shape[1:]) if leading else values


def result_coords(t) -> dict:
    """The result's coordinates over the times ``t`` (s)."""
    return {"time": ("time", t, TIME_ATTRIBUTES), "axis": list(WRENCH_NAMES),
            "eta": list(ETA_NAMES), "ned": ["N", "E", "D"],
            "body": ["u_a", "v_a", "w_a", "p", "q", "r"], "actuators": list(ACTUATOR_NAMES)}


def run_attributes(scenario, controller, airship) -> dict:
    """The result's attributes that no seed changes (``reader_attributes`` among them)."""
    return {"Conventions": CONVENTIONS, "controller": controller, "config": scenario.config,
            "airshipsim_version": __version__,
            "scenario_name": scenario.name, "airship": airship.name,
            "wrench_limits": [float(v) for v in airship.params.wrench_max],
            "limits_flown": limits_flown(scenario), **reader_attributes(scenario)}


def limits_flown(scenario) -> str:
    """What bounded the flight's wrench: ``"paper"`` (the fixed ``wrench_limits``) or
    ``"actuators"`` (their reach at each step; ``wrench_limits`` is then only the reference the
    saturation metrics compare with)."""
    return "actuators" if scenario.actuation.on_actuators else "paper"


DERIVED = ("phi", "theta", "psi", "u_ground", "v_ground_body", "w_ground", "airspeed", "alpha", "beta", "psi_ref")


def result_values(rec, k, wind, added: dict) -> dict:
    """The values of every result variable's ``source`` for the first ``k`` rows of ``rec``:
    the record's own fields (by their names), the quantities derived from them (angles, ground
    velocity, air data; named apart from the record's fields, ``DERIVED``) and the readings of
    each ``added`` sensor (``sensor_variables``)."""
    values = {name: getattr(rec, name)[:k] for name in rec._fields}
    for v, where in added.items():
        values[v.source] = values["readings"][:, where] if v.dims else values["readings"][:, where.start]
    X = np.ascontiguousarray(values["X"])
    derived, values["v_ground"] = arrays_in_one_block([(len(DERIVED), len(X)), (len(X), 3)])  # in huge pages
    _derived_quantities(X, np.ascontiguousarray(values["eta_ref"]), np.ascontiguousarray(wind), np.empty((3, 3)),
                        np.empty(3), derived, values["v_ground"])
    values.update(zip(DERIVED, derived))
    values.update(zip(("p", "q", "r", "N", "E", "D"), X[:, 3:9].T))
    values.update(zip(("N_ref", "E_ref", "D_ref"), values["eta_ref"][:, 0:3].T))
    values["wind"] = wind
    values["pitot_innovation"], values["innovation_var"] = values["innovation"][:, 0], values["innovation"][:, 1]
    return values


@kernel
def _derived_quantities(X, eta_ref, wind, S, body, derived, ned):
    """The ``DERIVED`` rows of ``derived`` and the NED ground velocity ``ned`` (k, 3) of each
    state of ``X`` (k, 13) in the wind ``wind`` (k, 3) with the reference ``eta_ref`` (k, 7), in one
    pass: Euler angles (``euler_from_quaternion``), ground velocity
    (``_ground_velocity``), true airspeed ``V_t``, ``alpha = atan2(w_a, u_a)`` and
    ``beta = asin(v_a / V_t)`` (0 at rest), and the reference yaw (``S``, ``body``: work)."""
    for k in range(X.shape[0]):
        derived[0, k], derived[1, k], derived[2, k] = euler_from_quaternion(X[k, QUATERNION])
        _ground_velocity(X[k], wind[k], S, body, ned[k])
        for i in range(3):
            derived[3 + i, k] = body[i]
        u, v, w = X[k, 0], X[k, 1], X[k, 2]
        V_t = math.sqrt(u * u + v * v + w * w)
        derived[6, k], derived[7, k] = V_t, math.atan2(w, u)
        derived[8, k] = math.asin(v / V_t) if V_t > 0 else 0.0
        derived[9, k] = euler_from_quaternion(eta_ref[k, 3:7])[2]


def ground_velocities(X, wind):
    """Ground velocity in body axes ``v_a + S w`` and in NED ``S^T (v_a + S w)`` (m/s, two
    ``(k, 3)`` arrays) of the states ``X`` (k, 13) in the winds ``wind`` (k, 3, NED)."""
    body, ned = np.empty((len(X), 3)), np.empty((len(X), 3))
    _ground_velocities(np.ascontiguousarray(X), np.ascontiguousarray(wind), np.empty((3, 3)), body, ned)
    return body, ned


@kernel
def _ground_velocities(X, wind, S, body, ned):
    for k in range(X.shape[0]):
        _ground_velocity(X[k], wind[k], S, body[k], ned[k])


@block
def _ground_velocity(x, wind, S, body, ned):
    """``body = v_a + S w`` and ``ned = S^T body`` of the state ``x`` (13) in the wind ``wind`` (3, NED)."""
    earth_to_body(x[9:13], S)
    for i in range(3):
        body[i] = x[i] + (S[i, 0] * wind[0] + S[i, 1] * wind[1] + S[i, 2] * wind[2])
    for i in range(3):
        ned[i] = S[0, i] * body[0] + S[1, i] * body[1] + S[2, i] * body[2]


def reader_attributes(scenario) -> dict:
    """What the result's readers need without parsing the scenario: the mission's kind, target
    (NED, m) and virtual circle's radius (m; NaN but for positioning), the mean wind (m/s, deg
    from) and its shift (time s, speed, from; NaN without one), and the law's gains (diagonals)."""
    m, c, w = scenario.mission, scenario.controller, scenario.wind
    shift = (w.shift.time, w.shift.speed, w.shift.from_deg) if w.shift is not None else (math.nan,) * 3
    radius = float(m.radius) if m.kind == "positioning" else math.nan
    return {"mission_kind": m.kind, "wind_speed": float(w.speed), "wind_from_deg": float(w.from_deg),
            "shift_time": float(shift[0]), "shift_speed": float(shift[1]), "shift_from_deg": float(shift[2]),
            "target_ned": [float(m.target[0]), float(m.target[1]), -float(m.target[2])],
            "radius": radius, "K1": list(c.K1), "Lambda1": list(c.Lambda1), "Lambda2": list(c.Lambda2),
            "Lambda_s": list(c.Lambda_s), "epsilon": float(c.epsilon)}
