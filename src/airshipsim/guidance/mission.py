"""The 3-D mission of section IV.C: vertical take-off, an oval at constant altitude with an
altitude change on a straight leg, vertical landing.

Timeline (defaults): climb from the ground to 50 m at 1 m/s; hover 5 s; accelerate to 5 m/s
ground speed on an oval (two 600 m legs along North, East constant on each, joined by 100 m
semicircles: 0.25 m/s^2 of centripetal acceleration, which the 30 N side-force limit can give);
on the first leg, between about t = 90 and 180 s, a smooth climb by 10 m over 200 m of path
(at most 5 deg: with a level attitude reference a steeper climb puts the fins at a negative angle
of attack that the 35 N Fz limit cannot overcome), a hold and a return to 50 m; the rest of the
oval; decelerate back at the start point; hover 5 s; land vertically at 1 m/s.
Speeds change along quintic smooth steps, so the reference has continuous first and second
derivatives.  The yaw reference is tangent to the path in cruise and into the wind in the
vertical phases, blended during the accelerations.
"""

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from airshipsim.guidance.paths import SampledReference, smooth_step_derivatives, assemble, half_step_times, smooth_step
from airshipsim.jit import kernel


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


def _speed_profile(t, start, duration, v_max, ramp):
    """Speed and acceleration of a move that starts at rest at ``start``, lasts ``duration`` and
    ramps to ``v_max`` and back in ``ramp`` seconds each (zero outside)."""
    x_up = (t - start) / ramp
    x_down = (start + duration - t) / ramp
    up, down = smooth_step(x_up), smooth_step(x_down)
    d_up, _ = smooth_step_derivatives(x_up, ramp)
    d_down, _ = smooth_step_derivatives(x_down, ramp)
    inside = (t >= start) & (t <= start + duration)
    v = np.where(inside, v_max * np.minimum(up, down), 0.0)
    a = np.where(inside, v_max * np.where(up < down, d_up, -d_down), 0.0)
    return v, a


def _arc_length(t, v):
    return np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])


def _oval(s, g: MissionGeometry):
    """Position (N, E), tangent and curvature vector (per unit arc length) on the oval at ``s``."""
    p, d1, d2 = np.empty((len(s), 2)), np.empty((len(s), 2)), np.empty((len(s), 2))
    _oval_points(np.asarray(s, dtype=float), g.leg, g.radius, g.oval_length, p, d1, d2)
    return p, d1, d2


@kernel
def _oval_points(s, L, R, length, p, d1, d2):
    """Rows of :func:`_oval`: the first leg along North from the origin, a right turn of radius
    ``R`` around ``(L, R)``, the leg back, a right turn around ``(0, R)``; ``s`` taken modulo the
    oval's ``length``: the values NumPy's masks over the samples gave, in one pass without their
    temporary arrays."""
    seg1, seg2, seg3 = L, L + math.pi * R, 2 * L + math.pi * R
    for k in range(s.shape[0]):
        x = s[k] % length
        if x < seg1:  # first leg
            p[k, 0], p[k, 1] = x, 0 * x
            d1[k, 0], d1[k, 1], d2[k, 0], d2[k, 1] = 1.0, 0.0, 0.0, 0.0
        elif x < seg2:
            th = (x - seg1) / R
            sin, cos = math.sin(th), math.cos(th)
            p[k, 0], p[k, 1], d1[k, 0], d1[k, 1] = L + R * sin, R - R * cos, cos, sin
            d2[k, 0], d2[k, 1] = -sin / R, cos / R
        elif x < seg3:  # the leg back
            p[k, 0], p[k, 1] = L - (x - seg2), 0 * x + 2 * R
            d1[k, 0], d1[k, 1], d2[k, 0], d2[k, 1] = -1.0, 0.0, 0.0, 0.0
        else:
            th = (x - seg3) / R
            sin, cos = math.sin(th), math.cos(th)
            p[k, 0], p[k, 1], d1[k, 0], d1[k, 1] = -R * sin, R + R * cos, -cos, -sin
            d2[k, 0], d2[k, 1] = sin / R, -cos / R


