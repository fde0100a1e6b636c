"""The compiled closed loop: sensors -> estimator -> reference -> law -> actuation -> plant (RK4),
each block a module of ``sim/blocks`` (docs/architecture.md).  ``sim/simulate.py`` is the front door.

Two ways of closing the loop:

* *sampled* (the "actual" configuration): the law runs once per step on the measured state and
  its wrench is held over the step, after saturation and the first-order lag;
* *continuous* (the "ideal" configuration): the law is evaluated at every RK4 stage on the true
  state, like a continuous-time controller, with no saturation or lag.  The ideal-BS oracle
  (the position error follows ``z'' + (K1 + Lambda2) z' + (Lambda2 K1 + Lambda1) z = 0``) holds
  to the RK4 truncation error only in this form.

``lyapunov`` and ``lyapunov_dot`` are Table 1's ``V`` on the true state and its true rate along
the trajectory (from the plant's own acceleration), not the design formula.

Every compiled function takes the run's ``LoopSpec`` whole (one argument: its blocks'
parameters and work), the state ``X`` and the step ``k``.
"""

from functools import cache
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from airshipsim.control.airship_law import tracking_errors
from airshipsim.control.framework import lyapunov_function
from airshipsim.jit import block, kernel
from airshipsim.model.dynamics import air_density, plant_derivative
from airshipsim.model.frames import quaternion_rate
from airshipsim.model.inputs import ACTUATOR_MODE, MODES, held_input_derivative
from airshipsim.model.kinodynamics import D_Omega7_C_x
from airshipsim.model.propulsion import actuator_wrench
from airshipsim.model.state import POSE, QUATERNION, RATES, VELOCITY
from airshipsim.sim.blocks.actuation import actuate, held_input, record_actuation
from airshipsim.sim.blocks.context import Block
from airshipsim.sim.blocks.estimator import KALMAN, estimate, record_estimator
from airshipsim.sim.blocks.ground import on_the_ground, start_flight
from airshipsim.sim.blocks.law import law_on_true_state, record_law, unified_law
from airshipsim.sim.blocks.navigation import ADDED, navigate
from airshipsim.sim.blocks.own_law import PAPER_LAW, errors_for_record, own_law
from airshipsim.sim.blocks.reference import follow_wind, record_reference, reference_at, start_crab_wind
from airshipsim.sim.blocks.sensors import record_sensors, sense
from airshipsim.sim.integrate import (
    all_finite,
    copy_into,
    is_diverged,
    rk4_combine,
    rk4_step,
    stage_state,
    stage_wind,
    wind_at,
    wind_rates,
)

if TYPE_CHECKING:  # the blocks' contracts, for the reader and the type checker (the loop types itself by value)
    from airshipsim.control.airship_law import LawWork
    from airshipsim.model.airship import PlantParams
    from airshipsim.model.dynamics import Workspace
    from airshipsim.sim.blocks.actuation import ActuationParams, ActuationWork
    from airshipsim.sim.blocks.estimator import EstimatorParams, EstimatorWork
    from airshipsim.sim.blocks.ground import GroundParams, GroundWork
    from airshipsim.sim.blocks.law import LawParams
    from airshipsim.sim.blocks.navigation import NavigationParams, NavigationWork
    from airshipsim.sim.blocks.reference import ReferenceParams, ReferenceWork
    from airshipsim.sim.blocks.sensors import SensorParams, SensorWork
    from airshipsim.sim.blocks.signals import Signals
    from airshipsim.sim.record import Record

RUNNING, DIVERGED, NOT_FINITE, GROUNDED = 0, 1, 2, 3  # codes of a step (and of a flight's end)
OUTSIDE = -1  # the law of fly_steps that is outside the loop (its command given before each step)


class LoopSpec(NamedTuple):
    """Everything the compiled loop reads and works in besides the state: one entry per block
    (its parameters and its work), and what the flight shares."""

    plant: "Block[PlantParams, Workspace]"  # the plant, its scratch arrays and RK4 stages
    sensors: "Block[SensorParams, SensorWork]"
    navigation: "Block[NavigationParams, NavigationWork]"
    estimator: "Block[EstimatorParams, EstimatorWork]"  # the wind estimator
    reference: "Block[ReferenceParams, ReferenceWork]"
    law: "Block[LawParams, LawWork]"  # the unified law: its gains, the plant it believes
    actuation: "Block[ActuationParams, ActuationWork]"
    ground: "Block[GroundParams, GroundWork]"
    wind: np.ndarray  # (n+1, 6) wind table: wind and air-mass velocity at each step boundary
    dt: float  # the step (s)
    n: int  # the steps of the flight
    record: "Record"  # what the flight records, a row per step (sim/record.py)
    bus: "Signals"  # the signals between the blocks
    max_airspeed: float  # beyond it (m/s), the flight diverged
    max_rate: float  # beyond it (rad/s), the flight diverged


