"""LQR baseline, gain-scheduled on the reference airspeed, through the law contract ``law(t, m)``.

At each airspeed of ``[controller.lqr] airspeeds`` the airship is trimmed in level flight and
linearised (:func:`airshipsim.linearize`: states ``u_a .. r, N, E, D, phi, theta, psi``, inputs
the wrench); ``K = lqr(A, B, Q, R)`` with Bryson's weights, ``Q = diag(1 / largest error^2)`` from
the scenario and ``R = diag(1 / limit^2)`` from the wrench limits.  In flight, at the nearest
airspeed to the reference air velocity ``|v_d - w_hat|``:

    f = f_trim - K [ v_a - S (v_d - w_hat),  omega,  R_psi_d (p - p_d),  phi, theta, psi - psi_d ]

with the position error turned into the reference heading's frame (the linearisation heads north).
"""

import math

import control
import numpy as np

from airshipsim.analysis.linearize import linearize
from airshipsim.analysis.trim import trim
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


class LQRLaw:
    """One flight's LQR on a precomputed schedule (see :func:`schedule`)."""

    __name__ = "lqr"

    def __init__(self, airspeeds, K, f_trim):
        self.airspeeds, self.K, self.f_trim = airspeeds, K, f_trim
        self.S = np.empty((3, 3))
        self.dx = np.empty(12)

    def __call__(self, t, m):
        S, dx = self.S, self.dx
        earth_to_body(m.eta_hat[3:7], S)
        air_ref = m.eta_d_dot[:3] - m.wind_hat
        i = int(np.argmin(np.abs(self.airspeeds - math.hypot(air_ref[0], air_ref[1]))))
        psi_d = 2.0 * math.atan2(m.eta_d[6], m.eta_d[3])
        c, s = math.cos(psi_d), math.sin(psi_d)
        e = m.eta_hat[:3] - m.eta_d[:3]
        phi, theta, psi = euler_from_quaternion(m.eta_hat[3:7])
        dx[0:3] = m.x_hat[:3] - S @ air_ref
        dx[3:6] = m.x_hat[3:6]
        dx[6:9] = (c * e[0] + s * e[1], -s * e[0] + c * e[1], e[2])
        dx[9:12] = (phi, theta, (psi - psi_d + math.pi) % (2.0 * math.pi) - math.pi)
        return self.f_trim[i] - self.K[i] @ dx


def law(scenario) -> LQRLaw:
    """The registry's factory: an LQR scheduled for the scenario's airship as the law's model
    believes it (``controller.model_error``) and ``[controller.lqr]``."""
    from airshipsim.model.airship import load_airship
    from airshipsim.sim.simulate import law_model

    airship = load_airship(scenario.airship, scenario.airship_changes)
    return LQRLaw(*schedule(airship.with_params(law_model(airship, scenario)), scenario.controller.lqr))
