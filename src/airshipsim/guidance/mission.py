"""The 3-D mission of section IV.C: vertical take-off, an oval at constant altitude with an
altitude change on a straight leg, vertical landing.

Timeline (defaults): climb from the ground to 50 m at 1 m/s; hover 5 s; accelerate to 5 m/s
ground speed on an oval (two 600 m legs along North, East constant on each, joined by 100 m
semicircles: 0.25 m/s^2 of centripetal acceleration, which the 30 N side-force limit can give);
on the first leg, between about t = 90 and 180 s, a smooth climb by 10 m over 200 m of path
(at most 5 deg: with a level attitude reference a steeper climb puts the fins at a negative angle
of attack that the 35 N Fz limit cannot overcome), a hold and a return to 50 m; the rest of the
oval; decelerate back at the start point; hover 5 s; land vertically at 1 m/s, slowing to a
touchdown speed of 0.5 m/s rather than to rest, so that the reference meets the ground still
descending (a landing ends on the ground, ``airshipsim.sim.blocks.ground``, not in an
approach that never arrives), a second before the mission's end (the slower last ramp covers a
metre more), and goes on below it at that speed.
Speeds change along quintic smooth steps, so the reference has continuous first and second
derivatives.  The yaw reference is tangent to the path in cruise and into the wind in the
vertical phases, blended during the accelerations.
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from airshipsim.guidance.paths import (
    SampledReference,
    assemble,
    gradient,
    half_step_count,
    smooth_step,
    smooth_step_curvature,
    smooth_step_slope,
)
from airshipsim.jit import block, kernel
from airshipsim.memory import arrays_in_one_block

HEADING_SMOOTHING = 2.0  # s, standard deviation of the Gaussian that smooths the heading reference


@dataclass(frozen=True)
class MissionGeometry:
    altitude: float = 50.0  # m
    climb_speed: float = 1.0  # m/s
    cruise_speed: float = 5.0  # m/s, ground speed on the oval
    leg: float = 600.0  # m
    radius: float = 100.0  # m
    altitude_change: float = 10.0  # m, on the first leg
    altitude_change_start: float = 100.0  # m of arc length from the start of the oval
    altitude_change_length: float = 200.0  # m of path for the climb, and again for the descent
    altitude_change_hold: float = 40.0  # m of path at the new altitude
    ramp_vertical: float = 4.0  # s
    ramp_cruise: float = 10.0  # s
    hover: float = 5.0  # s
    touchdown_speed: float = 0.5  # m/s: the landing's descent at the ground (half the 1 m/s landing limit)

    @property
    def touchdown_time(self) -> float:
        """When the landing's reference meets the ground (s): its ramps (``v ramp / 2`` and
        ``(v + v_touch) ramp / 2`` of descent) and the 1 m/s between them cover the altitude."""
        v, ramp = self.climb_speed, self.ramp_vertical
        descent = self.altitude - v * ramp / 2 - (v + self.touchdown_speed) * ramp / 2
        return float(self.phase_times()[4]) + 2 * ramp + descent / v

    @property
    def oval_length(self) -> float:
        return 2 * self.leg + 2 * math.pi * self.radius

    def phase_times(self):
        """Start times of climb, hover, cruise, hover, landing, and the end (s)."""
        climb = self.altitude / self.climb_speed + self.ramp_vertical
        cruise = self.oval_length / self.cruise_speed + self.ramp_cruise
        t = np.cumsum([0.0, climb, self.hover, cruise, self.hover, climb])
        return t

    @property
    def duration(self) -> float:
        return float(self.phase_times()[-1])


@block
def _speed_at(t, start, end, v_max, ramp):
    """Speed and acceleration at time ``t`` of a move at rest outside ``[start, end]`` that ramps
    to ``v_max`` and back in ``ramp`` seconds each."""
    if not (t >= start and t <= end):
        return 0.0, 0.0
    x_up, x_down = (t - start) / ramp, (end - t) / ramp
    up, down = smooth_step(x_up), smooth_step(x_down)
    a = smooth_step_slope(x_up, ramp) if up < down else -smooth_step_slope(x_down, ramp)
    return v_max * min(up, down), v_max * a


@block
def _landing_speed_at(t, start, ground, end, v_max, v_touch, ramp):
    """Speed and acceleration at time ``t`` of the landing: at rest before ``start``, ramping to
    ``v_max`` in ``ramp`` seconds, then slowing to ``v_touch`` in ``ramp`` seconds as it meets the
    ground at ``ground`` (s), and on at ``v_touch`` until ``end``."""
    if not (t >= start and t <= end):
        return 0.0, 0.0
    if t > ground:
        return v_touch, 0.0
    x_up, x_down = (t - start) / ramp, (ground - t) / ramp
    up, down = smooth_step(x_up), smooth_step(x_down)
    if v_max * up < v_touch + (v_max - v_touch) * down:
        return v_max * up, v_max * smooth_step_slope(x_up, ramp)
    return v_touch + (v_max - v_touch) * down, -(v_max - v_touch) * smooth_step_slope(x_down, ramp)


@block
def _oval_point(s, L, R, length):
    """Position (N, E), tangent and curvature vector (per unit arc length) at arc length ``s`` of
    the oval of legs ``L`` and turns of radius ``R`` (m): the first leg along North from the
    origin, a right turn around ``(L, R)``, the leg back, a right turn around ``(0, R)``; ``s``
    taken modulo the oval's ``length``."""
    seg1, seg2, seg3 = L, L + math.pi * R, 2 * L + math.pi * R
    x = s if 0.0 <= s < length else s % length  # the same value: the remainder only past one lap
    if x < seg1:  # first leg
        return x, 0 * x, 1.0, 0.0, 0.0, 0.0
    if x < seg2:
        th = (x - seg1) / R
        sin, cos = math.sin(th), math.cos(th)
        return L + R * sin, R - R * cos, cos, sin, -sin / R, cos / R
    if x < seg3:  # the leg back
        return L - (x - seg2), 0 * x + 2 * R, -1.0, 0.0, 0.0, 0.0
    th = (x - seg3) / R
    sin, cos = math.sin(th), math.cos(th)
    return -R * sin, R + R * cos, -cos, -sin, sin / R, -cos / R


