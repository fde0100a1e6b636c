"""The sensors block: what the airship measures of its state (physics.md 4).

Kinds (``configuration.sensing``):

* ``ideal`` (``TRUE_STATE``): the true state, noise-free;
* ``measured`` (``NAVIGATION``): GPS fixes of position and ground velocity every
  ``gps_every`` steps, attitude with small-rotation noise, gyro rates and the air-data probe's
  (or Pitot's) body air velocity, each with its noise table drawn from the run's seed: one row per
  fix for the GPS, one per step for the others; and the optional measurement models of the
  ``sensors`` room (a barometer, ``airshipsim.sensors.barometer``), each drawing from its own
  stream.

Contract: with the true state, ``sense`` fills ``eta_hat`` and the body rates ``x_hat[3:6]``
of the ``Signals`` itself; measured, it leaves the raw
measurements in ``SensorWork`` (the fix, the measured attitude and rotation, the gyros, the
air velocity, the barometer's reading, the added sensors' readings) for the navigation block
(``airshipsim.sim.blocks.navigation``: ``eta_hat``, ``x_hat[3:6]``) and the estimator (the
wind, the law's air velocity ``x_hat[0:3]``).  Records ``x_hat`` and ``eta_hat`` and, with a
barometer, ``baro_altitude``, and with added sensors their ``readings`` (``record_sensors``).
"""

import math
from typing import ClassVar, NamedTuple

import numpy as np
from pydantic import model_validator

from airshipsim.callbacks import call_at
from airshipsim.io.tables import WithAdded, key
from airshipsim.jit import block, kernel
from airshipsim.memory import arrays_in_one_block
from airshipsim.model.frames import earth_to_body, normalize_quaternion
from airshipsim.model.ranges import MAX_RATE, MIN_RATE
from airshipsim.model.state import AIR_VELOCITY, POSE, POSITION, QUATERNION, RATES
from airshipsim.normals import standard_normals
from airshipsim.sensors.barometer import NO_BAROMETER, Barometer, BarometerParams, barometer_altitude, make_barometer
from airshipsim.sensors.registry import ADDRESS, NO_SENSORS, PARAMS, SENSORS, START, WIDTH, added_sensors
from airshipsim.sensors.sampling import every
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.integrate import copy_into
from airshipsim.sim.record import RESULT_VARIABLES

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
    barometer: BarometerParams  # sensors/barometer.py (every = 0: none)
    added: np.ndarray  # (sensors, 4) int64: the added sensors' callbacks (sensors/registry.py::AddedSensors)
    dt: float  # the step (s): an added sensor's reading is given the time


class SensorWork(NamedTuple):
    gps: np.ndarray  # (6,) last fix: NED position (m) and ground velocity (m/s)
    S: np.ndarray  # (3, 3) earth-to-body rotation of the measured attitude
    S_true: np.ndarray  # (3, 3) the true one at the step's start
    air: np.ndarray  # (3,) measured body air velocity (m/s)
    q: np.ndarray  # (4,) measured attitude quaternion
    rates: np.ndarray  # (3,) the gyros' body rates (rad/s)
    baro: np.ndarray  # (1,) the barometer's altitude reading at this step (m; NaN: no sample)
    readings: np.ndarray  # (width,) the added sensors' readings at this step, in the order of their names


def make_sensor_work(readings: int = 0) -> SensorWork:
    """The sensors' work, with ``readings`` columns for the added sensors."""
    return SensorWork(np.zeros(6), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros(3), np.zeros(4), np.zeros(3),
                      np.full(1, np.nan), np.full(readings, np.nan))


def added_tables(table, kind: str) -> dict:
    """The tables of the added sensors the ``[sensors]`` ``table`` flies with the sensing ``kind``
    (none with the true state), in the order of their names."""
    return table.added if KINDS[kind] == NAVIGATION else {}


