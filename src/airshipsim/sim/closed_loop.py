"""The compiled closed loop: sensors -> wind estimator -> reference -> unified law -> saturation
and lag (or allocation) -> plant (RK4).  See ``sim/simulate.py`` for the Python front door.

Two ways of closing the loop:

* *sampled* (the "actual" configuration): the law runs once per step on the measured state and
  its wrench is held over the step, after saturation and the first-order lag;
* *continuous* (the "ideal" configuration): the law is evaluated at every RK4 stage on the true
  state, like a continuous-time controller, with no saturation or lag.  The ideal-BS oracle
  (the position error follows ``z'' + (K1 + Lambda2) z' + (Lambda2 K1 + Lambda1) z = 0``) holds
  to the RK4 truncation error only in this form.

``lyapunov`` and ``lyapunov_dot`` are Table 1's ``V`` on the true state and its true rate along
the trajectory (from the plant's own acceleration), not the design formula.
"""

import math
from typing import NamedTuple

import numpy as np

from airshipsim.control.airship_law import airship_law, tracking_errors
from airshipsim.control.framework import lyapunov_function
from airshipsim.guidance.positioning import circle_reference
from airshipsim.jit import block, entry, kernel
from airshipsim.model.allocation import allocate
from airshipsim.model.atmosphere import isa_density
from airshipsim.model.dynamics import air_density, plant_derivative
from airshipsim.model.frames import earth_to_body, normalize_quaternion, quaternion_rate
from airshipsim.model.kinodynamics import D_Omega7_C_x
from airshipsim.model.propulsion import actuator_wrench
from airshipsim.model.inputs import ACTUATOR_MODE, held_input_derivative
from airshipsim.sim.integrate import (copy_into, is_diverged, lag_step, rk4_combine, rk4_step, saturate, stage_state,
                                      stage_wind, wrap_angle)
from airshipsim.wind.estimator import wind_predict, wind_update

POSITIONING, SAMPLED_PATH = 0, 1


class Mission(NamedTuple):
    kind: int  # POSITIONING or SAMPLED_PATH
    target: np.ndarray  # (3,) NED point of interest (positioning)
    radius: float  # m, virtual circle
    eta: np.ndarray  # (2n + 1, 7) sampled reference at half steps (path tracking)
    eta_dot: np.ndarray
    eta_ddot: np.ndarray
    crab: int  # HEADING_PATH, HEADING_CRAB or HEADING_LEAST_CRAB of a sampled path (crab_heading)
    crab_decay: float  # exp(-dt / tau) of the low-pass filter on the wind the crab heading uses
    turn_gain: float  # M_yy / (1/2 rho dY/dbeta), m: turn sideslip = turn_gain a_lat / |v_a|^2 (rad)
    sideslip_gain: float  # share Fy_max / (1/2 rho dY/dbeta), m^2/s^2: least-crab sideslip limit |v_a|^-2 (rad)


class Sensing(NamedTuple):
    ideal: int  # 1: true state and true wind go to the law
    gps_every: int  # steps between GPS fixes
    pitot_every: int  # steps between Pitot samples (and estimator updates)
    gps_noise: np.ndarray  # (n, 6) position and velocity noise, m and m/s
    air_noise: np.ndarray  # (n, 3) m/s, air-data probe (its x component is the Pitot's)
    attitude_noise: np.ndarray  # (n, 3) small rotations, rad
    gyro_noise: np.ndarray  # (n, 3) rad/s
    estimator: int  # 1: the law uses the Kalman wind estimate, 0: the true wind
    wind_filter: object  # WindFilter
    air_data: int  # 1: an air-data probe measures v_a (noise pitot_noise); 0: v_a = S (v_g - w_hat)