def _altitude_bump(s, g: MissionGeometry):
    """Extra altitude (m) on the first leg and its first two derivatives in ``s``."""
    start = g.altitude_change_start
    width, hold = g.altitude_change_length, g.altitude_change_hold
    x_up, x_down = (s - start) / width, (s - start - width - hold) / width
    h = g.altitude_change * (smooth_step(x_up) - smooth_step(x_down))
    u1, u2 = smooth_step_derivatives(x_up, width)
    w1, w2 = smooth_step_derivatives(x_down, width)
    return h, g.altitude_change * (u1 - w1), g.altitude_change * (u2 - w2)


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
    (:func:`airshipsim.sim.blocks.reference.crab_heading`)."""
    g = geometry
    t_end = g.duration if t_end is None else t_end
    t, p, p_dot, p_ddot, tangent, v_h, in_cruise = _mission_path(dt, g, max(t_end, g.duration))
    psi, psi_dot, psi_ddot = _heading(t, tangent, v_h, in_cruise, math.radians(wind_from_deg), g)
    n = len(half_step_times(dt, t_end))
    return assemble(*(x[:n] for x in (t, p, p_dot, p_ddot, psi, psi_dot, psi_ddot)))


@lru_cache(maxsize=4)
def _mission_path(dt: float, g: MissionGeometry, span: float):
    """What the wind does not change, at every ``dt/2`` over ``span`` seconds (at least the whole
    mission: a shorter run is its beginning): times (s), position, velocity, acceleration (NED),
    the path's tangent, the horizontal speed (m/s) and where it cruises.  Kept, like
    :func:`mission_3d`, read only."""
    t = half_step_times(dt, span)
    t_climb, t_hover1, t_cruise, t_hover2, t_land, _ = g.phase_times()
    climb_dur = t_hover1 - t_climb
    v_up, a_up = _speed_profile(t, t_climb, climb_dur, g.climb_speed, g.ramp_vertical)
    v_down, a_down = _speed_profile(t, t_land, climb_dur, g.climb_speed, g.ramp_vertical)
    v_h, a_h = _speed_profile(t, t_cruise, t_hover2 - t_cruise, g.cruise_speed, g.ramp_cruise)
    s = _arc_length(t, v_h)
    horizontal, tangent, curvature = _oval(s, g)
    bump, bump1, bump2 = _altitude_bump(s, g)
    climbed = np.clip(_arc_length(t, v_up), 0.0, g.altitude) - np.clip(_arc_length(t, v_down), 0.0, g.altitude)
    p = np.column_stack([horizontal, -(climbed + bump)])
    p_dot = np.column_stack([tangent * v_h[:, None], -(v_up - v_down + bump1 * v_h)])
    p_ddot = np.column_stack([curvature * (v_h**2)[:, None] + tangent * a_h[:, None],
                              -(a_up - a_down + bump2 * v_h**2 + bump1 * a_h)])
    return t, p, p_dot, p_ddot, tangent, v_h, (t > t_cruise) & (t < t_hover2)


def gaussian_smooth(x, sigma, truncate=4.0):
    """``x`` convolved with a normalised Gaussian of ``sigma`` samples, cut at ``truncate`` sigmas,
    the ends extended with their values: :func:`scipy.ndimage.gaussian_filter1d` with
    ``mode="nearest"``, computed by FFT overlap-add (the same sums in another order: equal to a
    few ulp, 1e-14 rad on the mission's heading; 20 times faster at the 400-sample sigma of a
    0.01 s mission, where the direct sums took 0.1 to 0.16 s).  SciPy's signal package, which
    brings most of SciPy with it, is imported here, by the 3-D mission alone: about a second of
    every other program's start."""
    from scipy.signal import oaconvolve

    radius = int(truncate * sigma + 0.5)
    k = np.arange(-radius, radius + 1)
    weights = np.exp(-0.5 / sigma**2 * k**2)
    return oaconvolve(np.pad(x, radius, mode="edge"), weights / weights.sum(), mode="valid")


def _heading(t, tangent, v_h, in_cruise, psi_wind, g: MissionGeometry):
    """Yaw reference: into the wind, blended with the cruise speed towards the path tangent.

    The tangent turns by 2 pi around the oval; half way the target heading is moved back by
    2 pi (the same attitude), so that the landing faces the wind again after a short turn.  The
    reference itself is that target unwrapped: continuous, ending 2 pi from where it started (a
    quaternion of opposite sign, which the law's nearest-sign rule takes on the short arc), so
    that its rates are the rates of a continuous heading.  Where a leg meets a turn the tangent's
    rate steps from 0 to ``v / R``; the heading is smoothed by a zero-phase Gaussian of
    :data:`HEADING_SMOOTHING` seconds, so that its acceleration stays bounded (the nose
    anticipates each turn by about that time) instead of being an impulse.
    """
    psi_path = np.unwrap(np.arctan2(tangent[:, 1], tangent[:, 0]))
    cruise = np.nonzero(in_cruise)[0]
    first, last = cruise[0], cruise[-1]
    relative = psi_path - psi_path[first] + _wrap(psi_path[first] - psi_wind)
    turns = relative[last] - _wrap(relative[last])  # whole turns made around the oval
    blend = np.clip(v_h / g.cruise_speed, 0.0, 1.0)
    second_half = in_cruise & (t > 0.5 * (t[first] + t[last]))
    target = psi_wind + np.where(in_cruise, blend * (relative - np.where(second_half, turns, 0.0)), 0.0)
    psi = gaussian_smooth(np.unwrap(target), HEADING_SMOOTHING / (t[1] - t[0]))
    psi_dot = np.gradient(psi, t)
    return psi, psi_dot, np.gradient(psi_dot, t)
