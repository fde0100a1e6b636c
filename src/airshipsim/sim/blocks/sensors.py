"""The sensors block: what the airship measures of its state (physics.md 4).

Kinds (``configuration.sensing``):

* ``ideal`` (:data:`TRUE_STATE`): the true state, noise-free;
* ``measured`` (:data:`NAVIGATION`): GPS fixes of position and ground velocity every
  ``gps_every`` steps (the position dead-reckoned between fixes), attitude with small-rotation
  noise, gyro rates and the air-data probe's (or Pitot's) body air velocity, each with its noise
  table drawn from the run's seed: one row per fix for the GPS, one per step for the others.

Contract: :func:`sense` fills ``eta_hat`` and the body rates ``x_hat[3:6]`` of the
:class:`~airshipsim.sim.blocks.signals.Signals`, and the raw measurements the estimator uses in
:class:`SensorWork` (the fix, the measured rotation, the measured air velocity).  The law's air
velocity ``x_hat[0:3]`` is the estimator's (it may need the wind estimate).  Records ``x_hat`` and
``eta_hat`` (:func:`record_sensors`).
"""

import math
from typing import NamedTuple

import numpy as np

from airshipsim.jit import block, kernel
from airshipsim.memory import arrays_in_one_block
from airshipsim.model.frames import earth_to_body, normalize_quaternion
from airshipsim.normals import standard_normals
from airshipsim.sim.integrate import copy_into

TRUE_STATE, NAVIGATION = 0, 1
KINDS = {"ideal": TRUE_STATE, "measured": NAVIGATION}  # configuration.sensing -> kind (the registry)


class SensorParams(NamedTuple):
    kind: int  # TRUE_STATE or NAVIGATION
    air_data: int  # 1: the law's air velocity is the measured one (an air-data probe; always with TRUE_STATE)
    gps_every: int  # steps between GPS fixes
    gps_noise: np.ndarray  # (n // gps_every + 1, 6) position and velocity noise of each fix, m and m/s
    air_noise: np.ndarray  # (n + 1, 3) m/s, air-data probe (its x component is the Pitot's)
    attitude_noise: np.ndarray  # (n + 1, 3) small rotations, rad
    gyro_noise: np.ndarray  # (n + 1, 3) rad/s


class SensorWork(NamedTuple):
    gps: np.ndarray  # (6,) last fix: NED position (m) and ground velocity (m/s)
    S: np.ndarray  # (3, 3) earth-to-body rotation of the measured attitude
    S_true: np.ndarray  # (3, 3) the true one at the step's start
    air: np.ndarray  # (3,) measured body air velocity (m/s)


def make_sensor_work() -> SensorWork:
    return SensorWork(np.zeros(6), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(3))