class Actuation(NamedTuple):
    mode: int  # WRENCH_MODE or ACTUATOR_MODE
    continuous: int  # 1: law evaluated at each RK4 stage (no saturation, no lag)
    low: np.ndarray  # saturation (6 wrench or 10 actuators)
    high: np.ndarray
    decay: np.ndarray  # exp(-dt / tau) of the lag (0: none)
    periodic: np.ndarray  # int, 1: an angle lagged along the shortest arc (full-circle tilts)
    grouping: np.ndarray  # (10, n_g) allocation grouping matrix
    nu_low: np.ndarray  # (n_g,)
    nu_high: np.ndarray
    weights: np.ndarray  # (6,) wrench-axis weights
    gamma: float
    priority: np.ndarray  # (3, 3) M_rt M_tt^-1 of the attitude priority (zeros: per-axis clipping)


class LoopWork(NamedTuple):
    """Scratch of the loop (allocated once per simulation)."""

    x_hat: np.ndarray  # (6,)
    eta_hat: np.ndarray  # (7,)
    wind_hat: np.ndarray  # (3,) what the law uses
    w_est: np.ndarray  # (3,) Kalman estimate
    P_cov: np.ndarray  # (3, 3)
    gps: np.ndarray  # (6,) last fix: position, ground velocity
    eta_d: np.ndarray  # (7,)
    eta_d_dot: np.ndarray
    eta_d_ddot: np.ndarray
    z1: np.ndarray
    z1_dot: np.ndarray
    z2: np.ndarray
    z2_dot: np.ndarray
    sigma: np.ndarray
    f_cmd: np.ndarray  # (6,)
    lagged: np.ndarray  # (6,) or (10,) lag state
    command: np.ndarray  # (6,) or (10,) what enters saturation and lag
    u_cmd: np.ndarray  # (10,)
    f_acting: np.ndarray  # (6,)
    alloc_error: np.ndarray  # (6,)
    S: np.ndarray  # (3, 3) rotation of the measured attitude
    S_true: np.ndarray  # (3, 3) rotation of the true attitude at the step's start
    acc: np.ndarray  # (7,) eta_ddot
    tmp: np.ndarray  # (7,)
    innovation: np.ndarray  # (2,)
    B: np.ndarray  # (6, 10)
    crab_wind: np.ndarray  # (3,) low-passed wind estimate of the crab heading
    direct: np.ndarray  # (1,) 1: the actuator command u_cmd comes from outside (step API), not from the allocation


class LoopSpec(NamedTuple):
    """The arguments of the compiled loop (:func:`fly_closed_loop` after the state ``X``), by name."""

    P: object  # PlantParams: the plant
    Pc: object  # PlantParams: the plant as the law believes it (controller.model_error)
    G: object  # LawGains
    mission: Mission
    sensing: Sensing
    act: object  # Actuation
    wind: np.ndarray  # (n+1, 6) wind table: wind and air-mass velocity at each step boundary
    dt: float
    n: int
    rec: object  # Record
    W: object  # Workspace of the plant
    LWk: LoopWork
    LW: object  # LawWork
    FW: object  # the wind filter's work
    AW: object  # the allocation's work
    max_airspeed: float
    max_rate: float


def make_loop_work(n_input: int) -> LoopWork:
    z = np.zeros
    return LoopWork(z(6), z(7), z(3), z(3), z((3, 3)), z(6), z(7), z(7), z(7), z(7), z(7), z(7), z(7), z(7),
                    z(6), z(n_input), z(n_input), z(10), z(6), z(6), z((3, 3)), z((3, 3)), z(7), z(7), z(2), z((6, 10)), z(3),
                    z(1))


@kernel
def reference_at(mission, half_index, eta, heading, LWk):
    """Fill the reference (``LWk.eta_d`` and derivatives) at half-step index; returns the heading."""
    if mission.kind == POSITIONING:
        for i in range(7):
            LWk.eta_d_dot[i] = 0.0
            LWk.eta_d_ddot[i] = 0.0
        return circle_reference(mission.target, mission.radius, eta, heading, LWk.eta_d)
    for i in range(7):
        LWk.eta_d[i] = mission.eta[half_index, i]
        LWk.eta_d_dot[i] = mission.eta_dot[half_index, i]
        LWk.eta_d_ddot[i] = mission.eta_ddot[half_index, i]
    if mission.crab:
        crab_heading(mission, LWk)
    return heading


