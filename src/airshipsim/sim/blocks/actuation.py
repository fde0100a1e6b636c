"""The actuation block: what the law's command becomes before it acts on the airship.

Kinds (``actuation.mode``, ``airshipsim.model.inputs.MODES``):

* ``wrench`` (``WRENCH_MODE``): the wrench itself, with the attitude priority (or per-axis
  clipping), saturation at the wrench limits and a first-order lag per axis.  The limits are the
  paper's fixed ones (``actuation.limits = "paper"``) or what the actuators can give each axis at
  the measured state (``"actuators"``: ``axis_reach``, which
  grows with the airspeed for the tail surfaces);
* ``actuator`` (``ACTUATOR_MODE``): the wrench, bounded by the actuators' reach with the same
  attitude priority, allocated to the ten actuators
  (``airshipsim.model.allocation.allocate_grouped``; or ten actuator commands from outside the
  loop), with the tilt hold of idle thrusters, saturation and the actuators' lags; the wrench
  acting is the actuators' on the true state.

Contract: ``actuate`` reads ``f_cmd`` (and ``x_hat`` for the allocation) of the
``Signals`` and writes the lagged input ``actuation_work.lagged`` and
``f_acting``; ``held_input`` is what the plant integrates.  Records ``f`` and ``f_demand``, and in actuator
mode ``u_cmd``, ``u`` and ``alloc_error`` (``record_actuation``).  The ideal configuration's continuous law bypasses it
(no saturation, no lag).
"""

from typing import Literal, NamedTuple

import numpy as np
from pydantic import model_validator

from airshipsim.io.errors import InputError
from airshipsim.io.tables import Strict, key
from airshipsim.jit import block, kernel
from airshipsim.model.allocation import (
    ALLOCATION_GAMMA,
    AllocationWork,
    allocate_grouped,
    axis_reach,
    grouped_bounds,
    grouped_effectiveness,
    grouping_matrix,
    make_allocation_work,
)
from airshipsim.model.dynamics import air_density
from airshipsim.model.inputs import ACTUATOR_MODE, MODES, WRENCH_MODE
from airshipsim.model.propulsion import actuator_wrench
from airshipsim.model.state import VELOCITY
from airshipsim.sim.blocks.context import BuildContext
from airshipsim.sim.integrate import copy_into, lag_decay, lag_step, max_steps, periodic_channels, saturate


class ActuationParams(NamedTuple):
    mode: int  # WRENCH_MODE or ACTUATOR_MODE (the kind)
    continuous: int  # 1: law evaluated at each RK4 stage (no saturation, no lag): the block is bypassed
    low: np.ndarray  # saturation (6 wrench or 10 actuators)
    high: np.ndarray
    decay: np.ndarray  # exp(-dt / tau) of the lag (0: none)
    periodic: np.ndarray  # int, 1: an angle lagged along the shortest arc (full-circle tilts)
    max_step: np.ndarray  # the largest change of each input in a step (the tilt servos' rate limit; inf: none)
    grouping: np.ndarray  # (10, n_g) allocation grouping matrix
    nu_low: np.ndarray  # (n_g,)
    nu_high: np.ndarray
    weights: np.ndarray  # (6,) wrench-axis weights
    gamma: float
    priority: np.ndarray  # (3, 3) M_rt M_tt^-1 of the attitude priority (zeros: per-axis clipping)
    actuator_limits: int  # wrench mode, 1: the wrench limits are the actuators' reach at the measured state


class ActuationWork(NamedTuple):
    command: np.ndarray  # (6,) or (10,) what enters saturation and lag
    lagged: np.ndarray  # (6,) or (10,) the lag's state: the input held over the step
    u_cmd: np.ndarray  # (10,) actuator commands (allocated, or from outside with ``direct``)
    alloc_error: np.ndarray  # (6,) desired minus allocated wrench
    B: np.ndarray  # (6, 10) effectiveness of the allocation (at the measured state)
    B_true: np.ndarray  # (6, 10) and of the wrench acting (at the true state)
    nu: np.ndarray  # (10,)
    direct: np.ndarray  # (1,) 1: u_cmd comes from outside (step API), not from the allocation
    demand: np.ndarray  # (6,) actuator mode: the law's wrench after the attitude priority, before the reach
    bounded: np.ndarray  # (6,) and within the reach: what is allocated
    reach_low: np.ndarray  # (6,) the actuators' reach at the step's measured state (their limits)
    reach_high: np.ndarray
    AW: AllocationWork