@block
def _continuous_stage(s, X, k, frac, weight, heading, Xdot):
    """One RK4 stage of continuous control; adds ``weight`` times the stage's wrench to ``bus.f_acting``."""
    W, bus = s.plant.work, s.bus
    wind_at(s.wind[k], s.wind[min(k + 1, s.n)], frac, W)
    reference_at(s.reference.params, min(2 * k + int(2 * frac), 2 * s.n), X[POSE], heading, bus, s.reference.work)
    law_on_true_state(s.law.params, X, W.wind, bus, s.law.work)
    plant_derivative(s.plant.params, X, bus.f_cmd, W.wind, W.wind_rate, W.air_mass_rate, Xdot, W)
    for i in range(6):
        bus.f_acting[i] += weight * bus.f_cmd[i]


@kernel
def rk4_step_continuous(s, X, k, heading):
    """RK4 step with the law re-evaluated at each stage (continuous-time control).

    ``bus.f_acting`` receives the wrench that acts over the step: the RK4-weighted mean
    ``(f1 + 2 f2 + 2 f3 + f4) / 6`` of the stages' wrenches (the state advances by exactly the
    same weights), not the first stage's, which with sign switching chatters between stages.
    From the last sample (``k = s.n``) the wind and the reference are held at their last rows."""
    W, dt = s.plant.work, s.dt
    for i in range(6):
        s.bus.f_acting[i] = 0.0
    wind_rates(s.wind[k], s.wind[min(k + 1, s.n)], dt, W)
    for stage in range(4):  # one loop around one (inlined) stage, as in rk4_step
        if stage == 0:
            at, Xdot, frac, weight = X, W.k1, 0.0, 1.0 / 6.0
        elif stage == 1:
            stage_state(X, W.k1, 0.5 * dt, W.X_stage)
            at, Xdot, frac, weight = W.X_stage, W.k2, 0.5, 1.0 / 3.0
        elif stage == 2:
            stage_state(X, W.k2, 0.5 * dt, W.X_stage)
            at, Xdot, frac, weight = W.X_stage, W.k3, 0.5, 1.0 / 3.0
        else:
            stage_state(X, W.k3, dt, W.X_stage)
            at, Xdot, frac, weight = W.X_stage, W.k4, 1.0, 1.0 / 6.0
        _continuous_stage(s, at, k, frac, weight, heading, Xdot)
    rk4_combine(X, dt, W)


@kernel
def last_derivative(P, X, held, mode, wind_row, dt, W):
    """The plant derivative ``W.k1`` at the last step, where no step follows (for ``V_dot``): a
    call of its own, once per flight, so that the loop does not hold another copy of the plant."""
    stage_wind(wind_row, wind_row, 0.0, dt, W)
    held_input_derivative(P, X, held, mode, W, W.k1)


@block
def true_lyapunov(G, X, Xdot, wind, wind_rate, S, bus):
    """Table 1's ``V`` and ``V_dot`` on the true state ``X`` (rotation ``S``), with
    ``eta_ddot = T x_dot + D Omega7 C x + B w_dot``."""
    s = tracking_errors(G, X[VELOCITY], X[POSE], wind, bus.eta_d, bus.eta_d_dot, S, bus.z1, bus.z1_dot, bus.z2,
                        bus.sigma)
    acc = bus.acc
    for i in range(3):
        acc[i] = S[0, i] * Xdot[0] + S[1, i] * Xdot[1] + S[2, i] * Xdot[2] + wind_rate[i]
    quaternion_rate(X[QUATERNION], Xdot[RATES], acc[3:7])
    D_Omega7_C_x(X[QUATERNION], S, X[VELOCITY], bus.tmp)
    for i in range(7):  # z2_dot = eta_ddot - alpha1_dot, alpha1_dot = eta_d_ddot - K1 z1_dot
        ref = bus.eta_d_ddot[i] * (s if i >= 3 else 1.0)
        bus.z2_dot[i] = acc[i] + bus.tmp[i] - ref + G.K1[i] * bus.z1_dot[i]
    return lyapunov_function(G, bus.z1, bus.z1_dot, bus.z2, bus.z2_dot)