MAX_TURN_SIDESLIP = 0.26  # rad (15 deg): the turn sideslip of the crab heading is clipped here
HEADING_PATH, HEADING_CRAB, HEADING_LEAST_CRAB = 0, 1, 2  # Mission.crab (scenario key mission.heading)


@kernel
def crab_heading(mission, LWk):
    """Crab: a level attitude whose nose points along the reference air velocity ``v_a = v_d -
    w_hat`` (horizontal; ``w_hat`` the wind estimate low-passed in ``LWk.crab_wind``), so that the
    wind met, mean and slow gusts, needs no side force, turned into the turn by the sideslip
    ``delta = turn_gain a_lat / |v_a|^2`` whose hull and fin side force gives the reference's
    lateral acceleration ``a_lat`` (a coordinated turn; clipped at :data:`MAX_TURN_SIDESLIP`).

    Least crab: the nose stays on the path (the paper's reference, the turns flown on Fy) unless
    its sideslip from ``v_a``, ``psi_path - psi_a``, exceeds ``beta_max = sideslip_gain / |v_a|^2``,
    the sideslip whose linear hull and fin side force is the stated share of the Fy limit; beyond,
    the nose turns into the wind just enough to keep ``beta_max``.

    Off the path heading the reference attitude is a slowly moving set point (its rates are left
    at 0).  Below 1 m/s of reference air velocity the sampled heading is kept."""
    va_n = LWk.eta_d_dot[0] - LWk.crab_wind[0]
    va_e = LWk.eta_d_dot[1] - LWk.crab_wind[1]
    speed2 = va_n * va_n + va_e * va_e
    if speed2 < 1.0:
        return
    psi_a = math.atan2(va_e, va_n)
    if mission.crab == HEADING_LEAST_CRAB:
        beta = wrap_angle(2.0 * math.atan2(LWk.eta_d[6], LWk.eta_d[3]) - psi_a)
        beta_max = mission.sideslip_gain / speed2
        if abs(beta) <= beta_max:
            return
        psi = psi_a + math.copysign(beta_max, beta)
    else:
        a_lat = -math.sin(psi_a) * LWk.eta_d_ddot[0] + math.cos(psi_a) * LWk.eta_d_ddot[1]
        psi = psi_a + min(max(mission.turn_gain * a_lat / speed2, -MAX_TURN_SIDESLIP), MAX_TURN_SIDESLIP)
    LWk.eta_d[3] = math.cos(0.5 * psi)
    LWk.eta_d[4] = 0.0
    LWk.eta_d[5] = 0.0
    LWk.eta_d[6] = math.sin(0.5 * psi)
    for i in range(3, 7):
        LWk.eta_d_dot[i] = 0.0
        LWk.eta_d_ddot[i] = 0.0


@kernel
def law_on_true_state(Pc, G, X, wind, LWk, LW):
    """The law evaluated on the true state and wind (ideal sensing); wrench into ``LWk.f_cmd``."""
    airship_law(Pc, G, X[0:6], X[6:13], wind, LWk.eta_d, LWk.eta_d_dot, LWk.eta_d_ddot, air_density(Pc, X),
                LWk.f_cmd, LWk.z1, LWk.z1_dot, LWk.z2, LWk.sigma, LW)


