"""Metrics of one run (one row of ``metrics.csv`` and of a sweep's table), computed from what the
metrics read of its flight (``Flown``): taken from a labelled result (``flown``) or
straight from the compiled loop's record (``flown_from_record``, a sweep's run: no labelled
result is built), the same values either way."""

import math
from typing import NamedTuple

import numpy as np

from airshipsim.metrics.elements import metric_elements
from airshipsim.model.state import NORTH
from airshipsim.sim.result import airspeed, ground_velocities, reader_attributes

AXES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
POSITION_AXES = ("N", "E", "D")
OVERSHOOT_THRESHOLD = 0.05  # m: an excursion past the target smaller than this is no overshoot
SLIDING_BAND = 0.01  # m/s: |sigma_N| below this is "on the sliding surface"
# s: saturation episodes closer than the actuators' first-order time constant (0.5 s, results.tex)
# are one: the lagged actuator has not left its limit in between
SATURATION_MERGE_S = 0.5
# s: the airspeed's extremes are read on its centred moving mean over this window, the signal a
# figure of the run shows: four actuator time constants, the shortest time over which the
# controls change the airspeed; the gusts' faster part is not the law's doing
AIRSPEED_WINDOW_S = 2.0


class Flown(NamedTuple):
    """What the metrics read of a flight, over its time (docs/results.md names the variables)."""

    t: np.ndarray  # (k,) s
    position: tuple  # N, E, D (m), three (k,) arrays
    position_ref: tuple  # N_ref, E_ref, D_ref (m)
    v_ground: np.ndarray  # (k, 3) NED, m/s
    v_ref: np.ndarray  # (k, 3) NED, m/s
    force: np.ndarray  # (k, 6) acting wrench, N and N m
    force_cmd: np.ndarray  # (k, 6) the law's wrench
    force_demand: np.ndarray  # (k, 6) the wrench entering the saturation
    sigma_N: np.ndarray  # (k,) sliding variable, N component (m/s)
    z1_N: np.ndarray  # (k,) backstepping error, N component (m)
    airspeed: np.ndarray  # (k,) m/s
    mission_kind: str
    target_ned: list  # m (the result's attribute)
    radius: float  # m
    wrench_limits: np.ndarray  # (6,) the airship's, N and N m


def flown(ds) -> Flown:
    """What the metrics read of a labelled result."""
    return Flown(ds.time.values, tuple(ds[a].values for a in POSITION_AXES),
                 tuple(ds[f"{a}_ref"].values for a in POSITION_AXES), ds.v_ground.values, ds.v_ref.values,
                 ds.force.values, ds.force_cmd.values, ds.force_demand.values, ds.sigma.sel(eta="N").values,
                 ds.z1.sel(eta="N").values,
                 ds.airspeed.values, ds.attrs["mission_kind"], ds.attrs["target_ned"], float(ds.attrs["radius"]),
                 np.asarray(ds.attrs["wrench_limits"], dtype=float))


def flown_from_record(scenario, airship, t, wind, rec, k) -> Flown:
    """What the metrics read of the first ``k`` rows of a compiled loop's record ``rec`` flown in
    ``wind`` (k, 3, NED) at times ``t`` (s): the values ``flown`` reads of its labelled result."""
    X = rec.X[:k]
    attrs = reader_attributes(scenario)
    return Flown(t[:k], tuple(X[:, NORTH + i] for i in range(3)), tuple(rec.eta_ref[:k, i] for i in range(3)),
                 ground_velocities(X, wind[:k])[1], rec.v_ref[:k], rec.f[:k], rec.f_cmd[:k], rec.f_demand[:k],
                 rec.sigma[:k, 0],
                 rec.z1[:k, 0], airspeed(X), attrs["mission_kind"],
                 attrs["target_ned"], float(attrs["radius"]), airship.params.wrench_max)


