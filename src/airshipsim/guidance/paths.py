"""Sampled references ``eta_d(t)`` with their first and second derivatives (path tracking).

A reference is sampled at every half step (``dt/2``), so that the RK4 stages of a controller
evaluated in continuous time find it at their own times.  Position derivatives are analytic;
the attitude reference is level with heading ``psi_d(t)``, whose quaternion derivatives follow
from ``q_dot = 1/2 q (x) [0; 0, 0, psi_dot]``.
"""

import math
from dataclasses import dataclass

import numpy as np

from airshipsim.jit import block, kernel
from airshipsim.memory import arrays_in_one_block


@dataclass(frozen=True)
class SampledReference:
    """``eta_d``, ``eta_d_dot``, ``eta_d_ddot`` (each ``(2 n + 1, 7)``) at times ``t`` (s)."""

    t: np.ndarray
    eta: np.ndarray
    eta_dot: np.ndarray
    eta_ddot: np.ndarray


@kernel
def _fill_reference(p, p_dot, p_ddot, psi, psi_dot, psi_ddot, eta, eta_dot, eta_ddot):
    """The rows of ``eta``, ``eta_dot`` and ``eta_ddot``: the path ``p`` and its derivatives in
    columns 0 to 2, and in columns 3 to 6 the level quaternion of heading ``psi`` and its first
    two time derivatives, ``q = (cos psi/2, 0, 0, sin psi/2)`` and ``q_dot = 1/2 q (x) [0; 0, 0,
    psi_dot]``: the values NumPy's column expressions gave, in one pass over the rows instead of
    some twenty strided columns."""
    for k in range(psi.shape[0]):
        for i in range(3):
            eta[k, i], eta_dot[k, i], eta_ddot[k, i] = p[k, i], p_dot[k, i], p_ddot[k, i]
        c, s = math.cos(psi[k] / 2), math.sin(psi[k] / 2)
        half_rate, rate2, half_acc = psi_dot[k] / 2, psi_dot[k] * psi_dot[k] / 4, psi_ddot[k] / 2
        eta[k, 3], eta[k, 6] = c, s
        eta_dot[k, 3], eta_dot[k, 6] = -s * half_rate, c * half_rate
        eta_ddot[k, 3], eta_ddot[k, 6] = -c * rate2 + -s * half_acc, -s * rate2 + c * half_acc
        for i in (4, 5):
            eta[k, i], eta_ddot[k, i] = 0.0, 0.0
            eta_dot[k, i] = 0.0 * half_rate  # -0.0 where the heading turns negative, as ever


MAX_HEADING_RATE = 1.0  # rad/s: a reference turning faster is a defect of the reference, not a manoeuvre


def assemble(t, p, p_dot, p_ddot, psi, psi_dot, psi_ddot) -> SampledReference:
    """The sampled reference of a path and heading; refuses a heading rate above
    ``MAX_HEADING_RATE`` (a wrapped or jumping heading would ask the law for an impulse)."""
    worst = int(np.argmax(np.abs(psi_dot)))
    if not abs(psi_dot[worst]) <= MAX_HEADING_RATE:
        raise ValueError(f"heading reference rate {psi_dot[worst]:.3g} rad/s at t = {t[worst]:.2f} s exceeds "
                         f"{MAX_HEADING_RATE} rad/s: the heading reference must be continuous")
    eta, eta_dot, eta_ddot = arrays_in_one_block([(len(t), 7)] * 3)
    _fill_reference(*(np.asarray(x, dtype=float) for x in (p, p_dot, p_ddot, psi, psi_dot, psi_ddot)), eta, eta_dot,
                    eta_ddot)
    return SampledReference(t, eta, eta_dot, eta_ddot)


def half_step_count(dt, t_end) -> int:
    """The number of half steps ``dt/2`` from 0 to ``t_end`` (s), both ends included."""
    return 2 * int(round(t_end / dt)) + 1


def half_step_times(dt, t_end):
    return 0.5 * dt * np.arange(half_step_count(dt, t_end))


def hold_point(dt, t_end, point_ned, psi=0.0) -> SampledReference:
    """A fixed point and heading (a reference that does not depend on the state)."""
    t = half_step_times(dt, t_end)
    n = len(t)
    p = np.tile(np.asarray(point_ned, float), (n, 1))
    zero3, zero = np.zeros((n, 3)), np.zeros(n)
    return assemble(t, p, zero3, zero3, np.full(n, psi), zero, zero)


def straight_line(dt, t_end, start_ned, velocity_ned) -> SampledReference:
    """Constant ground velocity ``v_d`` on a straight line, heading along it (mission 3)."""
    t = half_step_times(dt, t_end)
    v = np.asarray(velocity_ned, float)
    p = np.asarray(start_ned, float) + t[:, None] * v
    n = len(t)
    zero3, zero = np.zeros((n, 3)), np.zeros(n)
    return assemble(t, p, np.tile(v, (n, 1)), zero3, np.full(n, math.atan2(v[1], v[0])), zero, zero)


@block
def smooth_step(x):
    """``0 -> 1`` on ``[0, 1]`` with zero first and second derivatives at both ends (quintic):
    exactly 0 below and 1 above."""
    if not (x > 0 and x < 1):
        return 1.0 if x >= 1.0 else 0.0
    return math.pow(x, 3.0) * (10 - 15 * x + 6 * (x * x))


@block
def smooth_step_slope(x, width):
    """First derivative of ``smooth_step((y - y0) / width)`` with respect to ``y`` at
    ``x = (y - y0) / width`` (0 outside the ramp)."""
    return 30 * (x * x) * ((1 - x) * (1 - x)) / width if x > 0 and x < 1 else 0.0


@block
def smooth_step_curvature(x, width2):
    """Second derivative of ``smooth_step((y - y0) / width)`` with respect to ``y`` at
    ``x = (y - y0) / width``, ``width2 = width**2`` (0 outside the ramp)."""
    return 60 * x * (1 - x) * (1 - 2 * x) / width2 if x > 0 and x < 1 else 0.0


@kernel
def gradient(f, t, out):
    """``out = np.gradient(f, t)`` bit for bit, without its temporary arrays: second-order central
    differences inside (NumPy's formula for uneven spacing unless every step of ``t`` is the
    same), first-order ones at the ends."""
    n = f.shape[0]
    even = True
    for k in range(1, n - 1):
        even = even and t[k + 1] - t[k] == t[1] - t[0]
    for k in range(1, n - 1):
        if even:
            out[k] = (f[k + 1] - f[k - 1]) / (2. * (t[1] - t[0]))
        else:
            dx1, dx2 = t[k] - t[k - 1], t[k + 1] - t[k]
            a, b, c = -dx2 / (dx1 * (dx1 + dx2)), (dx2 - dx1) / (dx1 * dx2), dx1 / (dx2 * (dx1 + dx2))
            out[k] = a * f[k - 1] + b * f[k] + c * f[k + 1]
    out[0] = (f[1] - f[0]) / (t[1] - t[0])
    out[n - 1] = (f[n - 1] - f[n - 2]) / (t[n - 1] - t[n - 2])
