"""Kalman wind estimator from GPS ground velocity and a Pitot tube (physics.md section 4).

State: the NED wind ``w`` (3), a random walk (``Q`` per second).  With the attitude and the GPS
ground velocity ``v_g`` taken as known inputs, the Pitot's body-x airspeed is linear in ``w``:

    u_pitot = e1' S(q) (v_g - w) + n      ->      H = -e1' S(q)

A weak pseudo-measurement of zero sideslip (``e2' S (v_g - w) = 0``, large variance; Cho et al.
2011) and one of zero vertical wind help observability while the heading does not change.
The Pitot is not used below ``PITOT_MIN_AIRSPEED`` (its dynamic pressure is too small).
Updates use the Joseph form; innovations and the covariance go into the results.
"""

from typing import NamedTuple

import numpy as np

from airshipsim.jit import kernel

PITOT_MIN_AIRSPEED = 1.0  # m/s


class WindFilter(NamedTuple):
    """Filter settings (variances in (m/s)^2, rates in (m/s)^2 per second)."""

    q_horizontal: float  # random-walk rate of the horizontal wind
    q_vertical: float
    r_pitot: float  # Pitot plus GPS-velocity noise along body x
    r_sideslip: float  # zero-sideslip pseudo-measurement
    r_vertical: float  # zero vertical wind pseudo-measurement


@kernel
def wind_predict(P_cov, filt, dt):
    """Random-walk prediction: ``P <- P + Q dt``."""
    P_cov[0, 0] += filt.q_horizontal * dt
    P_cov[1, 1] += filt.q_horizontal * dt
    P_cov[2, 2] += filt.q_vertical * dt


class FilterWork(NamedTuple):
    H: np.ndarray  # (3,)
    K: np.ndarray  # (3,)
    A: np.ndarray  # (3, 3) I - K H
    B: np.ndarray  # (3, 3)


def make_filter_work() -> FilterWork:
    return FilterWork(np.zeros(3), np.zeros(3), np.zeros((3, 3)), np.zeros((3, 3)))


@kernel
def joseph_update(w, P_cov, residual, R, FW):
    """Update with one scalar measurement of row ``FW.H`` (Joseph form); returns the innovation
    variance ``H P H' + R``."""
    H, K, A, B = FW.H, FW.K, FW.A, FW.B
    s = R
    for i in range(3):
        acc = 0.0
        for j in range(3):
            acc += P_cov[i, j] * H[j]
        K[i] = acc
        s += H[i] * acc
    for i in range(3):
        K[i] /= s
        w[i] += K[i] * residual
    for i in range(3):
        for j in range(3):
            A[i, j] = (1.0 if i == j else 0.0) - K[i] * H[j]
    for i in range(3):  # B = A P
        for j in range(3):
            acc = 0.0
            for k in range(3):
                acc += A[i, k] * P_cov[k, j]
            B[i, j] = acc
    for i in range(3):  # P = B A' + K R K'
        for j in range(3):
            acc = 0.0
            for k in range(3):
                acc += B[i, k] * A[j, k]
            P_cov[i, j] = acc + K[i] * R * K[j]
    return s


@kernel
def wind_update(w, P_cov, filt, S, v_ground, u_pitot, innovation, FW):
    """The measurement updates at a Pitot sample; ``innovation`` receives ``(residual, variance)``
    of the Pitot update (NaN when the Pitot was not used)."""
    innovation[0] = np.nan
    innovation[1] = np.nan
    H = FW.H
    for row in range(2):  # 0: Pitot (body x), 1: zero sideslip (body y)
        if row == 0 and u_pitot < PITOT_MIN_AIRSPEED:
            continue
        predicted = 0.0
        for j in range(3):
            predicted += S[row, j] * (v_ground[j] - w[j])
            H[j] = -S[row, j]
        measured = u_pitot if row == 0 else 0.0
        R = filt.r_pitot if row == 0 else filt.r_sideslip
        residual = measured - predicted
        s = joseph_update(w, P_cov, residual, R, FW)
        if row == 0:
            innovation[0] = residual
            innovation[1] = s
    H[0] = 0.0
    H[1] = 0.0
    H[2] = 1.0
    joseph_update(w, P_cov, -w[2], filt.r_vertical, FW)