@block
def observe(s, X, k, heading, continuous, added):
    """Start of step ``k``: record the state, the sensors, the estimator and the reference;
    returns the reference heading.  A ``continuous`` flight's law sees the true state and wind
    (``ResolvedConfiguration``): its kernel holds no measurement, navigation or wind filter; only
    a flight with blocks ``added`` from outside holds their callbacks."""
    bus, wind_true = s.bus, s.wind[k]
    copy_into(X, s.record.X[k])
    sense(s.sensors.params, continuous, added, X, k, wind_true, bus, s.sensors.work)
    navigate(s.navigation.params, s.sensors.params, continuous, added, k, s.dt, bus, s.sensors.work, s.navigation.work)
    estimate(s.estimator.params, s.sensors.params, continuous, k, s.dt, wind_true, bus, s.sensors.work, s.estimator.work)
    follow_wind(s.reference.params, bus, s.reference.work)
    return reference_at(s.reference.params, 2 * k, bus.eta_hat, heading, bus, s.reference.work)


@block
def advance(s, X, k, heading, final, continuous, mode):
    """End of step ``k``: record what the blocks saw and asked, actuate, and integrate the plant
    over the step (none from the ``final`` sample: the last step, or the contact with the
    ground).  ``continuous`` and ``mode`` are the flight's ``Shape``, constants of its kernel.
    Returns ``RUNNING``, or ``DIVERGED`` or ``GROUNDED`` (the state after the step recorded)."""
    W, bus, rec, n = s.plant.work, s.bus, s.record, s.n
    record_sensors(k, bus, s.sensors.work, rec)
    record_estimator(k, bus, s.estimator.work, rec)
    record_reference(k, bus, rec)
    record_law(k, bus, rec)
    if continuous:
        copy_into(bus.f_cmd, bus.f_acting)
    else:
        actuate(s.actuation.params, mode, s.plant.params, X, k, bus, s.actuation.work)
    record_actuation(mode, k, bus, s.actuation.work, rec)
    if continuous:
        # what acts over the step is the RK4 mean of the stages' wrenches; the last sample records
        # the same mean over a step from it, which is not kept: one stage's wrench alone, with sign
        # switching, is a spike of the switching gain's size
        rk4_step_continuous(s, X, k, heading)
        copy_into(bus.f_acting, rec.f_cmd[k])
        copy_into(bus.f_acting, rec.f[k])
        copy_into(bus.f_acting, rec.f_demand[k])
        reference_at(s.reference.params, 2 * k, rec.X[k, POSE], heading, bus, s.reference.work)  # the stages moved it
        if final:
            copy_into(rec.X[k], X)
    elif final:  # no step left: the derivative for V_dot is computed on its own
        last_derivative(s.plant.params, X, held_input(mode, bus, s.actuation.work), mode, s.wind[k], s.dt, W)
    else:
        rk4_step(s.plant.params, X, held_input(mode, bus, s.actuation.work), mode, s.wind[k], s.wind[k + 1], s.dt, W)
    if rec.V.shape[0] > 0:  # W.k1 is the plant derivative at the step's start: V_dot along the true trajectory
        stage_wind(s.wind[k], s.wind[min(k + 1, n)], 0.0, s.dt, W)
        V, V_dot = true_lyapunov(s.law.params.gains, rec.X[k], W.k1, W.wind, W.wind_rate, s.sensors.work.S_true, bus)
        rec.V[k] = V
        rec.V_dot[k] = V_dot
    if final:
        return RUNNING
    code = (DIVERGED if is_diverged(X, s.max_airspeed, s.max_rate) else
            GROUNDED if on_the_ground(s.ground.params, X, s.ground.work) else RUNNING)
    if code != RUNNING:
        copy_into(X, rec.X[k + 1])
    return code


@block
def outside_command(s, X, mode):
    """The command a law outside the loop put in ``bus.f_cmd`` (or, with ``actuation_work.direct`` in
    actuator mode, the ten actuator commands in ``actuation_work.u_cmd``, whose wrench on the true state ``X``
    is recorded as the command); returns whether it is finite (if not, nothing is done)."""
    actuation_work, bus = s.actuation.work, s.bus
    if mode == ACTUATOR_MODE and actuation_work.direct[0] != 0.0:
        if not all_finite(actuation_work.u_cmd):
            return False
        actuator_wrench(s.plant.params, X[VELOCITY], air_density(s.plant.params, X), actuation_work.u_cmd, actuation_work.B_true,
                        actuation_work.nu, bus.f_cmd)
        return True
    return all_finite(bus.f_cmd)


@block
def law_at(s, X, k, law, params, continuous, mode):
    """The law of step ``k`` on what the loop measured, its wrench into ``bus.f_cmd``: the paper's
    (``law = PAPER_LAW``, the only one a ``continuous`` flight has), a law outside the loop that
    gave its command before the step (``OUTSIDE``), or the compiled law whose C callback is at the
    address ``law``, with its parameters at the address ``params`` (``own_law``).  Returns whether
    its command is finite."""
    if continuous or law == PAPER_LAW:
        unified_law(s.law.params, s.bus, s.law.work)
        return True
    if law == OUTSIDE:
        finite = outside_command(s, X, mode)
    else:
        finite = own_law(s, law, params, k * s.dt)
    if finite:  # the paper's errors of the measurement, for the record
        errors_for_record(s)
    return finite