def _positioning_target(run: Flown):
    """``(target NED, radius)`` of a positioning run, else ``(None, None)``."""
    if run.mission_kind != "positioning":
        return None, None
    return np.asarray(run.target_ned, dtype=float), run.radius


def distance_to_path(ds):
    """Distance (m) from each flown point to the nearest point of the whole sampled reference path
    (3-D): how far the airship is from the path, whatever the timing along it."""
    from scipy.spatial import cKDTree

    path = np.column_stack([ds.N_ref.values, ds.E_ref.values, ds.D_ref.values])
    distance, _ = cKDTree(path).query(np.column_stack([ds.N.values, ds.E.values, ds.D.values]))
    return distance


def horizontal_distance_to_target(run: Flown):
    target, _ = _positioning_target(run)
    return np.hypot(run.position[0] - target[0], run.position[1] - target[1])


def held_from(values, band):
    """Index from which ``|values| < band`` for good (len(values) if never)."""
    outside = np.nonzero(np.abs(values) >= band)[0]
    return 0 if len(outside) == 0 else outside[-1] + 1


def rise_time(t, distance):
    """Time to cover 90 % of the initial distance (s), NaN if never (for positioning, the
    distance to the virtual circle)."""
    reached = np.nonzero(distance <= 0.1 * distance[0])[0]
    return float(t[reached[0]]) if len(reached) and distance[0] > 0 else math.nan


def overshoot(t, error, threshold=OVERSHOOT_THRESHOLD):
    """``(overshoot, duration)`` (m, s) of an error that starts on one side of zero: the first
    excursion past zero, from the sample that crosses to the first one back on the starting side
    (or the run's end), its peak and its length; ``(0, 0)`` if the error never crosses, or if that
    first excursion peaks within ``threshold`` (m) of zero."""
    side = np.sign(error[0])
    beyond = -side * error
    crossed = np.nonzero(beyond > 0)[0]
    if side == 0 or len(crossed) == 0:
        return 0.0, 0.0
    start = crossed[0]
    back = np.nonzero(beyond[start:] <= 0)[0]
    end = start + back[0] if len(back) else len(t) - 1
    peak = float(beyond[start:end + 1].max())
    if peak <= threshold:
        return 0.0, 0.0
    return peak, float(t[end] - t[start])


def moving_mean(t, values, window):
    """Centred moving mean of ``values`` sampled at the times ``t`` over ``window`` seconds
    (shorter windows at the ends, where the centred one leaves the run)."""
    n = max(1, int(round(window / (t[1] - t[0]))))
    half = n // 2
    total = np.concatenate(([0.0], np.cumsum(values)))
    index = np.arange(len(values))
    low, high = np.maximum(index - half, 0), np.minimum(index - half + n, len(values))
    return (total[high] - total[low]) / (high - low)


FORCES, MOMENTS = ("Fx", "Fy", "Fz"), ("Mx", "My", "Mz")


def metric_unit(name: str) -> str:
    """The unit of a metric of ``run_metrics`` (UDUNITS spelling; ``"1"`` for a count or a
    ratio), from its name: ``_m_s`` m/s, ``_m`` m, ``_s`` s, ``effort_<force>`` N s,
    ``effort_<moment>`` N m s, episodes a count, the chattering index and the command's RMS over
    its limits dimensionless."""
    if name.startswith("effort_") and name[7:] in FORCES + MOMENTS:
        return "N s" if name[7:] in FORCES else "N m s"
    for suffix, unit in (("_m_s", "m/s"), ("_m", "m"), ("_s", "s")):
        if name.endswith(suffix):
            return unit
    return "1"


