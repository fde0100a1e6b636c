"""Fixed-step RK4 integration of the plant (compiled), and a ``solve_ivp`` reference.

Inputs are held over a step (zero-order hold).  The wind is given at the step boundaries and
varies linearly inside a step, so its rate is constant over the step and the wind-rate terms of
the dynamics are consistent with the kinematics.  A wind table (``wind_table``) has six
columns per step boundary: the wind met by the airship (NED, m/s) and the part of it that is an
air mass accelerating as a whole (its rate enters as ``a_w``; the rest is a frozen field, see
``airshipsim.model.dynamics``).  The quaternion is renormalised after every
step.  In *wrench mode* the held input is the wrench ``f``; in *actuator mode* it is the
actuator vector ``u``, and ``f(u, x)`` is re-evaluated at each stage (the tail-surface forces
depend on the airspeed).
"""

import math

import numpy as np

from airshipsim.jit import block, entry, kernel
from airshipsim.model.atmosphere import isa_density_anchored
from airshipsim.model.dynamics import make_workspace
from airshipsim.model.frames import normalize_quaternion
from airshipsim.model.inputs import ACTUATOR_MODE, held_input_derivative, held_virtual_derivative, held_virtual_inputs
from airshipsim.model.state import DOWN, N_STATE, QUATERNION

GUST_FORMS = ("frozen", "air-mass")


def wind_table(wind_ned, air_mass_ned=None) -> np.ndarray:
    """``(n, 6)`` wind table: the wind ``wind_ned`` (n, 3) met by the airship, and the part of it
    ``air_mass_ned`` (n, 3; default none) that is an air mass accelerating as a whole."""
    wind = np.asarray(wind_ned, dtype=float)
    table = np.empty((len(wind), 6))  # filled by blocks: np.hstack copies three values at a time (5 times slower)
    table[:, 0:3] = wind
    table[:, 3:6] = 0.0 if air_mass_ned is None else air_mass_ned
    return table


@block
def wind_rates(wind0, wind1, dt, W):
    """Rates over the step (constant inside it) of the wind met and of the air mass, into
    ``W.wind_rate`` and ``W.air_mass_rate``, from two rows of a wind table (``wind_table``)."""
    for i in range(3):
        W.wind_rate[i] = (wind1[i] - wind0[i]) / dt
        W.air_mass_rate[i] = (wind1[3 + i] - wind0[3 + i]) / dt


@block
def wind_at(wind0, wind1, frac, W):
    """Wind met at fraction ``frac`` of the step (linear inside a step), into ``W.wind``."""
    for i in range(3):
        W.wind[i] = wind0[i] + frac * (wind1[i] - wind0[i])


@block
def stage_wind(wind0, wind1, frac, dt, W):
    """Wind at fraction ``frac`` of the step and its rates, into ``W``."""
    wind_at(wind0, wind1, frac, W)
    wind_rates(wind0, wind1, dt, W)


@block
def _stage(P, X, held, mode, wind0, wind1, frac, rho, Xdot, W):
    wind_at(wind0, wind1, frac, W)
    held_virtual_derivative(P, X, rho, held, mode, W, Xdot)


@kernel
def stage_state(X, k, h, out):
    """``out = X + h k``: the state at which an RK4 stage is evaluated."""
    for i in range(N_STATE):
        out[i] = X[i] + h * k[i]


@block
def rk4_combine(X, dt, W):
    """``X += dt/6 (k1 + 2 k2 + 2 k3 + k4)``, then renormalise the quaternion."""
    for i in range(N_STATE):
        X[i] += dt / 6.0 * (W.k1[i] + 2.0 * W.k2[i] + 2.0 * W.k3[i] + W.k4[i])
    normalize_quaternion(X[QUATERNION])


