"""LQR baseline, gain-scheduled on the reference airspeed, through the compiled law contract
``function(t, m, params)`` of ``airshipsim.control.law_contract.CompiledLaw`` (called back from the
compiled loop at ``lqr_callback``).

At each airspeed of ``[controller.lqr] airspeeds`` the airship is trimmed in level flight and
linearised (``airshipsim.linearize``: states ``u_a .. r, N, E, D, phi, theta, psi``, inputs
the wrench); ``K = lqr(A, B, Q, R)`` with Bryson's weights, ``Q = diag(1 / largest error^2)`` from
the scenario and ``R = diag(1 / limit^2)`` from the wrench limits.  In flight, at the nearest
airspeed to the reference air velocity ``|v_d - w_hat|``:

    f = f_trim - K [ v_a - S (v_d - w_hat),  omega,  R_psi_d (p - p_d),  phi, theta, psi - psi_d ]

with the position error turned into the reference heading's frame (the linearisation heads north).
"""

import math
from typing import NamedTuple

import control
import numba
import numpy as np

from airshipsim.analysis.linearize import linearize
from airshipsim.analysis.trim import trim
from airshipsim.control.law_callback import SIGNATURE, baseline_step
from airshipsim.control.law_contract import CompiledLaw, baseline_law
from airshipsim.jit import block, callback, entry, kernel
from airshipsim.model.airship import law_model, load_airship
from airshipsim.model.frames import earth_to_body, euler_from_quaternion


def schedule(airship, gains):
    """``(airspeeds, K (n, 6, 12), f_trim (n, 6))`` of the gain schedule."""
    limits = airship.params.wrench_max
    largest = np.array([gains.max_velocity_error] * 3 + [gains.max_rate_error] * 3 + [gains.max_position_error] * 3
                       + [gains.max_angle_error] * 3)
    Q, R = np.diag(1.0 / largest**2), np.diag(1.0 / limits**2)
    K, f_trim = [], []
    for V in gains.airspeeds:
        system = linearize(airspeed=V, airship=airship)
        K.append(control.lqr(system.A, system.B, Q, R)[0])
        f_trim.append(trim(airspeed=V, airship=airship).wrench)
    return np.array(gains.airspeeds, dtype=float), np.array(K), np.array(f_trim)


class LQRParams(NamedTuple):
    """A schedule (``schedule``) and the law's scratch."""

    airspeeds: np.ndarray  # (n,) m/s
    K: np.ndarray  # (n, 6, 12)
    f_trim: np.ndarray  # (n, 6) N, N m
    S: np.ndarray  # (3, 3)
    dx: np.ndarray  # (12,) the state's deviation from the trim
    out: np.ndarray  # (6,) the wrench


@entry
def lqr_wrench(t, m, p):
    """The scheduled LQR's wrench (6,: N, N m) for the measurement ``m``."""
    lqr_into(m, p)
    return p.out


@kernel
def nearest(values, value):
    """Index of the entry of ``values`` nearest ``value`` (the first of equals)."""
    best = 0
    for i in range(1, values.shape[0]):
        if abs(values[i] - value) < abs(values[best] - value):
            best = i
    return best


@block
def lqr_into(m, p):
    """``lqr_wrench`` into ``p.out``."""
    S, dx, out = p.S, p.dx, p.out
    earth_to_body(m.eta_hat[3:7], S)
    a0, a1, a2 = m.eta_d_dot[0] - m.wind_hat[0], m.eta_d_dot[1] - m.wind_hat[1], m.eta_d_dot[2] - m.wind_hat[2]
    i = nearest(p.airspeeds, math.hypot(a0, a1))
    psi_d = 2.0 * math.atan2(m.eta_d[6], m.eta_d[3])
    c, s = math.cos(psi_d), math.sin(psi_d)
    e0, e1, e2 = m.eta_hat[0] - m.eta_d[0], m.eta_hat[1] - m.eta_d[1], m.eta_hat[2] - m.eta_d[2]
    phi, theta, psi = euler_from_quaternion(m.eta_hat[3:7])
    for j in range(3):
        dx[j] = m.x_hat[j] - (S[j, 0] * a0 + S[j, 1] * a1 + S[j, 2] * a2)
        dx[3 + j] = m.x_hat[3 + j]
    dx[6], dx[7], dx[8] = c * e0 + s * e1, -s * e0 + c * e1, e2
    dx[9], dx[10], dx[11] = phi, theta, (psi - psi_d + math.pi) % (2.0 * math.pi) - math.pi
    for row in range(6):
        acc = 0.0
        for j in range(12):
            acc += p.K[i, row, j] * dx[j]
        out[row] = p.f_trim[i, row] - acc


LQR_PARAMS = numba.typeof(LQRParams(np.zeros(1), np.zeros((1, 6, 12)), np.zeros((1, 6)), np.empty((3, 3)),
                                    np.empty(12), np.empty(6)))  # the Numba type of every LQRParams


@callback(SIGNATURE)
def lqr_callback(t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params):
    """``lqr_wrench`` as the loop's C callback, its parameters ``LQR_PARAMS`` at
    ``params``: cached on disk like the rest of the core (not compiled again in every process)."""
    baseline_step(lqr_into, LQR_PARAMS, t, x_hat, eta_hat, wind_hat, eta_d, eta_d_dot, eta_d_ddot, f_cmd, params)


def law(scenario) -> CompiledLaw:
    """The registry's factory: an LQR scheduled for the scenario's airship as the law's model
    believes it (``controller.model_error``) and ``[controller.lqr]``."""
    airship = load_airship(scenario.airship, scenario.airship_changes)
    weights = scenario.controller.gains_of("lqr")
    airspeeds, K, f_trim = schedule(airship.with_params(law_model(airship, scenario)), weights)
    return baseline_law("lqr", lqr_wrench, LQRParams(airspeeds, np.ascontiguousarray(K), np.ascontiguousarray(f_trim),
                                                     np.empty((3, 3)), np.empty(12), np.empty(6)), lqr_callback)