def make_sensors(scenario, kind: str, dt: float, n: int, rng) -> SensorParams:
    """The sensors of ``scenario`` (``kind`` its resolved ``configuration.sensing``): ``measured``
    draws from ``rng`` the noise tables of the GPS fixes (every ``gps_every`` step boundaries) and
    of the ``n + 1`` step boundaries for the others: a step's 15 noise values drawn but read only at
    a fix made 0.29 M of a 3-D mission's 0.99 M normal numbers."""
    s = scenario.sensors
    if KINDS[kind] == TRUE_STATE:
        z3, z6 = np.zeros((1, 3)), np.zeros((1, 6))
        return SensorParams(TRUE_STATE, 1, 1, z6, z3, z3, z3)
    scales = (np.array([s.gps_position_noise] * 3 + [s.gps_velocity_noise] * 3), np.full(3, s.pitot_noise),
              np.full(3, math.radians(s.attitude_noise_deg)), np.full(3, s.gyro_noise))
    gps_every = every(s.gps_rate, dt)
    rows = (n // gps_every + 1, n + 1, n + 1, n + 1)
    tables = arrays_in_one_block([(m, len(scale)) for m, scale in zip(rows, scales)])  # one block: in huge pages
    return SensorParams(NAVIGATION, int(s.air_data), gps_every,
                        *[noise_table(rng, scale, table) for scale, table in zip(scales, tables)])


def noise_table(rng, scale, out):
    """``out`` (m, len(scale)) filled with noise, column ``j`` of standard deviation ``scale[j]``: the
    values of ``rng.standard_normal((m, len(scale))) * scale``, drawn by
    :func:`airshipsim.normals.standard_normals`."""
    _scale_columns(standard_normals(rng, out=out), scale)
    return out


@kernel
def _scale_columns(noise, scale):
    """``noise *= scale``, the same products: NumPy's broadcast over three or six columns goes a
    row at a time."""
    for i in range(noise.shape[0]):
        for j in range(noise.shape[1]):
            noise[i, j] *= scale[j]


def every(rate_hz: float, dt: float) -> int:
    """Steps of ``dt`` seconds between samples at ``rate_hz`` (at least 1)."""
    return max(1, int(round(1.0 / (rate_hz * dt))))


@block
def true_state(X, bus, SW):
    """:data:`TRUE_STATE`: the law sees the state itself."""
    for i in range(3):
        SW.air[i] = X[i]
        bus.x_hat[3 + i] = X[3 + i]
    for i in range(7):
        bus.eta_hat[i] = X[6 + i]


@block
def navigation(Sp, X, k, dt, wind_true, bus, SW):
    """:data:`NAVIGATION`: GPS (dead-reckoned between fixes), noisy attitude, gyro and air data."""
    S_true, gps = SW.S_true, SW.gps
    since_fix = (k % Sp.gps_every) * dt
    if k % Sp.gps_every == 0:
        fix = k // Sp.gps_every
        for i in range(3):
            gps[i] = X[6 + i] + Sp.gps_noise[fix, i]
            gps[3 + i] = (S_true[0, i] * X[0] + S_true[1, i] * X[1] + S_true[2, i] * X[2] + wind_true[i]
                          + Sp.gps_noise[fix, 3 + i])
    for i in range(3):  # position dead-reckoned from the last fix
        bus.eta_hat[i] = gps[i] + gps[3 + i] * since_fix
    q_hat = bus.eta_hat[3:7]
    dphi = Sp.attitude_noise[k]
    q = X[9:13]
    q_hat[0] = q[0] - 0.5 * (q[1] * dphi[0] + q[2] * dphi[1] + q[3] * dphi[2])
    q_hat[1] = q[1] + 0.5 * (q[0] * dphi[0] + q[2] * dphi[2] - q[3] * dphi[1])
    q_hat[2] = q[2] + 0.5 * (q[0] * dphi[1] - q[1] * dphi[2] + q[3] * dphi[0])
    q_hat[3] = q[3] + 0.5 * (q[0] * dphi[2] + q[1] * dphi[1] - q[2] * dphi[0])
    normalize_quaternion(q_hat)
    earth_to_body(q_hat, SW.S)
    for i in range(3):
        SW.air[i] = X[i] + Sp.air_noise[k, i]
        bus.x_hat[3 + i] = X[3 + i] + Sp.gyro_noise[k, i]


@block
def sense(Sp, X, k, dt, wind_true, bus, SW):
    """The measurements at step ``k`` of the state ``X`` in the true wind ``wind_true`` (NED, m/s);
    also the true rotation ``SW.S_true`` (the diagnostics' and the GPS's)."""
    earth_to_body(X[9:13], SW.S_true)
    if Sp.kind == TRUE_STATE:
        true_state(X, bus, SW)
    elif Sp.kind == NAVIGATION:
        navigation(Sp, X, k, dt, wind_true, bus, SW)


@block
def record_sensors(k, bus, rec):
    """The sensors' record fields at step ``k`` (``x_hat`` once the estimator completed it), if kept."""
    if rec.x_hat.shape[0] > 0:
        copy_into(bus.x_hat, rec.x_hat[k])
        copy_into(bus.eta_hat, rec.eta_hat[k])