@block
def _bump_at(s, start, width, width2, hold, change):
    """Extra altitude (m) at arc length ``s`` on the first leg and its first two derivatives in
    ``s`` (``width2 = width**2``)."""
    x_up, x_down = (s - start) / width, (s - start - width - hold) / width
    h = change * (smooth_step(x_up) - smooth_step(x_down))
    h1 = change * (smooth_step_slope(x_up, width) - smooth_step_slope(x_down, width))
    return h, h1, change * (smooth_step_curvature(x_up, width2) - smooth_step_curvature(x_down, width2))


@block
def _unwrap_step(dd, correction):
    """``np.unwrap``'s running correction after a difference ``dd`` between two samples (rad):
    ``dd`` taken to ``[-pi, pi]`` (``pi`` for a positive ``dd`` on the boundary), nothing below
    ``pi``."""
    period, high = 2 * math.pi, math.pi
    if abs(dd) < high:
        return correction + 0.0
    wrapped = (dd - -high) % period + -high
    if wrapped == -high and dd > 0:
        wrapped = high
    return correction + (wrapped - dd)


@kernel
def _path_samples(half_dt, phases, speeds, oval, bump, t, p, p_dot, p_ddot, psi_path, v_h, in_cruise):
    """The rows of ``_mission_path`` at the times ``t[k] = half_dt k``, in one pass without
    temporary arrays: the three moves' speeds and accelerations, their arc lengths (the
    trapezoid rule, summed from the start), the oval with its altitude bump, and the path's
    heading ``psi_path`` unwrapped as ``np.unwrap`` does (rad).

    ``phases`` (s): the climb's, the landing's and the cruise's start and end (each end the start
    plus the move's duration) and the cruise phase's end (the next hover's start, the same time
    to the last bit or so), and the landing's touchdown; ``speeds``: the climb and cruise speeds (m/s), the vertical and
    cruise ramps (s), the mission's altitude (m) and the touchdown speed (m/s); ``oval``: leg, radius, length (m);
    ``bump``: start, width, width squared, hold, change (m)."""
    up = down = s = v_up = v_down = v = heading = correction = 0.0
    for k in range(t.shape[0]):
        t[k] = half_dt * k
        last_up, last_down, last_v, last_heading = v_up, v_down, v, heading
        v_up, a_up = _speed_at(t[k], phases[0], phases[1], speeds[0], speeds[2])
        v_down, a_down = _landing_speed_at(t[k], phases[2], phases[7], phases[3], speeds[0], speeds[5], speeds[2])
        v, a = _speed_at(t[k], phases[4], phases[5], speeds[1], speeds[3])
        if k > 0:
            step = t[k] - t[k - 1]
            up += 0.5 * (v_up + last_up) * step
            down += 0.5 * (v_down + last_down) * step
            s += 0.5 * (v + last_v) * step
        N, E, tN, tE, cN, cE = _oval_point(s, oval[0], oval[1], oval[2])
        h, h1, h2 = _bump_at(s, bump[0], bump[1], bump[2], bump[3], bump[4])
        climbed = min(max(up, 0.0), speeds[4]) - max(down, 0.0)  # the landing goes on through the ground
        p[k, 0], p[k, 1], p[k, 2] = N, E, -(climbed + h)
        p_dot[k, 0], p_dot[k, 1], p_dot[k, 2] = tN * v, tE * v, -(v_up - v_down + h1 * v)
        p_ddot[k, 0], p_ddot[k, 1] = cN * (v * v) + tN * a, cE * (v * v) + tE * a
        p_ddot[k, 2] = -(a_up - a_down + h2 * (v * v) + h1 * a)
        heading = math.atan2(tE, tN)
        if k > 0:
            correction = _unwrap_step(heading - last_heading, correction)
        psi_path[k], v_h[k] = heading + correction, v
        in_cruise[k] = t[k] > phases[4] and t[k] < phases[6]


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