def run_metrics(ds, limits) -> dict:
    """Every metric of ``metrics.csv`` for one run: its labelled result ``ds`` or ``Flown``.

    What the metrics sum over the flight is formed in one compiled pass (``metric_elements``)
    and summed by NumPy: the values of NumPy's expressions, bit for bit (``tests/test_reproduce.py``).
    Saturation is the wrench entering the saturation beyond its limit (``force_demand``: what the
    actuation clips, not the lagged wrench that reaches the limit later and leaves it sooner):
    ``saturated_<axis>_s`` its total time, ``saturation_episodes_<axis>`` the number of episodes
    (those apart by less than ``SATURATION_MERGE_S`` joined); in the ideal configuration nothing is clipped, and they count
    the command beyond the limits a real actuator would have.  The airspeed's extremes are those of
    its ``AIRSPEED_WINDOW_S`` moving mean.  ``rms_command_over_limits`` is the RMS of the law's
    command over its limit, summed over the six axes (dimensionless).  The chattering index is the roughness of the
    commanded wrench: the mean over steps and axes of its second difference
    ``|f[k+1] - 2 f[k] + f[k-1]|`` relative to the axis limit (a smooth command, however large its
    transients, scores about ``dt^2 |f''|``, near 0; switching from step to step scores the size of
    the switch)."""
    run = ds if isinstance(ds, Flown) else flown(ds)
    t = run.t
    dt = t[1] - t[0]
    tail_start = int(np.argmax(t >= 0.8 * t[-1]))  # the last fifth of the flight
    d2, d_max, d_final, tail, v_error2, abs_force, saturated, episodes, over_limits, chattering = metric_elements(
        run.position, run.position_ref, run.v_ground, run.v_ref, run.force, run.force_cmd, run.force_demand,
        np.asarray(limits, dtype=float), tail_start, int(round(SATURATION_MERGE_S / dt)))
    row = {"rms_distance_m": float(np.sqrt(np.mean(d2))), "max_distance_m": float(d_max),
           "final_distance_m": float(d_final)}
    target, radius = _positioning_target(run)
    reference_end = np.array([x_ref[-1] for x_ref in run.position_ref])
    goal = target if target is not None else reference_end
    for axis, x, g in zip(POSITION_AXES, run.position, goal):
        o, o_t = overshoot(t, x - g) if target is not None else (math.nan, math.nan)
        row[f"overshoot_{axis}_m"], row[f"overshoot_{axis}_s"] = o, o_t
    if target is not None:
        h = horizontal_distance_to_target(run)
        to_circle = np.maximum(h - radius, 0.0)  # the virtual circle is the target
        row["rise_time_s"] = rise_time(t, np.hypot(to_circle, run.position[2] - target[2]))
        inside = held_from(to_circle, 0.1)
        row["settling_time_s"] = float(t[inside]) if inside < len(t) else math.nan
    else:
        row["rise_time_s"] = row["settling_time_s"] = math.nan
    row["steady_altitude_error_m"] = float(np.mean(tail))
    row["rms_velocity_error_m_s"] = float(np.sqrt(np.mean(v_error2)))
    for i, axis in enumerate(AXES):
        row[f"effort_{axis}"] = float(np.sum(abs_force[i]) * dt)
    row["effort_over_limits_s"] = float(np.sum(over_limits) * dt)
    command_share = run.force_cmd / np.asarray(limits, dtype=float)
    row["rms_command_over_limits"] = float(np.sum(np.sqrt(np.mean(command_share * command_share, axis=0))))
    for i, axis in enumerate(AXES):
        row[f"saturated_{axis}_s"] = float(saturated[i] * dt)
        row[f"saturation_episodes_{axis}"] = int(episodes[i])
    row["chattering_index"] = float(np.mean(chattering)) if chattering.size else math.nan  # fewer than 3 steps
    reach = held_from(run.sigma_N, SLIDING_BAND)
    row["sliding_reached_s"] = float(t[reach]) if reach < len(t) else math.nan
    row["distance_at_sliding_m"] = float(np.abs(run.z1_N[reach])) if reach < len(t) else math.nan
    airspeed_mean = moving_mean(t, run.airspeed, AIRSPEED_WINDOW_S)
    row["max_airspeed_m_s"] = float(airspeed_mean.max())
    row["min_airspeed_m_s"] = float(airspeed_mean.min())
    return row
