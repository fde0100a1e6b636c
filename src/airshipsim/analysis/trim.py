"""Trim: steady level flight at a given airspeed, or hover in a given wind.

The airship flies with its nose into the wind (heading = direction the wind blows from), wings
level, at constant altitude, with zero body rates.  Ground speed is ``airspeed - wind speed``
along the heading; ``airspeed=None`` means hover (airspeed = wind speed, ground speed 0).

* wrench mode: the attitude is level and the wrench is ``f = Omega6 M x - E_g S g - F_a1 - F_c``
  (eq. ``dinamica:airship:reformulada`` with ``x_dot = 0``);
* actuator mode: the pitch attitude and the actuators are solved together: for a pitch
  ``theta`` the required wrench is allocated (``airshipsim.model.allocation``), and
  ``theta`` minimises the allocation error, then the actuator effort relative to its range.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from airshipsim.io.errors import InputError
from airshipsim.model.airship import Airship, load_airship
from airshipsim.model.allocation import ALLOCATION_GAMMA, allocate_wrench
from airshipsim.model.dynamics import air_density, make_workspace, plant_derivative
from airshipsim.model.frames import quaternion_from_euler
from airshipsim.model.propulsion import actuator_wrench
from airshipsim.model.ranges import MAX_AIRSPEED, MAX_ALTITUDE, MAX_ANGLE_DEG, MAX_WIND
from airshipsim.model.state import AIR_VELOCITY, DOWN, QUATERNION, VELOCITY
from airshipsim.wind.mean import wind_vector


@dataclass(frozen=True)
class TrimPoint:
    """A trimmed flight condition."""

    airship: Airship
    mode: str  # "wrench" or "actuator"
    X: np.ndarray  # (13,) state
    wrench: np.ndarray  # (6,) f acting at trim, N and N m
    actuators: np.ndarray | None  # (10,) u in actuator mode
    wind_ned: np.ndarray  # (3,) m/s
    residual: float  # max |x_dot| at trim, m/s^2 and rad/s^2

    @property
    def airspeed(self) -> float:
        return float(np.linalg.norm(self.X[AIR_VELOCITY]))

    def __repr__(self) -> str:
        """The condition in one line (the airship by its name: its repr is every parameter)."""
        actuators = "" if self.actuators is None else f", actuators={np.round(self.actuators, 4).tolist()}"
        return (f"TrimPoint({self.airship.name}, {self.mode}, airspeed={self.airspeed:.4g} m/s, altitude="
                f"{-self.X[DOWN]:.4g} m, wrench={np.round(self.wrench, 3).tolist()} N and N m{actuators}, "
                f"residual={self.residual:.2g})")


def _state(airspeed, theta, psi, altitude):
    X = np.zeros(13)
    X[0] = airspeed * math.cos(theta)
    X[2] = airspeed * math.sin(theta)  # level flight path: alpha = theta
    X[DOWN] = -altitude
    X[QUATERNION] = quaternion_from_euler(0.0, theta, psi)
    return X


def required_wrench(P, X, wind_ned):
    """Wrench ``f`` that makes ``x_dot = 0`` at state ``X`` in a constant wind."""
    W = make_workspace()
    Xdot = np.empty(13)
    plant_derivative(P, X, np.zeros(6), wind_ned, np.zeros(3), np.zeros(3), Xdot, W)
    return -(P.M @ Xdot[VELOCITY])


def _residual(P, X, f, wind_ned):
    Xdot = np.empty(13)
    plant_derivative(P, X, f, wind_ned, np.zeros(3), np.zeros(3), Xdot, make_workspace())
    return float(np.abs(Xdot[VELOCITY]).max())


def trim(airspeed: float | None = None, wind_speed: float = 0.0, wind_from_deg: float = 0.0,
         altitude: float | None = None, mode: str = "wrench", airship: Airship | None = None,
         grouping: str = "independent") -> TrimPoint:
    """Trim the airship in steady level flight or hover (the flight condition: module docstring).

    Parameters
    ----------
    airspeed : float, optional
        True airspeed (m/s); None: hover in the wind (airspeed = wind speed, ground speed 0).
    wind_speed : float, default 0
        Mean wind speed (m/s).
    wind_from_deg : float, default 0
        Direction the wind blows from (deg); the nose points into it.
    altitude : float, optional
        Altitude (m; default the airship file's reference altitude).
    mode : {"wrench", "actuator"}, default ``"wrench"``
        Trim on the wrench, or on the ten actuators (pitch and actuators solved together).
    airship : Airship, optional
        The airship (default NOAMAY, ``load_airship()``).
    grouping : str, default ``"independent"``
        Actuator mode: how the four thrusters are grouped in the allocation.

    Returns
    -------
    TrimPoint
        The trimmed state, wrench, actuators (actuator mode), wind and residual.
    """
    airship = airship or load_airship()
    P = airship.plant()
    altitude = airship.reference_altitude if altitude is None else altitude
    V = wind_speed if airspeed is None else airspeed
    if not (0 <= V <= MAX_AIRSPEED and 0 <= wind_speed <= MAX_WIND and abs(wind_from_deg) <= MAX_ANGLE_DEG
            and 0 <= altitude <= MAX_ALTITUDE):
        raise InputError(f"trim: airspeed {V} m/s, wind {wind_speed} m/s from {wind_from_deg} deg at {altitude} m: "
                         f"expected an airspeed of 0 to {MAX_AIRSPEED:g} m/s, a wind of 0 to {MAX_WIND:g} m/s from "
                         f"within {MAX_ANGLE_DEG:g} deg, an altitude of 0 to {MAX_ALTITUDE:g} m (model/ranges.py)")
    wind = wind_vector(wind_speed, wind_from_deg)
    psi = math.radians(wind_from_deg)
    if mode == "wrench":
        X = _state(V, 0.0, psi, altitude)
        f = required_wrench(P, X, wind)
        return _finite(TrimPoint(airship, mode, X, f, None, wind, _residual(P, X, f, wind)))
    if mode != "actuator":
        raise ValueError(f"mode must be 'wrench' or 'actuator', got {mode!r}")

    def allocated(theta):
        X = _state(V, theta, psi, altitude)
        u, error = allocate_wrench(P, X[VELOCITY], air_density(P, X), required_wrench(P, X, wind), grouping,
                                   ALLOCATION_GAMMA)
        return X, u, error

    def cost(theta):
        _, u, error = allocated(theta)
        effort = np.concatenate([u[0:2] / P.u_max[0:2], u[2:6] / P.u_max[2:6]])
        return float(error @ error) + 1e-6 * float(effort @ effort)

    theta = minimize_scalar(cost, bounds=(-0.3, 0.3), method="bounded", options={"xatol": 1e-10}).x
    X, u, _ = allocated(theta)
    f = np.empty(6)
    actuator_wrench(P, X[VELOCITY], air_density(P, X), u, np.zeros((6, 10)), np.zeros(10), f)
    return _finite(TrimPoint(airship, mode, X, f, u, wind, _residual(P, X, f, wind)))


def _finite(point: TrimPoint) -> TrimPoint:
    """``point`` if every number of it is finite; a NaN trim is an error, never a result."""
    values = [point.X, point.wrench, [point.residual]] + ([point.actuators] if point.actuators is not None else [])
    if not all(np.all(np.isfinite(v)) for v in values):
        raise InputError(f"trim: no finite trim at airspeed {point.airspeed:g} m/s in a {np.linalg.norm(point.wind_ned):g} "
                         "m/s wind: the condition is beyond what the model holds")
    return point