@block
def rk4_step(P, X, held, mode, wind0, wind1, dt, W):
    """Advance ``X`` in place by one RK4 step of ``dt`` seconds (wind ``wind0 -> wind1``).

    The four stages are one loop around one (inlined) evaluation of the plant, so the compiled
    step holds the plant once and calls nothing per stage.  What the held input and the wind
    table fix for the whole step (the wind's rates, the virtual inputs of held actuators) is
    computed once, before the stages.  Each stage's air density follows from the pressure at the
    workspace's anchor by a series (``isa_density_anchored``)."""
    wind_rates(wind0, wind1, dt, W)
    held_virtual_inputs(held, mode, W)
    for stage in range(4):
        if stage == 0:
            at, k, frac = X, W.k1, 0.0
        elif stage == 1:
            stage_state(X, W.k1, 0.5 * dt, W.X_stage)
            at, k, frac = W.X_stage, W.k2, 0.5
        elif stage == 2:
            stage_state(X, W.k2, 0.5 * dt, W.X_stage)
            at, k, frac = W.X_stage, W.k3, 0.5
        else:
            stage_state(X, W.k3, dt, W.X_stage)
            at, k, frac = W.X_stage, W.k4, 1.0
        _stage(P, at, held, mode, wind0, wind1, frac, isa_density_anchored(-at[DOWN], P.temperature_offset, W.anchor), k, W)
    rk4_combine(X, dt, W)


@block
def is_diverged(X, max_airspeed, max_rate):
    """True if ``X`` is not finite or its airspeed or body rate exceeds the given bounds."""
    for i in range(N_STATE):
        if not math.isfinite(X[i]):
            return True
    V2 = X[0] * X[0] + X[1] * X[1] + X[2] * X[2]
    w2 = X[3] * X[3] + X[4] * X[4] + X[5] * X[5]
    return V2 > max_airspeed * max_airspeed or w2 > max_rate * max_rate


@kernel
def copy_into(source, target):
    """``target[:] = source`` element by element (no temporary)."""
    for i in range(source.shape[0]):
        target[i] = source[i]


@kernel
def all_finite(values):
    """Whether every entry of ``values`` is finite."""
    for i in range(values.shape[0]):
        if not math.isfinite(values[i]):
            return False
    return True


@kernel
def saturate(command, low, high, out):
    """``out = clip(command, low, high)``."""
    for i in range(command.shape[0]):
        out[i] = min(max(command[i], low[i]), high[i])


def lag_decay(tau, dt):
    """``exp(-dt / tau)`` per channel (0 where ``tau = 0``: no lag)."""
    tau = np.asarray(tau, dtype=float)
    return np.where(tau > 0, np.exp(-dt / np.where(tau > 0, tau, 1.0)), 0.0)


