"""The Kalman wind filter's consistency: its normalised innovations are chi-square and white when
its noise levels are the sensors' and the turbulence's own (docs/control.md)."""

import numpy as np
import pytest

import airshipsim
from airshipsim.analysis.consistency import innovation_consistency, normalised_innovations
from airshipsim.wind.dryden import DrydenTurbulence
from airshipsim.wind.estimator import WindFilter, make_filter_work, wind_predict, wind_update

DT, EVERY, SPEED = 0.01, 25, 2.0  # a 100 Hz loop, 4 Hz GPS fixes, hover in a 2 m/s wind
SIGMA_GPS, SIGMA_AIR = 0.1, 0.1


def _filter_on_gusts(seed, gust_rates, seconds=240.0):
    """The filter alone on Dryden gusts met at 2 m/s, measured as an air-data probe and a GPS
    would (``w = v_g - S^T v_a`` with their noise); its normalised North innovations."""
    rng = np.random.default_rng(seed)
    gusts = DrydenTurbulence.at_altitude(50.0, sigma=1.0, convection_speed=SPEED)
    n = int(seconds / DT)
    wind = gusts.sample(n, DT, rng, mean_from_deg=90.0)
    filt = WindFilter(gust_rates, np.full(1, SPEED), 0.0, 0.0, SIGMA_GPS**2 + SIGMA_AIR**2, 0.25, 1)
    w, P_cov, S, innovation, work = np.zeros(3), gusts.covariance(90.0), np.eye(3), np.empty(2), make_filter_work()
    z = []
    for k in range(n):
        wind_predict(P_cov, filt, k, DT)
        if k % EVERY == 0:
            v_ground = rng.normal(0.0, SIGMA_GPS, 3)  # at rest over the ground
            air = -wind[k] + rng.normal(0.0, SIGMA_AIR, 3)
            wind_update(w, P_cov, filt, S, v_ground, air, innovation, work)
            if k * DT > 5.0:
                z.append(innovation[0] / np.sqrt(innovation[1]))
    return np.array(z)


def test_the_gusts_increments_are_the_random_walk_the_filter_assumes():
    """Over a fix's 0.25 s, the Dryden gusts met at 2 m/s change by ``Q V dt`` per axis
    (``DrydenTurbulence.random_walk_rates``: 2 sigma^2 V / L for u_g, 3 sigma^2 V / L for v_g, w_g)."""
    gusts = DrydenTurbulence.at_altitude(50.0, sigma=1.0, convection_speed=SPEED)
    rates = gusts.random_walk_rates(0.0)  # u_g along North, v_g East
    for axis in range(3):
        increments = []
        for seed in range(6):
            wind = gusts.sample(60000, DT, np.random.default_rng(seed))[:, axis]
            increments.append(wind[EVERY:] - wind[:-EVERY])
        measured = np.var(np.concatenate(increments))
        assert measured == pytest.approx(rates[axis, axis] * SPEED * EVERY * DT, rel=0.05)
    assert rates[1, 1] / rates[0, 0] == pytest.approx(1.5)  # second order against first, same sigma and L


def test_the_filter_on_gusts_is_consistent_and_white():
    gusts = DrydenTurbulence.at_altitude(50.0, sigma=1.0, convection_speed=SPEED)
    runs = [_filter_on_gusts(seed, gusts.random_walk_rates(90.0)) for seed in range(24)]
    check = innovation_consistency(runs)
    low, high = check["nis_interval"]
    assert low < check["mean_nis"] < high
    assert all(abs(r) < check["white_bound"] for r in check["autocorrelation"].values())


def test_the_consistency_check_fails_on_the_former_noise_levels():
    """The oracle can fail: Q = 0.5 (m/s)^2/s on every axis, as the filter had, overstates the
    uncertainty (a mean NIS near 0.4) and follows each noise sample (a negative first lag)."""
    runs = [_filter_on_gusts(seed, np.eye(3) * 0.5 / SPEED, seconds=120.0) for seed in range(4)]
    check = innovation_consistency(runs)
    assert check["mean_nis"] < check["nis_interval"][0] and check["mean_nis"] < 0.7
    assert check["autocorrelation"][1] < -check["white_bound"]


def test_the_filter_updates_at_each_gps_fix_and_records_nothing_between():
    result = airshipsim.simulate("positioning-actual", controller="bs", simulation__duration=10.0)
    updated = np.flatnonzero(np.isfinite(result.innovation.values))
    assert np.all(np.diff(updated) == EVERY)  # every 0.25 s: the GPS's 4 Hz
    assert len(normalised_innovations(result)) == np.count_nonzero(result.time.values[updated] > 5.0)


@pytest.mark.slow
@pytest.mark.parametrize("scenario, seeds", [("positioning-actual", 20), ("mission-3d", 4)])
def test_the_closed_loop_filter_is_consistent_over_many_seeds(scenario, seeds):
    """In the closed loop (the law's own motion, the planned airspeed's convection, the sensors'
    noise), pooled over seeds: mean NIS in its 99 % chi-square interval, the first three lags
    inside the 99 % whiteness bound."""
    runs = [normalised_innovations(airshipsim.simulate(scenario, controller="bsmc", seed=seed))
            for seed in range(1, seeds + 1)]
    check = innovation_consistency(runs)
    low, high = check["nis_interval"]
    assert low < check["mean_nis"] < high, check
    assert all(abs(r) < check["white_bound"] for r in check["autocorrelation"].values()), check