@kernel
def _continuous_stage(P, Pc, G, mission, X, k, frac, weight, heading, wind0, wind1, dt, Xdot, W, LWk, LW):
    """One RK4 stage of continuous control; adds ``weight`` times the stage's wrench to ``LWk.f_acting``."""
    stage_wind(wind0, wind1, frac, dt, W)
    reference_at(mission, 2 * k + int(2 * frac), X[6:13], heading, LWk)
    law_on_true_state(Pc, G, X, W.wind, LWk, LW)
    plant_derivative(P, X, LWk.f_cmd, W.wind, W.wind_rate, W.air_mass_rate, Xdot, W)
    for i in range(6):
        LWk.f_acting[i] += weight * LWk.f_cmd[i]


@kernel
def rk4_step_continuous(P, Pc, G, mission, X, k, heading, wind0, wind1, dt, W, LWk, LW):
    """RK4 step with the law re-evaluated at each stage (continuous-time control).

    ``LWk.f_acting`` receives the wrench that acts over the step: the RK4-weighted mean
    ``(f1 + 2 f2 + 2 f3 + f4) / 6`` of the stages' wrenches (the state advances by exactly the
    same weights), not the first stage's, which with sign switching chatters between stages."""
    Xs = W.X_stage
    for i in range(6):
        LWk.f_acting[i] = 0.0
    _continuous_stage(P, Pc, G, mission, X, k, 0.0, 1.0 / 6.0, heading, wind0, wind1, dt, W.k1, W, LWk, LW)
    stage_state(X, W.k1, 0.5 * dt, Xs)
    _continuous_stage(P, Pc, G, mission, Xs, k, 0.5, 1.0 / 3.0, heading, wind0, wind1, dt, W.k2, W, LWk, LW)
    stage_state(X, W.k2, 0.5 * dt, Xs)
    _continuous_stage(P, Pc, G, mission, Xs, k, 0.5, 1.0 / 3.0, heading, wind0, wind1, dt, W.k3, W, LWk, LW)
    stage_state(X, W.k3, dt, Xs)
    _continuous_stage(P, Pc, G, mission, Xs, k, 1.0, 1.0 / 6.0, heading, wind0, wind1, dt, W.k4, W, LWk, LW)
    rk4_combine(X, dt, W)