def make_actuation_work(mode: int) -> ActuationWork:
    n_input = 10 if mode == ACTUATOR_MODE else 6
    z = np.zeros
    return ActuationWork(z(n_input), z(n_input), z(10), z(6), z((6, 10)), z((6, 10)), z(10), z(1), z(6), z(6),
                         z(6), z(6), make_allocation_work())


def make(table: "Actuation", context: BuildContext) -> tuple[ActuationParams, ActuationWork]:
    """The actuation of the ``[actuation]`` ``table`` on the plant of ``context`` with the
    saturation, lag and control of ``context.configuration``, and its work (the block's
    contract, ``sim/blocks/context.py``)."""
    P, cfg, dt, name = context.plant, context.configuration, context.dt, context.scenario.name
    mode = MODES[table.mode]
    if mode == WRENCH_MODE:
        low, high, tau = -P.wrench_max, P.wrench_max.copy(), P.wrench_tau.copy()
    else:
        low, high, tau = P.u_min.copy(), P.u_max.copy(), P.actuator_tau.copy()
    if not cfg.saturation and mode == WRENCH_MODE:
        low, high = np.full(6, -np.inf), np.full(6, np.inf)
    if not cfg.lag:
        tau = np.zeros_like(tau)
    G = grouping_matrix(table.thrust_grouping)
    nu_low, nu_high = grouped_bounds(P, G)
    continuous = int(cfg.control == "continuous")
    if continuous and mode != WRENCH_MODE:
        raise InputError(f"scenario {name}: continuous control is only available in wrench mode")
    max_step = max_steps(P, mode, dt) if cfg.lag else np.full_like(tau, np.inf)  # no lag: no rate limit either
    periodic = periodic_channels(P, mode)
    if np.any(np.isfinite(max_step) & (periodic == 0)):
        raise InputError(f"scenario {name}: the airship's key 'thrusters.tilt_rate' limits tilts that turn "
                         "through the full circle (tilt_min = -180, tilt_max = 180 deg); expected those, or no "
                         "tilt_rate")
    params = ActuationParams(mode, continuous, np.ascontiguousarray(low), high, lag_decay(tau, dt),
                             periodic, max_step, G, nu_low, nu_high, np.ones(6), ALLOCATION_GAMMA,
                             priority_matrix(P.M, table.saturation == "attitude-priority"),
                             int(mode == WRENCH_MODE and table.limits == "actuators" and cfg.saturation))
    return params, make_actuation_work(mode)


def priority_matrix(M, on):
    """``M_rt M_tt^-1`` (3, 3) of ``attitude_priority``, or zeros."""
    if not on:
        return np.zeros((3, 3))
    return np.ascontiguousarray(np.linalg.solve(M[0:3, 0:3].T, M[3:6, 0:3].T).T)


@kernel
def hold_idle_tilts(P, u_cmd, lagged):
    """Tilt hysteresis: a thruster commanded below ``P.tilt_hold_thrust`` has no defined thrust
    direction (``atan2`` of a near-zero vector), so its tilt servo holds the angle it has."""
    for i in range(4):
        if u_cmd[2 + i] < P.tilt_hold_thrust:
            u_cmd[6 + i] = lagged[6 + i]