@lru_cache(maxsize=8)
def mission_3d(dt: float, wind_from_deg: float, geometry: MissionGeometry = MissionGeometry(),
               t_end: float | None = None) -> SampledReference:
    """The sampled 3-D mission reference (every ``dt/2`` up to ``t_end``, default its duration).
    Kept for the last few arguments: the same arrays are returned again, so no caller may write to
    them (the loop only reads them).

    Its heading keeps the nose on the path in cruise (the paper's reference: the sideslip then
    varies around the oval with the wind); the crab heading is computed in the loop instead
    (``airshipsim.sim.blocks.reference.crab_heading``)."""
    g = geometry
    t_end = g.duration if t_end is None else t_end
    t, p, p_dot, p_ddot, psi_path, v_h, in_cruise = _mission_path(dt, g, max(t_end, g.duration))
    psi, psi_dot, psi_ddot = _heading(t, psi_path, v_h, in_cruise, math.radians(wind_from_deg), g)
    n = half_step_count(dt, t_end)
    return assemble(*(x[:n] for x in (t, p, p_dot, p_ddot, psi, psi_dot, psi_ddot)))


@lru_cache(maxsize=4)
def _mission_path(dt: float, g: MissionGeometry, span: float):
    """What the wind does not change, at every ``dt/2`` over ``span`` seconds (at least the whole
    mission: a shorter run is its beginning): times (s), position, velocity, acceleration (NED),
    the path's heading (rad, unwrapped), the horizontal speed (m/s) and where it cruises.  Kept,
    like ``mission_3d``, read only; the arrays of numbers are one allocation
    (``arrays_in_one_block``)."""
    n = half_step_count(dt, span)
    t, p, p_dot, p_ddot, psi_path, v_h = arrays_in_one_block([(n,), (n, 3), (n, 3), (n, 3), (n,), (n,)])
    in_cruise = np.empty(n, dtype=bool)
    t_climb, t_hover1, t_cruise, t_hover2, t_land, _ = g.phase_times()
    climb_dur = t_hover1 - t_climb
    phases = np.array([t_climb, t_climb + climb_dur, t_land, t_land + climb_dur, t_cruise,
                       t_cruise + (t_hover2 - t_cruise), t_hover2, g.touchdown_time])
    speeds = np.array([g.climb_speed, g.cruise_speed, g.ramp_vertical, g.ramp_cruise, g.altitude, g.touchdown_speed])
    oval = np.array([g.leg, g.radius, g.oval_length])
    width = g.altitude_change_length
    bump = np.array([g.altitude_change_start, width, width**2, g.altitude_change_hold, g.altitude_change])
    _path_samples(0.5 * dt, phases, speeds, oval, bump, t, p, p_dot, p_ddot, psi_path, v_h, in_cruise)
    return t, p, p_dot, p_ddot, psi_path, v_h, in_cruise