@kernel
def sense(P, sensing, X, k, dt, wind_true, LWk, FW):
    """Measurements and wind estimate at step ``k``: fills ``x_hat, eta_hat, wind_hat``, the true
    rotation ``S_true`` and (measured sensing) the measured one ``S``."""
    S_true = LWk.S_true
    earth_to_body(X[9:13], S_true)
    if sensing.ideal:
        for i in range(6):
            LWk.x_hat[i] = X[i]
        for i in range(7):
            LWk.eta_hat[i] = X[6 + i]
        for i in range(3):
            LWk.wind_hat[i] = wind_true[i]
        return
    gps = LWk.gps
    since_fix = (k % sensing.gps_every) * dt
    if k % sensing.gps_every == 0:
        for i in range(3):
            gps[i] = X[6 + i] + sensing.gps_noise[k, i]
            gps[3 + i] = (S_true[0, i] * X[0] + S_true[1, i] * X[1] + S_true[2, i] * X[2] + wind_true[i]
                          + sensing.gps_noise[k, 3 + i])
    for i in range(3):  # position dead-reckoned from the last fix
        LWk.eta_hat[i] = gps[i] + gps[3 + i] * since_fix
    q_hat = LWk.eta_hat[3:7]
    dphi = sensing.attitude_noise[k]
    q = X[9:13]
    q_hat[0] = q[0] - 0.5 * (q[1] * dphi[0] + q[2] * dphi[1] + q[3] * dphi[2])
    q_hat[1] = q[1] + 0.5 * (q[0] * dphi[0] + q[2] * dphi[2] - q[3] * dphi[1])
    q_hat[2] = q[2] + 0.5 * (q[0] * dphi[1] - q[1] * dphi[2] + q[3] * dphi[0])
    q_hat[3] = q[3] + 0.5 * (q[0] * dphi[2] + q[1] * dphi[1] - q[2] * dphi[0])
    normalize_quaternion(q_hat)
    S = LWk.S
    earth_to_body(q_hat, S)
    if sensing.estimator:
        wind_predict(LWk.P_cov, sensing.wind_filter, dt)
        if k % sensing.pitot_every == 0:
            air = LWk.tmp[0:3]
            for i in range(3):
                air[i] = X[i] + sensing.air_noise[k, i]
            wind_update(LWk.w_est, LWk.P_cov, sensing.wind_filter, S, gps[3:6], air, LWk.innovation, FW)
        for i in range(3):
            LWk.wind_hat[i] = LWk.w_est[i]
    else:
        for i in range(3):
            LWk.wind_hat[i] = wind_true[i]
    for i in range(3):
        if sensing.air_data:  # the paper's x: measured air velocity
            LWk.x_hat[i] = X[i] + sensing.air_noise[k, i]
        else:  # v_a = S (v_g - w_hat)
            LWk.x_hat[i] = (S[i, 0] * (gps[3] - LWk.wind_hat[0]) + S[i, 1] * (gps[4] - LWk.wind_hat[1])
                            + S[i, 2] * (gps[5] - LWk.wind_hat[2]))
        LWk.x_hat[3 + i] = X[3 + i] + sensing.gyro_noise[k, i]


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
def actuate(P, act, X, k, dt, LWk, AW):
    """Saturation and lag (after allocation in actuator mode) of ``LWk.f_cmd`` into
    ``LWk.lagged``; the lag starts at the first saturated command (a steady start)."""
    if act.mode == ACTUATOR_MODE:
        if LWk.direct[0] == 0.0:
            allocate(P, LWk.x_hat, air_density(P, X), LWk.f_cmd, act.grouping, act.weights, act.gamma, act.nu_low,
                     act.nu_high, LWk.B, LWk.u_cmd, LWk.alloc_error, AW)
            if k > 0:
                hold_idle_tilts(P, LWk.u_cmd, LWk.lagged)
        else:  # the ten actuators commanded from outside: nothing to allocate
            for i in range(6):
                LWk.alloc_error[i] = 0.0
        copy_into(LWk.u_cmd, LWk.command)
    else:
        copy_into(LWk.f_cmd, LWk.command)
        attitude_priority(act.priority, act.low, act.high, LWk.command)
    if k == 0:
        saturate(LWk.command, act.low, act.high, LWk.lagged)
    lag_step(LWk.lagged, LWk.command, act.low, act.high, act.decay, act.periodic)


@kernel
def true_lyapunov(P, G, X, Xdot, wind, wind_rate, LWk):
    """Table 1's ``V`` and ``V_dot`` on the true state ``X`` (the one :func:`sense` read, whose
    rotation is ``S_true``), with ``eta_ddot = T x_dot + D Omega7 C x + B w_dot``."""
    S = LWk.S_true
    s = tracking_errors(G, X[0:6], X[6:13], wind, LWk.eta_d, LWk.eta_d_dot, S, LWk.z1, LWk.z1_dot, LWk.z2,
                        LWk.sigma)
    acc = LWk.acc
    for i in range(3):
        acc[i] = S[0, i] * Xdot[0] + S[1, i] * Xdot[1] + S[2, i] * Xdot[2] + wind_rate[i]
    quaternion_rate(X[9:13], Xdot[3:6], acc[3:7])
    D_Omega7_C_x(X[9:13], S, X[0:6], LWk.tmp)
    for i in range(7):  # z2_dot = eta_ddot - alpha1_dot, alpha1_dot = eta_d_ddot - K1 z1_dot
        ref = LWk.eta_d_ddot[i] * (s if i >= 3 else 1.0)
        LWk.z2_dot[i] = acc[i] + LWk.tmp[i] - ref + G.K1[i] * LWk.z1_dot[i]
    return lyapunov_function(G, LWk.z1, LWk.z1_dot, LWk.z2, LWk.z2_dot)