@kernel
def attitude_priority(priority, low, high, f):
    """Give the attitude priority over a saturated force, in place on the wrench ``f`` (6,).

    The law asks ``f = M a + h`` for the accelerations ``a`` (eq. ``imple:13``).  When clipping
    takes ``Delta`` off the forces, a rigid body with mass matrix ``M`` gets the translational
    acceleration ``a_t + M_tt^-1 Delta``, and its angular acceleration changes too unless the
    moments change by ``M_rt M_tt^-1 Delta`` (``priority``): the coupling through the CG offset
    (``m z_g``) would otherwise apply the moment that goes with an acceleration the forces no longer
    deliver, and tip the airship (with the CG 0.8 m below the CV a lateral command beyond the 30 N
    Fy limit fills the 10 N m Mx limit by itself).  Clipping of the moments follows as usual."""
    d0 = min(max(f[0], low[0]), high[0]) - f[0]
    d1 = min(max(f[1], low[1]), high[1]) - f[1]
    d2 = min(max(f[2], low[2]), high[2]) - f[2]
    for i in range(3):
        f[3 + i] += priority[i, 0] * d0 + priority[i, 1] * d1 + priority[i, 2] * d2


@kernel
def reach_limits(actuation_params, P, X, bus, actuation_work):
    """``actuation_work.reach_low/high``: what the actuators can give each wrench axis at the measured state
    ``bus.x_hat`` (``axis_reach``, ``actuation_work.AW.Bg`` formed).  A
    kernel, called only on the actuators' limits; the paper's limits (the hot path) do without it."""
    grouped_effectiveness(P, bus.x_hat, air_density(P, X), actuation_params.grouping, actuation_work.B, actuation_work.AW)
    axis_reach(actuation_params.grouping, actuation_params.nu_high, actuation_work.AW, actuation_work.reach_high)
    for i in range(6):
        actuation_work.reach_low[i] = -actuation_work.reach_high[i]


@kernel
def allocated_command(actuation_params, P, X, k, bus, actuation_work):
    """``ACTUATOR_MODE``: the ten actuator commands into ``actuation_work.command``.  The law's wrench is
    first bounded by the reach with the attitude priority (``attitude_priority``): a force the
    actuators cannot give (Fy at low airspeed, where only the rudders give it) does not take with
    it the moment the mass matrix couples to it, and the allocation is not asked for more than
    the actuators have."""
    if actuation_work.direct[0] == 0.0:
        reach_limits(actuation_params, P, X, bus, actuation_work)
        copy_into(bus.f_cmd, actuation_work.demand)
        attitude_priority(actuation_params.priority, actuation_work.reach_low, actuation_work.reach_high, actuation_work.demand)
        saturate(actuation_work.demand, actuation_work.reach_low, actuation_work.reach_high, actuation_work.bounded)
        allocate_grouped(actuation_work.bounded, actuation_params.grouping, actuation_params.weights,
                         actuation_params.gamma, actuation_params.nu_low, actuation_params.nu_high, actuation_work.B,
                         actuation_work.u_cmd,
                         actuation_work.alloc_error, actuation_work.AW)
        if k > 0:
            hold_idle_tilts(P, actuation_work.u_cmd, actuation_work.lagged)
    else:  # the ten actuators commanded from outside: nothing to allocate
        copy_into(bus.f_cmd, actuation_work.demand)
        for i in range(6):
            actuation_work.alloc_error[i] = 0.0
    copy_into(actuation_work.u_cmd, actuation_work.command)


@block
def wrench_command(actuation_params, P, X, bus, actuation_work):
    """``WRENCH_MODE``: the law's wrench with the attitude priority into ``actuation_work.command``;
    returns the step's limits (the fixed ones, or the actuators' reach in ``actuation_work.reach_low/high``)."""
    low, high = actuation_params.low, actuation_params.high
    if actuation_params.actuator_limits:
        reach_limits(actuation_params, P, X, bus, actuation_work)
        low, high = actuation_work.reach_low, actuation_work.reach_high
    copy_into(bus.f_cmd, actuation_work.command)
    attitude_priority(actuation_params.priority, low, high, actuation_work.command)
    return low, high


