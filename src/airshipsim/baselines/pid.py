"""Cascaded PID baseline: position to velocity to force, attitude PD (the structure ArduPilot's
Blimp firmware flies), through the law contract ``law(t, m)`` of :mod:`airshipsim.sim.stepper`.

    v_cmd = v_d - K_p (p - p_d)                  (NED; clipped at max_speed, max_climb)
    F     = S [ -K_v (v_g - v_cmd) - K_i int (v_g - v_cmd) dt ]     (body axes; v_g = S' v_a + w_hat)
    M     = -K_att (phi, theta, psi - psi_d) - K_rate (p, q, r)

No model of the airship: the integral takes up the static heaviness and the mean drag.  Gains
are the scenario's ``[controller.pid]`` table.
"""

import math

import numpy as np

from airshipsim.model.frames import earth_to_body, euler_from_quaternion


class PIDLaw:
    """One flight's PID (it keeps the velocity integral); ``gains`` a ``PIDGains``, ``dt`` in s."""

    __name__ = "pid"

    def __init__(self, gains, dt: float):
        self.g, self.dt = gains, dt
        self.integral = np.zeros(3)
        self.S = np.empty((3, 3))
        self.limit = gains.integral_limit / gains.velocity_integral if gains.velocity_integral > 0 else 0.0

    def velocity_command(self, m) -> np.ndarray:
        """Reference velocity plus the position loop, clipped horizontally and vertically (m/s)."""
        g = self.g
        v = m.eta_d_dot[:3] - g.position_gain * (m.eta_hat[:3] - m.eta_d[:3])
        horizontal = math.hypot(v[0], v[1])
        if horizontal > g.max_speed:
            v[:2] *= g.max_speed / horizontal
        v[2] = min(max(v[2], -g.max_climb), g.max_climb)
        return v

    def __call__(self, t, m):
        g, S = self.g, self.S
        earth_to_body(m.eta_hat[3:7], S)
        error = S.T @ m.x_hat[:3] + m.wind_hat - self.velocity_command(m)
        self.integral = np.clip(self.integral + error * self.dt, -self.limit, self.limit)
        force = S @ (-g.velocity_gain * error - g.velocity_integral * self.integral)
        phi, theta, psi = euler_from_quaternion(m.eta_hat[3:7])
        yaw_error = (psi - 2.0 * math.atan2(m.eta_d[6], m.eta_d[3]) + math.pi) % (2.0 * math.pi) - math.pi
        angles = np.array([phi, theta, yaw_error])
        moment = -np.asarray(g.attitude_gain) * angles - np.asarray(g.rate_gain) * m.x_hat[3:6]
        return np.concatenate([force, moment])


def law(scenario) -> PIDLaw:
    """The registry's factory: a PID with the scenario's ``[controller.pid]`` gains."""
    return PIDLaw(scenario.controller.pid, scenario.simulation.dt)