class Shape(NamedTuple):
    """The choices a flight keeps from its first step to its last: how the law is sampled and
    what it commands.  Each shape is a kernel of its own (``loop_kernel``) in which these are
    constants, so that Numba prunes the branches of the other shapes before it types them, and a
    command compiles only the shapes it flies (the continuous law's RK4 step is not in a sampled
    flight's kernel, nor the allocation in a wrench-mode one)."""

    continuous: bool  # the law at each RK4 stage on the true state (``ActuationParams.continuous``)
    mode: int  # WRENCH_MODE or ACTUATOR_MODE (``ActuationParams.mode``)
    added: bool = False  # sampled: it calls back sensors or a navigation estimator added from outside

    @property
    def name(self) -> str:
        """``continuous``, ``sampled-wrench`` or ``sampled-actuator`` (``-added`` with added blocks)."""
        if self.continuous:
            return "continuous"
        return f"sampled-{MODE_NAMES[self.mode]}" + ("-added" if self.added else "")

    @property
    def kernel_name(self) -> str:
        """The name of its kernel (``loop_kernel``), and of the kernel's file in the disk cache."""
        return "fly_steps_" + self.name.replace("-", "_")


MODE_NAMES = {number: name for name, number in MODES.items()}


def shape_of(s) -> Shape:
    """The ``Shape`` of the loop ``s`` (a ``LoopSpec``)."""
    added = s.sensors.params.added.shape[0] > 0 or s.navigation.params.kind == ADDED  # none with the true state
    return Shape(bool(s.actuation.params.continuous), int(s.actuation.params.mode), added)


def fly_steps(s, X, law, params, first, last, heading):
    """Steps ``first`` to ``last`` of the loop ``s`` from ``X``, by the kernel of its shape
    (``loop_kernel``, whose arguments and returns these are)."""
    return loop_kernel(shape_of(s))(s, X, law, params, first, last, heading)


@cache
def loop_kernel(shape: Shape):
    """The kernel that flies loops of ``shape``: compiled, or loaded from the disk cache, at its first call.

    It flies steps ``first`` to ``last`` of the loop ``s`` from ``X`` (in place), every block inlined
    into it; fills ``s.record``.  Step ``k`` is the law (``law_at``: ``law`` and ``params`` the
    addresses of a compiled law's callback and parameters, 0 for none), ``advance``, and the
    observation of step ``k + 1``; step -1 is the observation of step 0 alone.  The paper's flight
    is steps -1 to ``s.n`` in one call, and so is a compiled law's; the step API calls it for step
    -1, then once per step, with ``law = OUTSIDE``.  Returns the last step flown, ``RUNNING`` (all of
    them), ``DIVERGED`` or ``GROUNDED`` (the state after it is recorded) or ``NOT_FINITE`` (the
    law's command at that step: nothing done), and the reference heading.  A flight that comes down
    to the ground ends at the step of the contact (``GROUNDED``, ``ground``), which is recorded
    whole as the last sample (a law outside the loop holds its last command).

    A step called as a function of its own copied the loop's tuples every step and cost 20 % more;
    called from Python, this kernel needs no wrapper counting references (it returns no array).
    ``s.plant.params`` is the plant, ``s.law.params.plant`` the model the law believes (the same, or with model errors)."""
    continuous, mode, added = shape.continuous, shape.mode, shape.added  # constants of the kernel (its closure's cells)

    def fly_steps(s, X, law, params, first, last, heading):
        if first < 0:  # a flight starts
            start_flight(s.ground.params, X, s.ground.work)
            start_crab_wind(s.estimator.params.kind == KALMAN, s.estimator.work.w_est, s.wind[0], s.reference.work)
        final, end, ended = s.n, last, RUNNING  # the flight's last sample; the contact's, once grounded
        k = first
        while k <= end:  # one call site per block: a second copy of the inlined step cost half the speed
            if k >= 0:
                if not law_at(s, X, k, law, params, continuous, mode):
                    return k, NOT_FINITE, heading
                code = advance(s, X, k, heading, k == final, continuous, mode)
                if code == DIVERGED:
                    return k, code, heading
                if k == final and ended == GROUNDED:
                    return k, GROUNDED, heading
                if code == GROUNDED:  # the contact is the flight's last sample, flown as a completed flight's
                    final, end, ended = k + 1, k + 1, GROUNDED
            if k < s.n:
                heading = observe(s, X, k + 1, heading, continuous, added)
            k += 1
        return last, RUNNING, heading

    fly_steps.__name__ = fly_steps.__qualname__ = shape.kernel_name
    return kernel(fly_steps)
