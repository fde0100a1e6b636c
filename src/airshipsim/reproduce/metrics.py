"""Metrics of one run, computed from its dataset (one row of ``metrics.csv``)."""

import math

import numpy as np

AXES = ("Fx", "Fy", "Fz", "Mx", "My", "Mz")
POSITION_AXES = ("N", "E", "D")
OVERSHOOT_THRESHOLD = 0.05  # m: beyond the target by more than this counts as overshoot
SLIDING_BAND = 0.01  # m/s: |sigma_N| below this is "on the sliding surface"


def _positioning_target(ds):
    """``(target NED, radius)`` of a positioning run (the result's attributes), else ``(None, None)``."""
    if ds.attrs["mission_kind"] != "positioning":
        return None, None
    return np.asarray(ds.attrs["target_ned"], dtype=float), float(ds.attrs["radius"])


def distance_to_reference(ds):
    return np.sqrt(sum((ds[a].values - ds[f"{a}_ref"].values) ** 2 for a in POSITION_AXES))


def distance_to_path(ds):
    """Distance (m) from each flown point to the nearest point of the whole sampled reference path
    (3-D): how far the airship is from the path, whatever the timing along it."""
    from scipy.spatial import cKDTree

    path = np.column_stack([ds.N_ref.values, ds.E_ref.values, ds.D_ref.values])
    distance, _ = cKDTree(path).query(np.column_stack([ds.N.values, ds.E.values, ds.D.values]))
    return distance


def horizontal_distance_to_target(ds):
    target, _ = _positioning_target(ds)
    return np.hypot(ds.N.values - target[0], ds.E.values - target[1])


def held_from(values, band):
    """Index from which ``|values| < band`` for good (len(values) if never)."""
    outside = np.nonzero(np.abs(values) >= band)[0]
    return 0 if len(outside) == 0 else outside[-1] + 1


def rise_time(t, distance):
    """Time to cover 90 % of the initial distance (s), NaN if never (for positioning, the
    distance to the virtual circle)."""
    reached = np.nonzero(distance <= 0.1 * distance[0])[0]
    return float(t[reached[0]]) if len(reached) and distance[0] > 0 else math.nan


def overshoot(t, error):
    """``(overshoot, duration)`` of an error that starts on one side of zero (m, s)."""
    side = np.sign(error[0])
    if side == 0:
        return 0.0, 0.0
    beyond = -side * error
    dt = t[1] - t[0]
    return float(max(beyond.max(), 0.0)), float(np.sum(beyond > OVERSHOOT_THRESHOLD) * dt)


def chattering_index(ds, limits):
    """Roughness of the commanded wrench: the mean over steps and axes of its second difference
    ``|f[k+1] - 2 f[k] + f[k-1]|``, relative to the axis limit.  A smooth command, however large
    its transients, scores about ``dt^2 |f''|`` (near 0); switching from step to step scores
    the size of the switch."""
    f = ds.force_cmd.values
    return float(np.mean(np.abs(np.diff(f, n=2, axis=0)) / limits))


def run_metrics(ds, limits) -> dict:
    """Every metric of ``metrics.csv`` for one run."""
    t = ds.time.values
    dt = t[1] - t[0]
    d = distance_to_reference(ds)
    row = {"rms_distance_m": float(np.sqrt(np.mean(d**2))), "max_distance_m": float(d.max()),
           "final_distance_m": float(d[-1])}
    target, radius = _positioning_target(ds)
    reference_end = np.array([ds[f"{a}_ref"].values[-1] for a in POSITION_AXES])
    goal = target if target is not None else reference_end
    for axis, g in zip(POSITION_AXES, goal):
        o, o_t = overshoot(t, ds[axis].values - g) if target is not None else (math.nan, math.nan)
        row[f"overshoot_{axis}_m"], row[f"overshoot_{axis}_s"] = o, o_t
    if target is not None:
        h = horizontal_distance_to_target(ds)
        to_circle = np.maximum(h - radius, 0.0)  # the virtual circle is the target
        row["rise_time_s"] = rise_time(t, np.hypot(to_circle, ds.D.values - target[2]))
        inside = held_from(to_circle, 0.1)
        row["settling_time_s"] = float(t[inside]) if inside < len(t) else math.nan
    else:
        row["rise_time_s"] = row["settling_time_s"] = math.nan
    tail = t >= 0.8 * t[-1]
    row["steady_altitude_error_m"] = float(np.mean(-(ds.D.values - ds.D_ref.values)[tail]))
    v_error = ds.v_ground.values - ds.v_ref.values
    row["rms_velocity_error_m_s"] = float(np.sqrt(np.mean(np.sum(v_error**2, axis=1))))
    force = ds.force.values
    for i, axis in enumerate(AXES):
        row[f"effort_{axis}"] = float(np.sum(np.abs(force[:, i])) * dt)
    row["effort_over_limits_s"] = float(np.sum(np.abs(force) / limits) * dt)
    for i, axis in enumerate(AXES):
        row[f"saturated_{axis}_s"] = float(np.sum(np.abs(force[:, i]) >= 0.999 * limits[i]) * dt)
    row["chattering_index"] = chattering_index(ds, limits)
    reach = held_from(ds.sigma.sel(eta="N").values, SLIDING_BAND)
    row["sliding_reached_s"] = float(t[reach]) if reach < len(t) else math.nan
    row["distance_at_sliding_m"] = float(np.abs(ds.z1.sel(eta="N").values[reach])) if reach < len(t) else math.nan
    row["max_airspeed_m_s"] = float(ds.airspeed.max())
    row["min_airspeed_m_s"] = float(ds.airspeed.min())
    return row