@block
def observe(P, mission, sensing, X, wind, dt, k, heading, rec, LWk, FW):
    """Start of step ``k``: record the state, sense, and fill the reference; returns the heading."""
    copy_into(X, rec.X[k])
    sense(P, sensing, X, k, dt, wind[k], LWk, FW)
    if mission.crab:  # the crab heading's low-passed wind (see crab_heading)
        for i in range(3):
            LWk.crab_wind[i] = LWk.wind_hat[i] + mission.crab_decay * (LWk.crab_wind[i] - LWk.wind_hat[i])
    return reference_at(mission, 2 * k, LWk.eta_hat, heading, LWk)


@block
def unified_law(Pc, G, LWk, LW):
    """The paper's law (Table 2) on what the loop measured: the wrench into ``LWk.f_cmd``."""
    airship_law(Pc, G, LWk.x_hat, LWk.eta_hat, LWk.wind_hat, LWk.eta_d, LWk.eta_d_dot, LWk.eta_d_ddot,
                isa_density(-LWk.eta_hat[2], Pc.temperature_offset), LWk.f_cmd, LWk.z1, LWk.z1_dot, LWk.z2,
                LWk.sigma, LW)


@block
def advance(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, AW, max_airspeed,
            max_rate):
    """End of step ``k``: record what the law asked (``LWk.f_cmd``) and saw, actuate, and integrate
    the plant over the step.  Returns whether the state diverged."""
    copy_into(LWk.f_cmd, rec.f_cmd[k])
    copy_into(LWk.x_hat, rec.x_hat[k])
    copy_into(LWk.eta_hat, rec.eta_hat[k])
    copy_into(LWk.z1, rec.z1[k])
    copy_into(LWk.z2, rec.z2[k])
    copy_into(LWk.sigma, rec.sigma[k])
    copy_into(LWk.eta_d, rec.eta_ref[k])
    copy_into(LWk.eta_d_dot[0:3], rec.v_ref[k])
    copy_into(LWk.w_est if sensing.estimator else LWk.wind_hat, rec.wind_est[k])
    copy_into(LWk.innovation, rec.innovation[k])
    for i in range(3):
        rec.P_diag[k, i] = LWk.P_cov[i, i]
    if not act.continuous:
        actuate(P, act, X, k, dt, LWk, AW)
    if act.mode == ACTUATOR_MODE:
        copy_into(LWk.u_cmd, rec.u_cmd[k])
        copy_into(LWk.lagged, rec.u[k])
        copy_into(LWk.alloc_error, rec.alloc_error[k])
        actuator_wrench(P, X[0:6], air_density(P, X), LWk.lagged, W.B, W.nu, LWk.f_acting)
    elif act.continuous:
        copy_into(LWk.f_cmd, LWk.f_acting)
    else:
        copy_into(LWk.lagged, LWk.f_acting)
    copy_into(LWk.f_acting, rec.f[k])
    held = LWk.lagged if act.mode == ACTUATOR_MODE else LWk.f_acting
    if k == n:  # no step left: the derivative for V_dot is computed on its own
        stage_wind(wind[k], wind[k], 0.0, dt, W)
        held_input_derivative(P, X, held, act.mode, W, W.k1)
    elif act.continuous:
        rk4_step_continuous(P, Pc, G, mission, X, k, heading, wind[k], wind[k + 1], dt, W, LWk, LW)
        copy_into(LWk.f_acting, rec.f_cmd[k])  # what acted over the step (RK4 mean of the stages)
        copy_into(LWk.f_acting, rec.f[k])
        reference_at(mission, 2 * k, rec.X[k, 6:13], heading, LWk)  # the stages moved it
    else:
        rk4_step(P, X, held, act.mode, wind[k], wind[k + 1], dt, W)
    if rec.V.shape[0] > 0:  # W.k1 is the plant derivative at the step's start: V_dot along the true trajectory
        stage_wind(wind[k], wind[min(k + 1, n)], 0.0, dt, W)
        V, V_dot = true_lyapunov(P, G, rec.X[k], W.k1, W.wind, W.wind_rate, LWk)
        rec.V[k] = V
        rec.V_dot[k] = V_dot
    diverged = k < n and is_diverged(X, max_airspeed, max_rate)
    if diverged:
        copy_into(X, rec.X[k + 1])
    return diverged


