"""The estimator block: the wind the law uses, and the air velocity it sees.

Kinds (``configuration.estimator``):

* ``false`` (``TRUE_WIND``): the law is given the true wind;
* ``true`` (``KALMAN``): the Kalman wind filter of ``airshipsim.wind.estimator``, a
  random-walk prediction every step and the Pitot (or air-data) update at every GPS fix
  (``update_every`` steps), from the fix, the measured rotation and air velocity.

Contract: ``estimate`` reads the ``SensorWork`` and
writes ``wind_hat`` and the law's air velocity ``x_hat[0:3]`` of the
``Signals``: the measured one with an air-data probe (or the
true state), else ``S (v_g - w_hat)`` from the fix and the estimate.  Records ``wind_est``,
``P_diag`` and ``innovation`` (``record_estimator``).
"""

from typing import ClassVar, Literal, NamedTuple

import numpy as np
from pydantic import field_validator

from airshipsim.estimators.registry import NAVIGATORS, navigation_kinds
from airshipsim.io.tables import WithAdded, key
from airshipsim.jit import block
from airshipsim.model.ranges import MAX_WIND
from airshipsim.sensors.sampling import every
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.blocks.sensors import KINDS as SENSING_KINDS
from airshipsim.sim.blocks.sensors import TRUE_STATE
from airshipsim.sim.integrate import copy_into
from airshipsim.wind.estimator import FilterWork, WindFilter, make_filter_work, wind_predict, wind_update
from airshipsim.wind.mean import MeanWind

TRUE_WIND, KALMAN = 0, 1
KINDS = {False: TRUE_WIND, True: KALMAN}  # configuration.estimator -> kind (the registry)


class EstimatorParams(NamedTuple):
    kind: int  # TRUE_WIND or KALMAN
    update_every: int  # steps between updates: the GPS fixes'
    wind_filter: WindFilter


class EstimatorWork(NamedTuple):
    w_est: np.ndarray  # (3,) Kalman estimate, NED (m/s)
    P_cov: np.ndarray  # (3, 3) its covariance, (m/s)^2
    innovation: np.ndarray  # (2,) first innovation (m/s) and its variance at this step's update (NaN: none)
    FW: FilterWork


def make(table: "Estimator", context: BuildContext) -> tuple[EstimatorParams, EstimatorWork]:
    """The wind estimator of the ``[estimator]`` ``table`` (on with ``context.configuration
    .estimator``; a law that sees the true state is given the true wind) in the gusts of
    ``context.wind`` (the WindPlan), and its initial state (the block's contract,
    ``sim/blocks/context.py``).

    Its noise levels are the sensors' (the ``[sensors]`` table) and the turbulence's own
    (docs/control.md, "The wind filter's noise levels"): ``R`` the GPS velocity's and the air
    data's variances, ``Q`` the gusts' random-walk rates plus the mean wind's drift, the start's
    covariance the gusts' variances (a start from the mean wind of the ``[wind]`` table) plus
    ``initial_sigma^2``."""
    s, w, e, cfg = context.scenario.sensors, context.scenario.wind, table, context.configuration
    gusts = context.wind.dryden
    gust_rates, covariance = np.zeros((3, 3)), np.eye(3) * e.initial_sigma**2
    if gusts is not None:
        gust_rates = gusts.random_walk_rates(w.from_deg)
        if e.initial == "mean-wind":
            covariance += gusts.covariance(w.from_deg)
    filt = WindFilter(gust_rates, context.wind.convection, e.q_horizontal, e.q_vertical,
                      s.pitot_noise**2 + s.gps_velocity_noise**2, e.r_vertical, int(s.air_data))
    kind = TRUE_WIND if SENSING_KINDS[cfg.sensing] == TRUE_STATE else KINDS[cfg.estimator]
    work = EstimatorWork(np.zeros(3), covariance, np.zeros(2), make_filter_work())
    if e.initial == "mean-wind":
        work.w_est[:] = MeanWind(w.speed, w.from_deg).sample(np.zeros(1))[0]
    return EstimatorParams(kind, every(s.gps_rate, context.dt), filt), work