@kernel
def wrap_angle(angle):
    """``angle`` (rad) brought into ``[-pi, pi)``."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@kernel
def lag_step(y, command, low, high, decay, periodic, max_step):
    """Saturate ``command`` to ``[low, high]`` and advance the first-order lag ``y`` in place,
    exactly: ``y <- c + exp(-dt/tau) (y - c)`` (physics.md 1.3), ``decay = exp(-dt/tau)``; no
    periodic channel (a tilt, the only inputs with a rate limit, ``max_steps``) moves by more
    than ``max_step`` in a step (its rate limit times ``dt``; ``inf``: none).  The other channels
    skip that test: the loop over them stays as fast as the plain lag.

    A ``periodic`` channel (a tilt that turns through the full circle) is an angle: it is not
    clipped, and it lags along the shortest arc, ``y - c`` taken in ``[-pi, pi)``, instead of
    turning the thrust through every direction when the command wraps at +-180 deg.
    A gap below 1e-200 is closed: held commands would otherwise decay it into subnormal numbers,
    which cost the CPU a hundred times more per operation."""
    for i in range(y.shape[0]):
        if periodic[i]:
            c = command[i]
            gap = decay[i] * wrap_angle(y[i] - c)
            moved = wrap_angle(c + (gap if abs(gap) > 1e-200 else 0.0))
            change = wrap_angle(moved - y[i])
            y[i] = moved if abs(change) <= max_step[i] else wrap_angle(y[i] + math.copysign(max_step[i], change))
        else:
            c = min(max(command[i], low[i]), high[i])
            gap = decay[i] * (y[i] - c)
            y[i] = c + (gap if abs(gap) > 1e-200 else 0.0)


def max_steps(P, mode, dt) -> np.ndarray:
    """Each input's largest change in a step of ``dt`` seconds: the tilt servos' rate limit
    (``P.tilt_rate``, rad/s) in actuator mode, no limit (``inf``) for every other input (which
    ``lag_step`` applies to the periodic channels alone: the tilts)."""
    if mode != ACTUATOR_MODE:
        return np.full(6, np.inf)
    steps = np.full(10, np.inf)
    steps[6:10] = P.tilt_rate * dt
    return steps


def periodic_channels(P, mode) -> np.ndarray:
    """1 for the inputs that are angles turning through the full circle (the tilts of actuator
    mode whose range spans 360 deg), 0 for the others."""
    if mode != ACTUATOR_MODE:
        return np.zeros(6, dtype=np.int64)
    full_circle = (P.u_max - P.u_min) >= 2.0 * math.pi - 1e-9
    full_circle[:6] = False
    return full_circle.astype(np.int64)


@entry
def fly_open_loop(P, X, commands, mode, lagged, low, high, decay, periodic, max_step, wind, dt, X_out, applied_out,
                  max_airspeed, max_rate, W):
    """Fly ``len(commands)`` steps with the given input history (wrench or actuator).

    Each command passes saturation ``[low, high]`` and the lag (``decay = exp(-dt/tau)``, state
    ``lagged``; ``periodic`` channels are angles, ``max_step`` the rate limits, see ``lag_step``)
    and is held over its step.
    ``wind`` is a wind table (``wind_table``), one row per step boundary.  ``X_out[k]`` is
    the state at step ``k``, ``applied_out[k]`` the input applied from step ``k``.  Returns the number of
    steps completed: fewer than requested if the state diverged.
    """
    return _open_loop_steps(P, X, commands, mode, lagged, low, high, decay, periodic, max_step, wind, dt, X_out,
                            applied_out, max_airspeed, max_rate, W)


@kernel
def _open_loop_steps(P, X, commands, mode, lagged, low, high, decay, periodic, max_step, wind, dt, X_out,
                     applied_out, max_airspeed, max_rate, W):
    """The steps of ``fly_open_loop`` in a kernel: the inlined RK4 step counts no references."""
    n = commands.shape[0]
    copy_into(X, X_out[0])
    for k in range(n):
        lag_step(lagged, commands[k], low, high, decay, periodic, max_step)
        copy_into(lagged, applied_out[k])
        rk4_step(P, X, lagged, mode, wind[k], wind[k + 1], dt, W)
        copy_into(X, X_out[k + 1])
        if is_diverged(X, max_airspeed, max_rate):
            return k + 1
    return n


def reference_solution(P, X0, held, mode, wind_ned, t_end, rtol=1e-10, atol=1e-10, t_eval=None):
    """Integrate the same right-hand side with ``solve_ivp`` (RK45) under a constant input and wind.

    The quaternion is not renormalised (the exact flow keeps its norm).  Returns the
    ``OdeResult`` of scipy (imported here, by the tests' oracle alone: about 0.4 s of every start).
    """
    from scipy.integrate import solve_ivp

    W = make_workspace()
    W.wind[:] = wind_ned

    def rhs(_t, X):
        Xdot = np.empty(N_STATE)
        held_input_derivative(P, X, held, mode, W, Xdot)
        return Xdot

    return solve_ivp(rhs, (0.0, t_end), np.asarray(X0, dtype=float), method="RK45",
                     rtol=rtol, atol=atol, t_eval=t_eval)
