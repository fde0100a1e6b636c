"""The navigation block: the position, attitude and body rates the law sees (``eta_hat``,
``x_hat[3:6]``), from the sensors' measurements.

Kinds (``estimator.navigation``; with ``configuration.sensing = "ideal"`` the sensors give the
true state and this block does nothing):

* ``dead-reckoning`` (``DEAD_RECKONING``): the position of the last GPS fix advanced at its
  velocity, the measured attitude, the gyros' rates;
* ``gps-barometer`` (``GPS_BAROMETER``): the same, its Down position the altitude filter's
  (``airshipsim.estimators.altitude``: the GPS and the barometer fused);
* an estimator added from outside the package (``ADDED``, ``airshipsim.estimators.registry``):
  the dead reckoning, then the estimator's update, called back at its C address.

Contract: ``navigate`` reads the ``SensorWork`` and writes
``eta_hat`` and ``x_hat[3:6]`` of the ``Signals``; its state
is its ``NavigationWork``.  It records nothing of its own (``eta_hat`` is the sensors').
"""

from typing import NamedTuple

from airshipsim.callbacks import call_at
from airshipsim.estimators.altitude import (
    AltitudeFilter,
    AltitudeWork,
    altitude_predict,
    altitude_start,
    altitude_update,
    make_altitude_work,
)
from airshipsim.estimators.registry import NavigationContext, added_navigation
from airshipsim.jit import block
from airshipsim.sensors.registry import reading_columns
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.blocks.estimator import Estimator
from airshipsim.sim.blocks.sensors import TRUE_STATE

DEAD_RECKONING, GPS_BAROMETER, ADDED = 0, 1, 2
KINDS = {"dead-reckoning": DEAD_RECKONING, "gps-barometer": GPS_BAROMETER}  # estimator.navigation -> kind


class NavigationParams(NamedTuple):
    kind: int  # DEAD_RECKONING, GPS_BAROMETER or ADDED
    altitude: AltitudeFilter
    address: int  # ADDED: the estimator's C callback (estimators/registry.py; 0: none)
    params: int  # ADDED: the address of its parameters' words


class NavigationWork(NamedTuple):
    altitude: AltitudeWork


def make(table: Estimator, context: BuildContext) -> tuple[NavigationParams, NavigationWork]:
    """The navigation ``estimator.navigation`` of the ``[estimator]`` ``table`` names, on the
    drawn ``context.sensors`` and the ``[sensors]`` table's noise levels, and its state (the
    block's contract, ``sim/blocks/context.py``).  An added estimator is made with its
    ``[estimator.NAME]`` table and its own context; what the loop reads at its addresses goes to
    ``context.held``."""
    s, name, sensors = context.scenario.sensors, table.navigation, context.sensors
    baro = sensors.barometer
    gps_period = 1.0 / s.gps_rate
    altitude = AltitudeFilter(s.gps_position_noise**2, baro.noise_variance, s.gps_velocity_noise**2 * gps_period,
                              baro.bias_walk_variance, baro.initial_bias_variance)
    work = NavigationWork(make_altitude_work())
    if sensors.kind == TRUE_STATE:  # the true state needs no estimate
        return NavigationParams(DEAD_RECKONING, altitude, 0, 0), work
    if name in KINDS:
        return NavigationParams(KINDS[name], altitude, 0, 0), work
    added_context = NavigationContext(context.dt, context.n, context.seed, sensors.gps_every, s,
                                      reading_columns(s.added))
    address, params, held = added_navigation(name, table.added.get(name), added_context)
    context.held.extend(held)
    return NavigationParams(ADDED, altitude, address, params), work


@block
def dead_reckoning(sensor_params, k, dt, bus, sensor_work):
    """``DEAD_RECKONING``: the last fix's position advanced at its velocity over the time since
    it, the measured attitude and the gyros."""
    gps = sensor_work.gps
    since_fix = (k % sensor_params.gps_every) * dt
    for i in range(3):
        bus.eta_hat[i] = gps[i] + gps[3 + i] * since_fix
    for i in range(4):
        bus.eta_hat[3 + i] = sensor_work.q[i]
    for i in range(3):
        bus.x_hat[3 + i] = sensor_work.rates[i]


@block
def gps_barometer(navigation_params, sensor_params, k, dt, bus, sensor_work, navigation_work):
    """``GPS_BAROMETER``: the dead reckoning with the altitude filter's Down: started at the
    first fix, updated at each fix and each barometer sample, predicted over the step."""
    AW, Af, baro = navigation_work.altitude, navigation_params.altitude, sensor_params.barometer
    if k % sensor_params.gps_every == 0:
        if AW.started[0] == 0.0:
            altitude_start(Af, AW, sensor_work.gps[2])
        else:
            altitude_update(AW, sensor_work.gps[2], 1.0, 0.0, Af.gps_variance)
    if k % baro.every == 0:
        altitude_update(AW, sensor_work.baro[0], -1.0, 1.0, Af.baro_variance)
    bus.eta_hat[2] = AW.x[0]
    altitude_predict(Af, AW, sensor_work.gps[5], dt)


@block
def navigate(navigation_params, sensor_params, truth, added, k, dt, bus, sensor_work, navigation_work):
    """``eta_hat`` and ``x_hat[3:6]`` at step ``k`` from the measurements in ``sensor_work`` (none if the
    sensors are the true state: ``sensor_params.kind``, or ``truth``, a constant of the loop's kernel);
    an added estimator's update only in a kernel of flights with ``added`` blocks (a constant too)."""
    if truth or sensor_params.kind == TRUE_STATE:
        return
    dead_reckoning(sensor_params, k, dt, bus, sensor_work)
    if navigation_params.kind == GPS_BAROMETER:
        gps_barometer(navigation_params, sensor_params, k, dt, bus, sensor_work, navigation_work)
    elif added and navigation_params.kind == ADDED:
        sw = sensor_work
        call_at(navigation_params.address, navigation_params.params,
                (k * dt, int(k % sensor_params.gps_every == 0), sw.gps, sw.q, sw.rates, sw.air, sw.baro, sw.readings,
                 bus.eta_hat, bus.x_hat))