@block
def estimate(estimator_params, sensor_params, truth, k, dt, wind_true, bus, sensor_work, estimator_work):
    """The wind estimate ``bus.wind_hat`` and the law's air velocity ``bus.x_hat[0:3]`` at step
    ``k`` from the sensors' measurements (``sensor_params.air_data``: theirs is the law's air velocity).
    ``truth``, a constant of the loop's kernel (``closed_loop.Shape``), says that ``estimator_params.kind`` is
    ``TRUE_WIND``."""
    if truth or estimator_params.kind == TRUE_WIND:
        for i in range(3):
            bus.wind_hat[i] = wind_true[i]
    elif estimator_params.kind == KALMAN:
        wind_predict(estimator_work.P_cov, estimator_params.wind_filter, k, dt)
        if k % estimator_params.update_every == 0:
            wind_update(estimator_work.w_est, estimator_work.P_cov, estimator_params.wind_filter, sensor_work.S,
                        sensor_work.gps[3:6], sensor_work.air, estimator_work.innovation, estimator_work.FW)
        else:
            estimator_work.innovation[0] = estimator_work.innovation[1] = np.nan
        for i in range(3):
            bus.wind_hat[i] = estimator_work.w_est[i]
    S, gps = sensor_work.S, sensor_work.gps
    for i in range(3):
        if sensor_params.air_data:  # the paper's x: measured air velocity
            bus.x_hat[i] = sensor_work.air[i]
        else:  # v_a = S (v_g - w_hat)
            bus.x_hat[i] = (S[i, 0] * (gps[3] - bus.wind_hat[0]) + S[i, 1] * (gps[4] - bus.wind_hat[1])
                            + S[i, 2] * (gps[5] - bus.wind_hat[2]))


@block
def record_estimator(k, bus, estimator_work, rec):
    """The estimator's record fields at step ``k``, if kept."""
    if rec.wind_est.shape[0] > 0:
        copy_into(bus.wind_hat, rec.wind_est[k])
        copy_into(estimator_work.innovation, rec.innovation[k])
        for i in range(3):
            rec.P_diag[k, i] = estimator_work.P_cov[i, i]


class Estimator(WithAdded):
    """``[estimator]``; a navigation estimator added with ``estimators/registry.py::register_navigation``
    may have its ``[estimator.NAME]`` table."""

    added_what, registered_by = "navigation estimator", "airshipsim.estimators.registry.register_navigation"
    removed_keys: ClassVar[dict[str, str]] = {
        "q_air_data": "the wind filter takes the gusts' rates from [wind.turbulence]; estimator.q_horizontal "
                      "and q_vertical add the mean wind's drift"}
    q_horizontal: float = key(1e-3, "(m/s)^2/s", "random walk of the horizontal mean wind, beyond the turbulence's "
                              "own rates, which the filter takes from [wind.turbulence] (an assumption: 0.3 m/s of "
                              "drift in 100 s)", gt=0, le=100)
    q_vertical: float = key(1e-3, "(m/s)^2/s", "random walk of the vertical mean wind, beyond the turbulence's",
                            gt=0, le=100)
    r_vertical: float = key(0.25, "(m/s)^2", "variance of the vertical pseudo-measurement (Pitot only)", gt=0,
                            le=400)
    initial_sigma: float = key(0.5, "m/s", "initial standard deviation of the estimate beyond the gusts' (a start "
                               "from the mean wind adds their variances; at most 20 m/s)", gt=0, le=MAX_WIND)
    initial: Literal["mean-wind", "zero"] = key(
        "mean-wind", "", "start from the mean wind (converged during a pre-flight hover) or from 0")
    navigation: str = key(
        "dead-reckoning", "", "the position the law sees: the last GPS fix advanced at its velocity "
        "('dead-reckoning'), or with its Down fused with a barometer's in a Kalman filter ('gps-barometer', needs "
        "[sensors.barometer]; sim/blocks/navigation.py), or an estimator added with "
        "estimators/registry.py::register_navigation")

    @field_validator("navigation")
    @classmethod
    def _a_known_navigation(cls, name):
        if name not in navigation_kinds():
            raise ValueError(f"expected one of {', '.join(repr(k) for k in navigation_kinds())}")
        return name

    @classmethod
    def added_tables(cls):
        return {name: estimator.table for name, estimator in NAVIGATORS.items()}
