"""The claims' metrics on constructed signals whose answers are known: an overshoot, a saturation
episode, the airspeed's moving mean, oscillation swings, the turns of a path, a signal's activity."""

import numpy as np
import xarray as xr

from airshipsim.metrics.elements import metric_elements
from airshipsim.metrics.run import SATURATION_MERGE_S, moving_mean, overshoot
from airshipsim.reproduce.claims import activity, saturated_time, swings, turns

T = np.arange(0.0, 100.0, 0.01)


def test_the_overshoot_is_the_first_excursion_past_the_target_from_crossing_to_return():
    """An error from -10 m that passes zero at t = 20 s, peaks at 0.8 m, returns at t = 30 s, then
    wobbles 2 cm around zero for the rest of the run: the overshoot is 0.8 m over 10 s (the wobble
    of the resting phase is not counted, as the old 'time beyond 5 cm' counted it)."""
    error = np.where(T < 20, -10 + 0.5 * T, 0.0)
    excursion = (T >= 20) & (T < 30)
    error[excursion] = 0.8 * np.sin(np.pi * (T[excursion] - 20) / 10)
    error[T >= 30] = -0.02 * np.sin(2 * np.pi * T[T >= 30])
    error[(T >= 20) & (T < 20.005)] = 1e-9  # crossing at t = 20 s
    size, duration = overshoot(T, error)
    assert np.isclose(size, 0.8, atol=1e-4) and np.isclose(duration, 10.0, atol=0.02)
    wobble = np.where(T < 20, -10 + 0.5 * T, 0.03 * np.sin(2 * np.pi * T))
    assert overshoot(T, wobble) == (0.0, 0.0)  # its first excursion stays within 5 cm
    assert overshoot(T, np.minimum(-10 + 0.5 * T, -0.1)) == (0.0, 0.0)  # never crosses
    size, duration = overshoot(T, np.where(T < 50, -5 + 0.1 * T, 0.5))  # crosses and never returns
    assert size == 0.5 and np.isclose(duration, T[-1] - 50.0)


def saturation_episodes(t, demand, limit, merge_s=SATURATION_MERGE_S):
    """The oracle of the compiled count: ``[(start, end), ...]`` (s) of the episodes in which
    ``|demand| > limit``, those apart by less than ``merge_s`` joined."""
    beyond = np.nonzero(np.abs(demand) > limit)[0]
    if len(beyond) == 0:
        return []
    breaks = np.nonzero(np.diff(beyond) - 1 >= int(round(merge_s / (t[1] - t[0]))))[0]
    starts, ends = np.concatenate(([beyond[0]], beyond[breaks + 1])), np.concatenate((beyond[breaks], [beyond[-1]]))
    return [(float(t[a]), float(t[b])) for a, b in zip(starts, ends)]


def test_saturation_is_the_command_beyond_its_limit_in_episodes():
    """A 30 N limit and a command beyond it from t = 10 to 13 s, from 40 to 40.2 s and 40.5 to
    40.7 s (a 0.3 s dip under the limit, shorter than the 0.5 s lag: one episode), and from 60 to
    61.3 s: 4.7 s in three episodes, counted alike by the compiled pass."""
    demand = np.zeros((len(T), 6))
    fy = demand[:, 1]
    fy[(T >= 10) & (T < 13)] = 31.0
    fy[(T >= 40) & (T < 40.2)] = -35.0
    fy[(T >= 40.5) & (T < 40.7)] = 33.0
    fy[(T >= 60) & (T < 61.3)] = 40.0
    fy[(T >= 70) & (T < 80)] = 30.0  # at the limit, not beyond it
    episodes = saturation_episodes(T, fy, 30.0)
    assert [(round(a, 2), round(b, 2)) for a, b in episodes] == [(10.0, 12.99), (40.0, 40.69), (60.0, 61.29)]
    limits = np.array([150.0, 30.0, 35.0, 10.0, 90.0, 90.0])
    zeros, position = np.zeros((len(T), 3)), (T * 0, T * 0, T * 0)
    out = metric_elements(position, position, zeros, zeros, demand, demand, demand, limits, len(T) - 10, 50)
    saturated, counted = out[6], out[7]
    assert counted[1] == 3 and np.isclose(saturated[1] * 0.01, 4.7)
    assert counted.sum() == 3 and saturated.sum() == saturated[1]


def test_the_airspeed_extremes_are_read_on_its_moving_mean():
    """A 4 m/s airspeed with a 0.5 s gust spike of 3 m/s: the raw maximum reads 7 m/s, the 2 s
    moving mean about 4.75 m/s (a quarter of the spike), as a figure of the run shows it."""
    v = np.full(len(T), 4.0)
    v[(T >= 50) & (T < 50.5)] = 7.0
    mean = moving_mean(T, v, 2.0)
    assert np.isclose(mean.max(), 4.75, atol=1e-9) and np.isclose(mean[0], 4.0) and np.isclose(mean[-1], 4.0)
    ramp = moving_mean(T, T.copy(), 2.0)
    assert np.allclose(ramp[200:-200], T[200:-200] - 0.005)  # centred (an even window, half a sample early)


def test_swings_count_an_oscillation_beyond_its_band_not_a_wobble_inside_it():
    t = np.arange(0.0, 20.0, 0.01)
    assert swings(0.2 * np.sin(2 * np.pi * 0.25 * t), 0.05) == 9  # 5 periods: 10 crossings, the first from 0
    assert swings(0.04 * np.sin(2 * np.pi * 2 * t), 0.05) == 0  # 40 zero crossings, no swing
    assert swings(np.zeros(5), 0.05) == 0


def test_the_turns_are_where_the_reference_accelerates_sideways():
    """A path at 5 m/s: 100 s straight, a half turn of 100 m radius (62.8 s), 100 s straight."""
    dt, speed, radius = 0.1, 5.0, 100.0
    t = np.arange(0.0, 262.8, dt)
    heading = np.clip((t - 100.0) * speed / radius, 0.0, np.pi)
    v = np.column_stack([speed * np.cos(heading), speed * np.sin(heading), 0 * t])
    ds = xr.Dataset({"v_ref": (("time", "ned"), v)}, coords={"time": t})
    turning = turns(ds)
    assert np.isclose(turning.sum() * dt, np.pi * radius / speed, atol=0.3)
    assert not turning[t < 99.5].any() and not turning[t > 163.5].any()
    demand = np.zeros((len(t), 6))
    demand[:, 1] = np.where((t > 120) & (t < 130), 31.0, 0.0) + np.where(t < 50, 40.0, 0.0)
    ds["force_demand"] = (("time", "axis"), demand)
    ds = ds.assign_coords(axis=["Fx", "Fy", "Fz", "Mx", "My", "Mz"])
    ds.attrs["wrench_limits"] = [150.0, 30.0, 35.0, 10.0, 90.0, 90.0]
    assert np.isclose(saturated_time(ds, "Fy", turning), 9.9, atol=0.11)  # the saturation before the turn is out


def test_activity_measures_change_not_size():
    assert activity(np.full(100, 30.0)) == 0.0
    assert np.isclose(activity(np.sin(np.linspace(0, 2 * np.pi, 1001))), 4.0, atol=1e-5)