@block
def actuate(actuation_params, mode, P, X, k, bus, actuation_work):
    """Saturation and lag (after allocation in actuator mode) of ``bus.f_cmd`` into
    ``actuation_work.lagged`` and the wrench acting on the true state ``X`` into ``bus.f_acting``; the lag
    starts at the first saturated command (a steady start).  ``mode`` is ``actuation_params.mode`` as a
    constant of the flight's kernel (``closed_loop.Shape``): the other mode's code is not compiled."""
    if mode == ACTUATOR_MODE:
        allocated_command(actuation_params, P, X, k, bus, actuation_work)
        low, high = actuation_params.low, actuation_params.high
    else:
        low, high = wrench_command(actuation_params, P, X, bus, actuation_work)
    if k == 0:
        saturate(actuation_work.command, low, high, actuation_work.lagged)
    lag_step(actuation_work.lagged, actuation_work.command, low, high, actuation_params.decay, actuation_params.periodic,
             actuation_params.max_step)
    acting_wrench(mode, P, X, bus, actuation_work)


@block
def acting_wrench(mode, P, X, bus, actuation_work):
    """``bus.f_acting``: the lagged wrench, or the lagged actuators' wrench on the state ``X``."""
    if mode == ACTUATOR_MODE:
        actuator_wrench(P, X[VELOCITY], air_density(P, X), actuation_work.lagged, actuation_work.B_true, actuation_work.nu,
                        bus.f_acting)
    else:
        copy_into(actuation_work.lagged, bus.f_acting)


@block
def held_input(mode, bus, actuation_work):
    """The input the plant holds over the step: the actuators in actuator mode, else the wrench."""
    return actuation_work.lagged if mode == ACTUATOR_MODE else bus.f_acting


@block
def record_actuation(mode, k, bus, actuation_work, rec):
    """The actuation's record fields at step ``k`` (the actuators' if kept): the wrench acting,
    and the wrench entering the saturation (what saturates is this beyond its limits)."""
    copy_into(bus.f_acting, rec.f[k])
    copy_into(actuation_work.command if mode == WRENCH_MODE else actuation_work.demand, rec.f_demand[k])
    if mode == ACTUATOR_MODE and rec.u.shape[0] > 0:
        copy_into(actuation_work.u_cmd, rec.u_cmd[k])
        copy_into(actuation_work.lagged, rec.u[k])
        copy_into(actuation_work.alloc_error, rec.alloc_error[k])


class Actuation(Strict):
    mode: Literal["wrench", "actuator"] = key("wrench", "", "the law's wrench acts directly (limits, lag), or is "
                                              "allocated to the ten actuators")
    thrust_grouping: Literal["collective", "longitudinal", "lateral", "independent"] = key(
        "independent", "", "actuator mode: how the four thrusters are grouped in the allocation (the thrusters "
        "of a group are commanded alike)")
    saturation: Literal["attitude-priority", "per-axis"] = key(
        "attitude-priority", "", "wrench mode: 'per-axis' clips each axis (the paper); 'attitude-priority' also "
        "takes off the moments the part the mass matrix couples to the force lost, so that a saturated force "
        "does not tip the airship (sim/blocks/actuation.py::attitude_priority)")
    limits: Literal["paper", "actuators"] = key(
        "paper", "", "wrench mode: the wrench limits are the paper's fixed ones ('paper'), or what the "
        "actuators can give each axis at the measured airspeed and rates ('actuators': `airshipsim airship "
        "--envelope`); in actuator mode the law's wrench is always bounded by the actuators' reach")

    @property
    def on_actuators(self) -> bool:
        """The wrench is bounded by the actuators' reach (actuator mode, or wrench mode with
        ``limits = "actuators"``) rather than by the paper's fixed limits."""
        return self.mode == "actuator" or self.limits == "actuators"

    @model_validator(mode="before")
    @classmethod
    def _renamed(cls, data):
        if isinstance(data, dict) and "thrust_configuration" in data:
            raise ValueError("'thrust_configuration' is now 'thrust_grouping' (the same values): 'config' names the "
                             "preset, [configuration] its settings, and the thrusters are grouped")
        return data
