"""The altitude filter: the GPS's Down and a barometer fused in a two-state Kalman filter of the
Down position ``D`` and the barometer's bias ``b`` (``airshipsim.sensors.barometer``).

    predict (each step):   D += v_D dt,    P += diag(q_D, q_b) dt
    GPS fix:               z = D_gps,      H = [1, 0],   R = sigma_p^2
    barometer sample:      z = h,          H = [-1, 1],  R = sigma_nu^2

``v_D`` is the last fix's vertical velocity (the dead reckoning's); ``q_D = sigma_v^2 T_gps`` is
the rate of a random walk that reaches the error of that velocity integrated over one fix
interval, ``(sigma_v T_gps)^2``; ``q_b`` is the bias's walk.  The bias is observable because the
GPS ties ``D`` down: between fixes the barometer's samples, less noisy and more frequent, carry the
estimate.  The filter starts at the first fix with the GPS's variance and the barometer's initial
bias variance.
"""

from typing import NamedTuple

import numpy as np

from airshipsim.jit import block


class AltitudeFilter(NamedTuple):
    gps_variance: float  # sigma_p^2, m^2
    baro_variance: float  # sigma_nu^2, m^2
    q_down: float  # m^2/s
    q_bias: float  # m^2/s
    initial_bias_variance: float  # m^2


class AltitudeWork(NamedTuple):
    x: np.ndarray  # (2,) D (m), b (m)
    P: np.ndarray  # (2, 2) m^2
    started: np.ndarray  # (1,) 1.0 once the first fix started the filter


def make_altitude_work() -> AltitudeWork:
    return AltitudeWork(np.zeros(2), np.zeros((2, 2)), np.zeros(1))


@block
def altitude_predict(Af, AW, v_down, dt):
    """One step of ``dt`` seconds at the vertical velocity ``v_down`` (m/s)."""
    AW.x[0] += v_down * dt
    AW.P[0, 0] += Af.q_down * dt
    AW.P[1, 1] += Af.q_bias * dt


@block
def altitude_update(AW, z, h0, h1, variance):
    """The update with the measurement ``z = h0 D + h1 b`` + noise of ``variance``."""
    x, P = AW.x, AW.P
    ph0 = P[0, 0] * h0 + P[0, 1] * h1  # P H'
    ph1 = P[1, 0] * h0 + P[1, 1] * h1
    s = h0 * ph0 + h1 * ph1 + variance
    g0, g1 = ph0 / s, ph1 / s
    r = z - (h0 * x[0] + h1 * x[1])
    x[0] += g0 * r
    x[1] += g1 * r
    p00, p01, p11 = P[0, 0] - g0 * ph0, P[0, 1] - g0 * ph1, P[1, 1] - g1 * ph1
    P[0, 0], P[0, 1], P[1, 0], P[1, 1] = p00, p01, p01, p11


@block
def altitude_start(Af, AW, down_gps):
    """Start at the first fix ``down_gps`` (m), the bias unknown but for its initial variance."""
    AW.x[0], AW.x[1] = down_gps, 0.0
    AW.P[0, 0], AW.P[0, 1], AW.P[1, 0], AW.P[1, 1] = Af.gps_variance, 0.0, 0.0, Af.initial_bias_variance
    AW.started[0] = 1.0