def make(table: "Sensors", context: BuildContext) -> tuple[SensorParams, SensorWork]:
    """The sensors of the ``[sensors]`` ``table`` with the sensing of ``context.configuration``,
    and their work (the block's contract, ``sim/blocks/context.py``).

    ``measured`` draws from ``context.noise`` the noise tables of the GPS fixes (every
    ``gps_every`` step boundaries) and of the ``n + 1`` step boundaries for the attitude, the
    gyros and the air data (drawing a step's values only at a fix would change every seeded
    result); the barometer and each added sensor draw from their own streams of ``context.seed``
    (the added sensors' callbacks go to ``context.held``)."""
    dt, n, kind = context.dt, context.n, context.configuration.sensing
    added = added_sensors(added_tables(table, kind), dt, n, context.seed)
    context.held.extend(added.held)
    work = make_sensor_work(added.width)
    if KINDS[kind] == TRUE_STATE:
        z3, z6 = np.zeros((1, 3)), np.zeros((1, 6))
        return SensorParams(TRUE_STATE, 1, 1, z6, z3, z3, z3, NO_BAROMETER, NO_SENSORS.table, dt), work
    scales = (np.array([table.gps_position_noise] * 3 + [table.gps_velocity_noise] * 3),
              np.full(3, table.pitot_noise), np.full(3, math.radians(table.attitude_noise_deg)),
              np.full(3, table.gyro_noise))
    gps_every = every(table.gps_rate, dt)
    rows = (n // gps_every + 1, n + 1, n + 1, n + 1)
    tables = arrays_in_one_block([(m, len(scale)) for m, scale in zip(rows, scales)])  # one block: in huge pages
    return SensorParams(NAVIGATION, int(table.air_data), gps_every,
                        *[noise_table(context.noise, scale, noise) for scale, noise in zip(scales, tables)],
                        make_barometer(table.barometer, dt, n, context.seed), added.table, dt), work


def noise_table(rng, scale, out):
    """``out`` (m, len(scale)) filled with noise, column ``j`` of standard deviation ``scale[j]``: the
    values of ``rng.standard_normal((m, len(scale))) * scale``, drawn by
    ``airshipsim.normals.standard_normals``."""
    _scale_columns(standard_normals(rng, out=out), scale)
    return out


@kernel
def _scale_columns(noise, scale):
    """``noise *= scale``, the same products: NumPy's broadcast over three or six columns goes a
    row at a time."""
    for i in range(noise.shape[0]):
        for j in range(noise.shape[1]):
            noise[i, j] *= scale[j]


@block
def true_state(X, bus, sensor_work):
    """``TRUE_STATE``: the law sees the state itself."""
    air, rates, pose = X[AIR_VELOCITY], X[RATES], X[POSE]
    for i in range(3):
        sensor_work.air[i] = air[i]
        bus.x_hat[3 + i] = rates[i]
    for i in range(7):
        bus.eta_hat[i] = pose[i]


@block
def measured(sensor_params, added, X, k, wind_true, sensor_work):
    """``NAVIGATION``: the GPS fix (at a fix), the noisy attitude, gyros, air data and the
    optional sensors into ``sensor_work``, and the readings of the sensors added from outside if
    the flight has them (``added``, a constant of the loop's kernel)."""
    S_true, gps = sensor_work.S_true, sensor_work.gps
    air, rates, position = X[AIR_VELOCITY], X[RATES], X[POSITION]
    if k % sensor_params.gps_every == 0:
        fix = k // sensor_params.gps_every
        for i in range(3):
            gps[i] = position[i] + sensor_params.gps_noise[fix, i]
            gps[3 + i] = (S_true[0, i] * air[0] + S_true[1, i] * air[1] + S_true[2, i] * air[2] + wind_true[i]
                          + sensor_params.gps_noise[fix, 3 + i])
    q_hat = sensor_work.q
    dphi = sensor_params.attitude_noise[k]
    q = X[QUATERNION]
    q_hat[0] = q[0] - 0.5 * (q[1] * dphi[0] + q[2] * dphi[1] + q[3] * dphi[2])
    q_hat[1] = q[1] + 0.5 * (q[0] * dphi[0] + q[2] * dphi[2] - q[3] * dphi[1])
    q_hat[2] = q[2] + 0.5 * (q[0] * dphi[1] - q[1] * dphi[2] + q[3] * dphi[0])
    q_hat[3] = q[3] + 0.5 * (q[0] * dphi[2] + q[1] * dphi[1] - q[2] * dphi[0])
    normalize_quaternion(q_hat)
    earth_to_body(q_hat, sensor_work.S)
    for i in range(3):
        sensor_work.air[i] = air[i] + sensor_params.air_noise[k, i]
        sensor_work.rates[i] = rates[i] + sensor_params.gyro_noise[k, i]
    baro = sensor_params.barometer
    sensor_work.baro[0] = barometer_altitude(baro, X, k) if baro.every > 0 and k % baro.every == 0 else np.nan
    if added:
        callbacks, readings = sensor_params.added, sensor_work.readings
        for j in range(callbacks.shape[0]):  # an added sensor's reading: its C callback (sensors/registry.py)
            start, width = callbacks[j, START], callbacks[j, WIDTH]
            call_at(callbacks[j, ADDRESS], callbacks[j, PARAMS], (k * sensor_params.dt, k, X, readings[start:start + width]))


@block
def sense(sensor_params, truth, added, X, k, wind_true, bus, sensor_work):
    """The measurements at step ``k`` of the state ``X`` in the true wind ``wind_true`` (NED, m/s);
    also the true rotation ``sensor_work.S_true`` (the diagnostics' and the GPS's).  ``truth``, a constant
    of the loop's kernel (``closed_loop.Shape``), says that ``sensor_params.kind`` is ``TRUE_STATE``, and
    ``added`` that sensors added from outside fly."""
    earth_to_body(X[QUATERNION], sensor_work.S_true)
    if truth or sensor_params.kind == TRUE_STATE:
        true_state(X, bus, sensor_work)
    elif sensor_params.kind == NAVIGATION:
        measured(sensor_params, added, X, k, wind_true, sensor_work)


@block
def record_sensors(k, bus, sensor_work, rec):
    """The sensors' record fields at step ``k`` (``x_hat`` once the estimator completed it), if kept."""
    if rec.x_hat.shape[0] > 0:
        copy_into(bus.x_hat, rec.x_hat[k])
        copy_into(bus.eta_hat, rec.eta_hat[k])
    if rec.baro_altitude.shape[0] > 0:
        rec.baro_altitude[k] = sensor_work.baro[0]
    if rec.readings.shape[0] > 0:
        copy_into(sensor_work.readings, rec.readings[k])


class Sensors(WithAdded):
    """``[sensors]``; a sensor added with ``sensors/registry.py::register_sensor`` flies with its
    ``[sensors.NAME]`` table (measured sensing)."""

    added_what, registered_by = "sensor", "airshipsim.sensors.registry.register_sensor"
    removed_keys: ClassVar[dict[str, str]] = {
        "pitot_rate": "the air data is sampled every step and the wind filter updates at each GPS fix "
                      "(sensors.gps_rate)"}
    gps_rate: float = key(4.0, "Hz", "GPS fixes (physics.md 4; from one in 100 s to 1000 a second)", ge=MIN_RATE,
                          le=MAX_RATE)
    gps_position_noise: float = key(0.3, "m", "GPS position noise, standard deviation per axis (at most 100 m)",
                                    ge=0, le=100)
    gps_velocity_noise: float = key(0.1, "m/s", "GPS velocity noise, standard deviation per axis (at most 10 m/s)",
                                    ge=0, le=10)
    pitot_noise: float = key(0.1, "m/s", "Pitot noise (also the air-data probe's, per axis; at most 10 m/s)", ge=0,
                             le=10)
    air_data: bool = key(True, "", "a three-axis air-data probe gives the law v_a (the paper's x) and the "
                         "estimator every wind component; false: Pitot only, v_a = S (v_g - w_hat)")
    attitude_noise_deg: float = key(0.2, "deg", "attitude noise, standard deviation per axis (at most 30 deg)", ge=0,
                                    le=30)
    gyro_noise: float = key(0.005, "rad/s", "gyro noise, standard deviation per axis (at most 1 rad/s)", ge=0, le=1)
    barometer: Barometer | None = None

    @classmethod
    def added_tables(cls):
        return {name: model.table for name, model in SENSORS.items()}

    @model_validator(mode="after")
    def _added_sensors_name_new_variables(self):
        taken = {v.name for v in RESULT_VARIABLES}
        for name in self.added:
            if name in taken:
                raise ValueError(f"sensor {name!r} would be a result variable the result already has: register "
                                 f"it by another name")
        return self