@kernel
def closed_loop_step(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, FW, AW,
                     max_airspeed, max_rate):
    """Step ``k`` of the loop with the paper's law: observe, law, advance.  Returns the
    reference heading and whether the state diverged."""
    heading = observe(P, mission, sensing, X, wind, dt, k, heading, rec, LWk, FW)
    unified_law(Pc, G, LWk, LW)
    return heading, advance(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, AW,
                            max_airspeed, max_rate)


@block
def errors_for_record(G, LWk):
    """``z1, z2, sigma`` of what the loop measured, for the record of a law that is not the
    paper's (eq. ``imple:1``-``imple:4``)."""
    earth_to_body(LWk.eta_hat[3:7], LWk.S)
    tracking_errors(G, LWk.x_hat, LWk.eta_hat, LWk.wind_hat, LWk.eta_d, LWk.eta_d_dot, LWk.S, LWk.z1, LWk.z1_dot,
                    LWk.z2, LWk.sigma)


@entry
def fly_closed_loop(P, Pc, G, mission, sensing, act, X, wind, dt, n, rec, W, LWk, LW, FW, AW, max_airspeed, max_rate):
    """Fly ``n`` steps; fills ``rec``; returns the number of steps completed (fewer on divergence).

    ``P`` is the plant, ``Pc`` the model the law believes (the same, or with model errors).  The
    body of the loop is a kernel: attribute access to the NamedTuples costs nothing there.
    """
    heading = 0.0
    for k in range(n + 1):
        heading, diverged = closed_loop_step(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W,
                                             LWk, LW, FW, AW, max_airspeed, max_rate)
        if diverged:
            return k + 1
    return n


@entry
def start_outside(P, mission, sensing, X, wind, dt, rec, LWk, FW):
    """The step API's first observation (step 0); returns the reference heading."""
    return observe(P, mission, sensing, X, wind, dt, 0, 0.0, rec, LWk, FW)


@kernel
def step_outside(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, FW, AW,
                 max_airspeed, max_rate):
    """The step API's step (:func:`outside_step`), compiled without reference counting."""
    return outside_step(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, FW, AW,
                        max_airspeed, max_rate)


@block
def outside_step(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, FW, AW,
                 max_airspeed, max_rate):
    """Step ``k`` with the wrench a law outside the loop put in ``LWk.f_cmd`` (or, with
    ``LWk.direct``, the ten actuator commands in ``LWk.u_cmd``, whose wrench on the true state is
    recorded as the command): record its errors, advance, and observe step ``k + 1``.  Returns
    the heading and 0 (running or done), 1 (diverged) or 2 (the command is not finite: nothing done)."""
    command = LWk.u_cmd if LWk.direct[0] != 0.0 else LWk.f_cmd
    for i in range(command.shape[0]):
        if not math.isfinite(command[i]):
            return heading, 2
    if LWk.direct[0] != 0.0:
        actuator_wrench(P, X[0:6], air_density(P, X), LWk.u_cmd, W.B, W.nu, LWk.f_cmd)
    errors_for_record(G, LWk)
    diverged = advance(P, Pc, G, mission, sensing, act, X, wind, dt, n, k, heading, rec, W, LWk, LW, AW,
                       max_airspeed, max_rate)
    if not diverged and k < n:
        heading = observe(P, mission, sensing, X, wind, dt, k + 1, heading, rec, LWk, FW)
    return heading, 1 if diverged else 0
