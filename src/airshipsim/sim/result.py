"""The result of a flight: the compiled loop's record as a labelled ``xarray.Dataset``."""

import math
from enum import Enum

import numpy as np
import xarray as xr

from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES
from airshipsim.jit import kernel
from airshipsim.model.frames import earth_to_body, euler_angles
from airshipsim.model.inputs import MODES
from airshipsim.sim.record import RESULT_VARIABLES
from airshipsim.sim.scenario import scenario_toml
from airshipsim.version import __version__

ETA_NAMES = ("N", "E", "D", "q0", "q1", "q2", "q3")


def airspeed(X):
    """True airspeed ``V_t = |v_a|`` (m/s) of each state row of ``X`` (k, 13)."""
    return np.sqrt(X[:, 0] ** 2 + X[:, 1] ** 2 + X[:, 2] ** 2)


def _air_data(X):
    u, v, w = X[:, 0], X[:, 1], X[:, 2]
    V_t = airspeed(X)
    return V_t, np.arctan2(w, u), np.arcsin(np.divide(v, V_t, out=np.zeros_like(v), where=V_t > 0))


class ExitStatus(str, Enum):
    """How a run ended (the result's ``status`` attribute; ``message`` says more)."""

    COMPLETED = "completed"  # the scenario's duration was flown
    DIVERGED = "diverged"  # the state left the plant's validity (message: time, variable, value)
    STOPPED = "stopped"  # a step-API caller stopped before the end


def exit_status(message: str) -> ExitStatus:
    """The status of a flight of the closed loop that ended with ``message``."""
    return ExitStatus.COMPLETED if message == "completed" else ExitStatus.DIVERGED


def labelled_result(scenario, controller, airship, t, wind, rec, done, mode, message,
                    status: ExitStatus | None = None) -> xr.Dataset:
    """The record of a flight as an ``xarray.Dataset`` with units, names and attributes
    (:data:`airshipsim.sim.record.RESULT_VARIABLES`, docs/results.md)."""
    values = result_values(rec, done + 1, wind)
    kept = {"always": True, "diagnostics": len(rec.V) > 0, "actuator": mode == MODES["actuator"]}
    data = {v.name: xr.Variable(("time", *v.dims), values[v.source], {"units": v.units, "long_name": v.long_name})
            for v in RESULT_VARIABLES if kept[v.kept]}
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"}), "axis": list(WRENCH_NAMES),
              "eta": list(ETA_NAMES), "ned": ["N", "E", "D"],
              "body": ["u_a", "v_a", "w_a", "p", "q", "r"], "actuators": list(ACTUATOR_NAMES)}
    attrs = {"controller": controller, "config": scenario.config, "seed": scenario.simulation.seed,
             "airshipsim_version": __version__, "scenario": scenario_toml(scenario),
             "scenario_name": scenario.name,
             "status": (status or exit_status(message)).value,
             "message": message, "airship": airship.name, "wrench_limits": [float(v) for v in airship.params.wrench_max],
             **reader_attributes(scenario)}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def result_values(rec, k, wind) -> dict:
    """The values of every result variable's ``source`` for the first ``k`` rows of ``rec``:
    the record's own fields (by their names) and the quantities derived from them (angles, ground
    velocity, air data; named apart from the record's fields)."""
    values = {name: getattr(rec, name)[:k] for name in rec._fields}
    X = values["X"]
    ground_body, values["v_ground"] = ground_velocities(X, wind)
    values["phi"], values["theta"], values["psi"] = euler_angles(X[:, 9:13])
    values.update(zip(("u_ground", "v_ground_body", "w_ground"), ground_body.T))
    values.update(zip(("p", "q", "r", "N", "E", "D"), X[:, 3:9].T))
    values["airspeed"], values["alpha"], values["beta"] = _air_data(X)
    values.update(zip(("N_ref", "E_ref", "D_ref"), values["eta_ref"][:, 0:3].T))
    values["psi_ref"] = euler_angles(values["eta_ref"][:, 3:7])[2]
    values["wind"] = wind
    values["pitot_innovation"], values["innovation_var"] = values["innovation"][:, 0], values["innovation"][:, 1]
    return values


def ground_velocities(X, wind):
    """Ground velocity in body axes ``v_a + S w`` and in NED ``S^T (v_a + S w)`` (m/s, two
    ``(k, 3)`` arrays) of the states ``X`` (k, 13) in the winds ``wind`` (k, 3, NED)."""
    body, ned = np.empty((len(X), 3)), np.empty((len(X), 3))
    _ground_velocities(np.ascontiguousarray(X), np.ascontiguousarray(wind), np.empty((3, 3)), body, ned)
    return body, ned


@kernel
def _ground_velocities(X, wind, S, body, ned):
    for k in range(X.shape[0]):
        earth_to_body(X[k, 9:13], S)
        for i in range(3):
            body[k, i] = X[k, i] + (S[i, 0] * wind[k, 0] + S[i, 1] * wind[k, 1] + S[i, 2] * wind[k, 2])
        for i in range(3):
            ned[k, i] = S[0, i] * body[k, 0] + S[1, i] * body[k, 1] + S[2, i] * body[k, 2]


def reader_attributes(scenario) -> dict:
    """What the result's readers need without parsing the scenario: the mission's kind, target
    (NED, m) and virtual circle's radius (m), the mean wind (m/s, deg from) and its shift (time s,
    speed, from; NaN without one), and the law's gains (diagonals)."""
    m, c, w = scenario.mission, scenario.controller, scenario.wind
    shift = (w.shift.time, w.shift.speed, w.shift.from_deg) if w.shift is not None else (math.nan,) * 3
    return {"mission_kind": m.kind, "wind_speed": float(w.speed), "wind_from_deg": float(w.from_deg),
            "shift_time": float(shift[0]), "shift_speed": float(shift[1]), "shift_from_deg": float(shift[2]), "target_ned": [float(m.target[0]), float(m.target[1]), -float(m.target[2])],
            "radius": float(m.radius), "K1": list(c.K1), "Lambda1": list(c.Lambda1), "Lambda2": list(c.Lambda2),
            "Lambda_s": list(c.Lambda_s), "epsilon": float(c.epsilon)}
