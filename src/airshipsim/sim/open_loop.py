"""Open-loop flight: the compiled plant driven by a given input history (Python facade)."""

import math
from dataclasses import dataclass

import numpy as np

from airshipsim.model.airship import Airship, load_airship
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.frames import earth_to_body, quaternion_from_euler
from airshipsim.model.inputs import MODES
from airshipsim.model.state import AIR_VELOCITY, POSITION, QUATERNION, RATES, STATE_NAMES
from airshipsim.sim.integrate import GUST_FORMS, fly_open_loop, lag_decay, max_steps, periodic_channels, wind_table

MAX_AIRSPEED = 100.0  # m/s: beyond this the state is declared diverged
MAX_RATE = 20.0  # rad/s


def initial_state(N=0.0, E=0.0, altitude=50.0, phi=0.0, theta=0.0, psi=0.0,
                  ground_velocity_ned=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0), wind_ned=(0.0, 0.0, 0.0)):
    """State (13,) from position (m), Euler angles (rad), ground velocity and wind (m/s, NED).

    The air velocity is ``v_a = S (v_g - v_w)`` (modeling.tex: ``v = v_a + S v_w``).
    """
    X = np.zeros(13)
    q = quaternion_from_euler(phi, theta, psi)
    S = np.empty((3, 3))
    earth_to_body(q, S)
    X[AIR_VELOCITY] = S @ (np.asarray(ground_velocity_ned, float) - np.asarray(wind_ned, float))
    X[RATES] = omega
    X[POSITION] = (N, E, -altitude)
    X[QUATERNION] = q
    return X


@dataclass
class OpenLoopFlight:
    """What an open-loop flight computed: ``t`` (s), states ``X`` and applied inputs."""

    t: np.ndarray
    X: np.ndarray
    applied: np.ndarray
    completed: bool
    message: str

    def state(self, name: str) -> np.ndarray:
        return self.X[:, STATE_NAMES.index(name)]


def divergence_cause(X: np.ndarray) -> str:
    """Which variable tripped ``airshipsim.sim.integrate.is_diverged``, with its value."""
    for name, value in zip(STATE_NAMES, X):
        if not np.isfinite(value):
            return f"{name} = {value}"
    airspeed, rate = float(np.linalg.norm(X[AIR_VELOCITY])), float(np.linalg.norm(X[RATES]))
    if airspeed > MAX_AIRSPEED:
        return f"air-relative speed |(u, v, w)| = {airspeed:.4g} m/s above {MAX_AIRSPEED:g} m/s"
    return f"body rate |(p, q, r)| = {rate:.4g} rad/s above {MAX_RATE:g} rad/s"


def divergence_message(t: float, X: np.ndarray) -> str:
    """Human message naming the time, the variable that diverged and the state."""
    named = ", ".join(f"{n}={v:.4g}" for n, v in zip(STATE_NAMES, X))
    return f"simulation diverged at t = {t:.2f} s: {divergence_cause(X)}; state: {named}"


def fly(X0, commands, dt: float = 0.01, mode: str = "wrench", wind_ned=None, airship: Airship | None = None,
        lag: bool = True, saturate: bool = True, initial_input=None, gust_form: str = "frozen") -> OpenLoopFlight:
    """Fly the plant from ``X0`` under ``commands`` (one row per step: wrench (6) or actuators
    (10)), in the wind ``wind_ned`` (one row per step boundary, or one constant vector).

    ``gust_form`` says how a changing wind acts (docs/model.md): ``"frozen"``, a field the
    airship flies through (gusts), or ``"air-mass"``, the whole air mass accelerating.

    Commands pass the saturation (wrench limits or actuator ranges) and the first-order lag
    unless ``saturate`` / ``lag`` is False; the lag starts at ``initial_input`` (default: the
    first command, a steady start).  A diverging flight stops early and keeps what it
    computed; ``completed`` and ``message`` say so.
    """
    airship = airship or load_airship()
    P = airship.plant()
    commands = np.ascontiguousarray(commands, dtype=float)
    n = commands.shape[0]
    wind = np.zeros((n + 1, 3)) if wind_ned is None else np.asarray(wind_ned, dtype=float)
    if wind.ndim == 1:
        wind = np.tile(wind, (n + 1, 1))
    if gust_form not in GUST_FORMS:
        raise ValueError(f"gust_form {gust_form!r}: expected one of {GUST_FORMS}")
    wind = wind_table(wind, wind if gust_form == "air-mass" else None)
    if mode == "wrench":
        low, high, tau = -P.wrench_max, P.wrench_max, P.wrench_tau
    else:
        low, high, tau = P.u_min, P.u_max, P.actuator_tau
    if not saturate:
        low, high = np.full_like(low, -math.inf), np.full_like(high, math.inf)
    if not lag:
        tau = np.zeros_like(tau)
    start = commands[0] if initial_input is None else np.asarray(initial_input, dtype=float)
    lagged = np.clip(start, low, high)
    X = np.array(X0, dtype=float)
    X_out = np.zeros((n + 1, 13))
    applied = np.zeros((n, commands.shape[1]))
    periodic = periodic_channels(P, MODES[mode])
    done = fly_open_loop(P, X, commands, MODES[mode], lagged, low, high, lag_decay(tau, dt), periodic,
                         max_steps(P, MODES[mode], dt), wind, dt, X_out, applied, MAX_AIRSPEED, MAX_RATE,
                         make_workspace())
    t = dt * np.arange(done + 1)
    completed = done == n
    message = "completed" if completed else divergence_message(t[-1], X_out[done])
    return OpenLoopFlight(t, X_out[: done + 1], applied[:done], completed, message)
