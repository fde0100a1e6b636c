"""The result of a flight: the compiled loop's record as a labelled ``xarray.Dataset``."""

from enum import Enum

import numpy as np
import xarray as xr

from airshipsim import __version__
from airshipsim.model.airship import ACTUATOR_NAMES, WRENCH_NAMES
from airshipsim.model.frames import earth_to_body, euler_angles
from airshipsim.sim.integrate import MODES
from airshipsim.sim.scenario import scenario_toml

ETA_NAMES = ("N", "E", "D", "q0", "q1", "q2", "q3")


def _air_data(X):
    u, v, w = X[:, 0], X[:, 1], X[:, 2]
    V_t = np.sqrt(u**2 + v**2 + w**2)
    return V_t, np.arctan2(w, u), np.arcsin(np.divide(v, V_t, out=np.zeros_like(v), where=V_t > 0))


class ExitStatus(str, Enum):
    """How a run ended (the result's ``status`` attribute; ``message`` says more)."""

    COMPLETED = "completed"  # the scenario's duration was flown
    DIVERGED = "diverged"  # the state left the plant's validity (message: time, variable, value)
    STOPPED = "stopped"  # a step-API caller stopped before the end


def labelled_result(scenario, controller, airship, t, wind, rec, done, mode, message,
                    status: ExitStatus | None = None) -> xr.Dataset:
    """The record of a flight as an ``xarray.Dataset`` with units, names and attributes (docs/results.md)."""
    k = done + 1
    X = rec.X[:k]
    phi, theta, psi = euler_angles(X[:, 9:13])
    S = np.empty((k, 3, 3))
    for i in range(k):
        earth_to_body(X[i, 9:13], S[i])
    ground_body = X[:, 0:3] + np.einsum("kij,kj->ki", S, wind)
    V_t, alpha, beta = _air_data(X)
    ref = rec.eta_ref[:k]
    _, _, psi_ref = euler_angles(ref[:, 3:7])
    T, AX, ETA, NED = ("time",), ("time", "axis"), ("time", "eta"), ("time", "ned")

    def var(dims, data, units, long_name):
        return xr.Variable(dims, np.asarray(data), {"units": units, "long_name": long_name})

    data = {
        "N": var(T, X[:, 6], "m", "North position"),
        "E": var(T, X[:, 7], "m", "East position"),
        "D": var(T, X[:, 8], "m", "Down position (altitude is -D)"),
        "phi": var(T, phi, "rad", "roll angle"),
        "theta": var(T, theta, "rad", "pitch angle"),
        "psi": var(T, psi, "rad", "yaw angle"),
        "u": var(T, ground_body[:, 0], "m/s", "ground velocity, body x"),
        "v": var(T, ground_body[:, 1], "m/s", "ground velocity, body y"),
        "w": var(T, ground_body[:, 2], "m/s", "ground velocity, body z"),
        "p": var(T, X[:, 3], "rad/s", "roll rate"),
        "q": var(T, X[:, 4], "rad/s", "pitch rate"),
        "r": var(T, X[:, 5], "rad/s", "yaw rate"),
        "airspeed": var(T, V_t, "m/s", "true airspeed V_t"),
        "alpha": var(T, alpha, "rad", "angle of attack"),
        "beta": var(T, beta, "rad", "sideslip angle"),
        "N_ref": var(T, ref[:, 0], "m", "reference North position"),
        "E_ref": var(T, ref[:, 1], "m", "reference East position"),
        "D_ref": var(T, ref[:, 2], "m", "reference Down position"),
        "psi_ref": var(T, psi_ref, "rad", "reference yaw angle"),
        "v_ref": var(NED, rec.v_ref[:k], "m/s", "reference ground velocity (NED)"),
        "v_ground": var(NED, np.einsum("kji,kj->ki", S, ground_body), "m/s", "ground velocity (NED)"),
        "force_cmd": var(AX, rec.f_cmd[:k], "N or N m", "control wrench commanded by the law"),
        "force": var(AX, rec.f[:k], "N or N m", "wrench acting on the airship (after saturation and lag)"),
        "z1": var(ETA, rec.z1[:k], "m or 1", "backstepping error z1 = eta - eta_d"),
        "z2": var(ETA, rec.z2[:k], "m/s or 1/s", "backstepping error z2 = z1_dot + K1 z1"),
        "sigma": var(ETA, rec.sigma[:k], "m/s or 1/s", "sliding variable of the controller"),
        "x_hat": var(("time", "body"), rec.x_hat[:k], "m/s or rad/s",
                     "what the law saw: air-relative velocity u_a, v_a, w_a and rates p, q, r (body axes)"),
        "eta_hat": var(ETA, rec.eta_hat[:k], "m or 1", "what the law saw: position N, E, D and attitude q0..q3"),
        "wind": var(NED, wind, "m/s", "wind velocity (NED)"),
        "wind_est": var(NED, rec.wind_est[:k], "m/s", "wind used by the controller (Kalman estimate or true)"),
        "wind_est_var": var(NED, rec.P_diag[:k], "m2/s2", "Kalman covariance diagonal of the wind estimate"),
        "innovation": var(T, rec.innovation[:k, 0], "m/s", "Pitot innovation of the wind estimator (NaN: no update)"),
        "innovation_var": var(T, rec.innovation[:k, 1], "m2/s2", "innovation variance"),
    }
    if len(rec.V):
        data["lyapunov"] = var(T, rec.V[:k], "1", "Lyapunov function of Table 1 (true state)")
        data["lyapunov_dot"] = var(T, rec.V_dot[:k], "1/s", "time derivative of the Lyapunov function along the flight")
    if mode == MODES["actuator"]:
        A = ("time", "actuators")  # xarray: a variable cannot share its name with its dimension
        data["actuator_cmd"] = var(A, rec.u_cmd[:k], "rad or N", "actuator commands from the allocation")
        data["actuator"] = var(A, rec.u[:k], "rad or N", "actuators after saturation and lag")
        data["allocation_error"] = var(AX, rec.alloc_error[:k], "N or N m", "desired minus allocated wrench")
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"}), "axis": list(WRENCH_NAMES),
              "eta": list(ETA_NAMES), "ned": ["N", "E", "D"],
              "body": ["u_a", "v_a", "w_a", "p", "q", "r"], "actuators": list(ACTUATOR_NAMES)}
    attrs = {"controller": controller, "config": scenario.config, "seed": scenario.simulation.seed,
             "airshipsim_version": __version__, "scenario": scenario_toml(scenario), "scenario_name": scenario.name,
             "status": (status or (ExitStatus.COMPLETED if message == "completed" else ExitStatus.DIVERGED)).value,
             "message": message, "airship": airship.name, "wrench_limits": [float(v) for v in airship.params.wrench_max]}
    return xr.Dataset(data, coords=coords, attrs=attrs)