def gaussian_smooth(x, sigma, truncate=4.0):
    """``x`` convolved with a normalised Gaussian of ``sigma`` samples, cut at ``truncate`` sigmas,
    the ends extended with their values: ``scipy.ndimage.gaussian_filter1d`` with
    ``mode="nearest"``, computed as one product of NumPy's real FFTs (the same sums in another
    order: equal to a few ulp, 1e-14 rad on the mission's heading; 20 times faster at the
    400-sample sigma of a 0.01 s mission, where the direct sums took 0.1 to 0.16 s).  SciPy's
    signal and FFT packages, whose convolutions would do the same, cost a new process 0.5 to 1 s
    of imports: every sweep worker and every program that flies the 3-D mission paid it."""
    radius = int(truncate * sigma + 0.5)
    k = np.arange(-radius, radius + 1)
    weights = np.exp(-0.5 / sigma**2 * k**2)
    padded = np.pad(x, radius, mode="edge")
    size = 1 << (padded.size + weights.size - 2).bit_length()  # a power of two: no circular wrap, a fast FFT
    full = np.fft.irfft(np.fft.rfft(padded, size) * np.fft.rfft(weights / weights.sum(), size), size)
    return full[2 * radius: 2 * radius + len(x)]  # the "valid" part: each output's whole window inside


def _heading(t, psi_path, v_h, in_cruise, psi_wind, g: MissionGeometry):
    """Yaw reference: into the wind, blended with the cruise speed towards the path's heading
    ``psi_path`` (unwrapped).

    The path's heading turns by 2 pi around the oval; half way the target heading is moved back
    by 2 pi (the same attitude), so that the landing faces the wind again after a short turn.
    The reference itself is that target unwrapped: continuous, ending 2 pi from where it started
    (a quaternion of opposite sign, which the law's nearest-sign rule takes on the short arc), so
    that its rates are the rates of a continuous heading.  Where a leg meets a turn the path's
    heading rate steps from 0 to ``v / R``; the heading is smoothed by a zero-phase Gaussian of
    ``HEADING_SMOOTHING`` seconds, so that its acceleration stays bounded (the nose
    anticipates each turn by about that time) instead of being an impulse.
    """
    cruise = np.nonzero(in_cruise)[0]
    first, last = cruise[0], cruise[-1]
    offset = _wrap(psi_path[first] - psi_wind)
    relative_last = psi_path[last] - psi_path[first] + offset
    turns = relative_last - _wrap(relative_last)  # whole turns made around the oval
    target = np.empty(len(t))
    _heading_target(t, psi_path, v_h, in_cruise, psi_wind, psi_path[first], offset, turns,
                    0.5 * (t[first] + t[last]), g.cruise_speed, target)
    psi = gaussian_smooth(target, HEADING_SMOOTHING / (t[1] - t[0]))
    psi_dot, psi_ddot = arrays_in_one_block([(len(t),), (len(t),)])
    gradient(psi, t, psi_dot)
    gradient(psi_dot, t, psi_ddot)
    return psi, psi_dot, psi_ddot


@kernel
def _heading_target(t, psi_path, v_h, in_cruise, psi_wind, start, offset, turns, t_mid, cruise_speed, target):
    """The rows of ``_heading``'s target heading, unwrapped (rad): ``psi_wind`` plus, in
    cruise, the path's heading relative to ``start`` (``offset`` from the wind's at the start of
    the cruise, ``turns`` less after ``t_mid``) blended by ``v_h / cruise_speed`` (clipped to
    ``[0, 1]``), unwrapped as ``np.unwrap`` does."""
    raw = correction = 0.0
    for k in range(t.shape[0]):
        last_raw = raw
        relative = psi_path[k] - start + offset
        blend = min(max(v_h[k] / cruise_speed, 0.0), 1.0)
        moved = relative - (turns if in_cruise[k] and t[k] > t_mid else 0.0)
        raw = psi_wind + (blend * moved if in_cruise[k] else 0.0)
        if k > 0:
            correction = _unwrap_step(raw - last_raw, correction)
        target[k] = raw + correction
