"""Kalman wind estimator from GPS ground velocity and a Pitot tube (physics.md section 4).

State: the NED wind ``w`` (3), a random walk whose rate is the turbulence's own at the speed ``V``
the gust field is convected at, ``Q = Q_g V + Q_d``: ``V`` the planned airspeed ``|v_d - v_w|``
floored for hover (``airshipsim.sim.build.wind_plan``), ``Q_g`` the Dryden gusts' rates per unit speed
(``random_walk_rates``), ``Q_d`` a drift of the mean
wind beyond them.  The filter updates at each GPS fix, where the ground velocity is measured
(between fixes it is held and its error would repeat in every update), so each measurement's
error is the fix's and the air data's alone: ``R = sigma_gps^2 + sigma_pitot^2``.  With the attitude and the GPS
ground velocity ``v_g`` taken as known inputs, the Pitot's body-x airspeed is linear in ``w``:

    u_pitot = e1' S(q) (v_g - w) + n      ->      H = -e1' S(q)

A pseudo-measurement of zero vertical wind keeps the unobservable vertical component at zero.
The wind across the heading is observable only through heading changes; in straight flight it
keeps its last estimate (a zero-sideslip pseudo-measurement, Cho et al. 2011, is not used: an
airship tracking a path in a crosswind flies with sideslip, and the pseudo-measurement then
biases the estimate).
The Pitot is not used below ``PITOT_MIN_AIRSPEED`` (its dynamic pressure is too small).
With a three-axis air-data probe (Pitot and vanes: ``sensors.air_data``) the wind is measured
directly, ``w = v_g - S^T v_a``, on every axis, gusts included, and the filter smooths it.
Updates use the Joseph form; innovations and the covariance go into the results.
"""

from typing import NamedTuple

import numpy as np

from airshipsim.jit import block, kernel

PITOT_MIN_AIRSPEED = 1.0  # m/s


class WindFilter(NamedTuple):
    """Filter settings (variances in (m/s)^2, rates in (m/s)^2 per second)."""

    gust_rates: np.ndarray  # (3, 3) Q_g, the turbulence's random-walk rates per unit airspeed, NED, (m/s)^2/s per m/s
    convection_speed: np.ndarray  # (n + 1,) or (1,): V, the gusts' convection speed at each step, m/s
    q_horizontal: float  # random-walk rate of the horizontal mean wind beyond the gusts
    q_vertical: float
    r_pitot: float  # Pitot (or air-data) plus GPS-velocity noise, per axis
    r_vertical: float  # zero vertical wind pseudo-measurement (Pitot only)
    air_data: int  # 1: a three-axis air-data probe: every wind component is measured


@block
def wind_predict(P_cov, filt, k, dt):
    """Random-walk prediction over step ``k`` of ``dt`` s: ``P <- P + (Q_g V_k + Q_d) dt``."""
    V = filt.convection_speed[min(k, filt.convection_speed.shape[0] - 1)]
    for i in range(3):
        for j in range(3):
            P_cov[i, j] += filt.gust_rates[i, j] * V * dt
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


@block
def wind_update(w, P_cov, filt, S, v_ground, air, innovation, FW):
    """The measurement updates at a Pitot (or air-data) sample, ``air`` the measured body air
    velocity (only its x component, the Pitot's, without an air-data probe); ``innovation``
    receives ``(residual, variance)`` of the first update (NaN when the Pitot was not used)."""
    innovation[0] = np.nan
    innovation[1] = np.nan
    H = FW.H
    if filt.air_data:  # w = v_g - S^T v_a, one scalar update per NED axis
        for axis in range(3):
            measured = v_ground[axis] - (S[0, axis] * air[0] + S[1, axis] * air[1] + S[2, axis] * air[2])
            for j in range(3):
                H[j] = 1.0 if j == axis else 0.0
            residual = measured - w[axis]
            variance = joseph_update(w, P_cov, residual, filt.r_pitot, FW)
            if axis == 0:
                innovation[0] = residual
                innovation[1] = variance
        return
    u_pitot = air[0]
    if u_pitot >= PITOT_MIN_AIRSPEED:
        predicted = 0.0
        for j in range(3):
            predicted += S[0, j] * (v_ground[j] - w[j])
            H[j] = -S[0, j]
        innovation[0] = u_pitot - predicted
        innovation[1] = joseph_update(w, P_cov, innovation[0], filt.r_pitot, FW)
    H[0] = 0.0
    H[1] = 0.0
    H[2] = 1.0
    joseph_update(w, P_cov, -w[2], filt.r_vertical, FW)
