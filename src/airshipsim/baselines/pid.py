"""Cascaded PID baseline: position to velocity to force, attitude PD (the structure ArduPilot's
Blimp firmware flies), through the compiled law contract ``function(t, m, params)`` of
``airshipsim.control.law_contract.CompiledLaw`` (it flies inside the compiled loop, called back at
``pid_callback``).

    v_cmd = v_d - K_p (p - p_d)                  (NED; clipped at max_speed, max_climb)
    F     = S [ -K_v (v_g - v_cmd) - K_i int (v_g - v_cmd) dt ]     (body axes; v_g = S' v_a + w_hat)
    M     = -K_att (phi, theta, psi - psi_d) - K_rate (p, q, r)

No model of the airship: the integral takes up the static heaviness and the mean drag.  Gains
are the scenario's ``[controller.pid]`` table.
"""

import math
from typing import NamedTuple

import numba
import numpy as np

from airshipsim.baselines.tables import PIDGains
from airshipsim.control.law_callback import SIGNATURE, baseline_step
from airshipsim.control.law_contract import CompiledLaw, baseline_law
from airshipsim.jit import block, callback, entry
from airshipsim.model.frames import earth_to_body, euler_from_quaternion


class PIDParams(NamedTuple):
    """The gains (``PIDGains``), the step ``dt`` (s), the integral's state and scratch."""

    position_gain: float  # 1/s
    max_speed: float  # m/s
    max_climb: float  # m/s
    velocity_gain: float  # N s/m
    velocity_integral: float  # N/m
    limit: float  # m: bound of the velocity-error integral (integral_limit / velocity_integral)
    dt: float
    attitude_gain: np.ndarray  # (3,) N m/rad
    rate_gain: np.ndarray  # (3,) N m s/rad
    integral: np.ndarray  # (3,) the integral of the velocity error (m), NED: the state
    S: np.ndarray  # (3, 3)
    v: np.ndarray  # (3,) velocity command, then error
    out: np.ndarray  # (6,) the wrench


def pid_params(gains, dt: float) -> PIDParams:
    """One flight's PID (a zero integral) with ``gains`` (``PIDGains``) at step ``dt`` (s)."""
    limit = gains.integral_limit / gains.velocity_integral if gains.velocity_integral > 0 else 0.0
    return PIDParams(gains.position_gain, gains.max_speed, gains.max_climb, gains.velocity_gain,
                     gains.velocity_integral, limit, dt, np.array(gains.attitude_gain, dtype=float),
                     np.array(gains.rate_gain, dtype=float), np.zeros(3), np.empty((3, 3)), np.empty(3), np.empty(6))


@block
def velocity_command(m, p, v):
    """Reference velocity plus the position loop, clipped horizontally and vertically (m/s), into ``v``."""
    for i in range(3):
        v[i] = m.eta_d_dot[i] - p.position_gain * (m.eta_hat[i] - m.eta_d[i])
    horizontal = math.hypot(v[0], v[1])
    if horizontal > p.max_speed:
        v[0] *= p.max_speed / horizontal
        v[1] *= p.max_speed / horizontal
    v[2] = min(max(v[2], -p.max_climb), p.max_climb)


@entry
def pid_wrench(t, m, p):
    """The PID's wrench (6,: N, N m) for the measurement ``m``; advances the integral."""
    pid_into(m, p)
    return p.out


@block
def pid_into(m, p):
    """``pid_wrench`` into ``p.out``."""
    S, v, out = p.S, p.v, p.out
    earth_to_body(m.eta_hat[3:7], S)
    velocity_command(m, p, v)
    for i in range(3):  # the velocity error v_g - v_cmd, v_g = S' v_a + w_hat
        v[i] = S[0, i] * m.x_hat[0] + S[1, i] * m.x_hat[1] + S[2, i] * m.x_hat[2] + m.wind_hat[i] - v[i]
        p.integral[i] = min(max(p.integral[i] + v[i] * p.dt, -p.limit), p.limit)
    for i in range(3):
        out[i] = 0.0
        for j in range(3):
            out[i] += S[i, j] * (-p.velocity_gain * v[j] - p.velocity_integral * p.integral[j])
    phi, theta, psi = euler_from_quaternion(m.eta_hat[3:7])
    yaw_error = (psi - 2.0 * math.atan2(m.eta_d[6], m.eta_d[3]) + math.pi) % (2.0 * math.pi) - math.pi
    out[3] = -p.attitude_gain[0] * phi - p.rate_gain[0] * m.x_hat[3]
    out[4] = -p.attitude_gain[1] * theta - p.rate_gain[1] * m.x_hat[4]
    out[5] = -p.attitude_gain[2] * yaw_error - p.rate_gain[2] * m.x_hat[5]


PID_PARAMS = numba.typeof(pid_params(PIDGains(), 0.01))  # the Numba type of every PIDParams


@callback(SIGNATURE)
def pid_callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
    """``pid_wrench`` as the loop's C callback, its parameters ``PID_PARAMS`` at
    ``params``: cached on disk like the rest of the core (not compiled again in every process)."""
    baseline_step(pid_into, PID_PARAMS, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params)


def law(scenario) -> CompiledLaw:
    """The registry's factory: a PID with the scenario's ``[controller.pid]`` gains."""
    return baseline_law("pid", pid_wrench, pid_params(scenario.controller.gains_of("pid"), scenario.simulation.dt), pid_callback)
