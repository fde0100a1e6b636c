"""The optional sensors and the navigation block: a barometer with its own noise, bias walk, rate
and stream, and the altitude filter that fuses it with the GPS."""

import math

import numpy as np
import pytest

import airshipsim
from airshipsim.estimators.altitude import AltitudeWork, altitude_update
from airshipsim.io.errors import InputError
from airshipsim.sensors.barometer import Barometer, make_barometer
from airshipsim.sensors.sampling import named_stream
from airshipsim.sim.scenario import load_scenario

BAROMETER = {"sensors.barometer.rate": 20.0}  # a table with its defaults


def test_the_barometers_errors_are_its_noise_and_its_bias_walk():
    """Increments of ``b + nu`` over a lag of L samples have variance ``sigma_w^2 L T + 2 nu^2``:
    the noise alone at one sample, the walk showing at 100 s."""
    table = Barometer(rate=20.0, noise=0.15, bias_walk=0.02, initial_bias=1.0)
    baro = make_barometer(table, 0.01, 4_000_000, seed=5)
    assert baro.every == 5 and baro.error.shape == (800_001,)
    for lag in (1, 2000):
        expected = 0.02**2 * lag * 0.05 + 2 * 0.15**2
        measured = np.var(baro.error[lag:] - baro.error[:-lag])
        assert measured == pytest.approx(expected, rel=0.06), lag
    starts = [make_barometer(table, 0.01, 10, seed).error[0] for seed in range(400)]
    assert np.std(starts) == pytest.approx(math.hypot(1.0, 0.15), rel=0.1)


def test_named_streams_are_apart_from_the_runs_own_and_from_each_other():
    own = np.random.default_rng(3).spawn(2)
    draws = [g.standard_normal(4) for g in (*own, named_stream(3, "barometer"), named_stream(3, "magnetometer"))]
    assert len({tuple(d) for d in draws}) == 4
    np.testing.assert_array_equal(named_stream(3, "barometer").standard_normal(4), draws[2])


@pytest.fixture(scope="module")
def flights():
    options = dict(config="actual", simulation__duration=30.0, seed=4)
    without = airshipsim.simulate("positioning-actual", **options)
    with_baro = airshipsim.simulate("positioning-actual", **options, sensors__barometer__rate=20.0)
    return without, with_baro


def test_a_barometer_leaves_every_other_draw_and_the_flight_unchanged(flights):
    """Flown but unused (dead reckoning), the barometer changes nothing else: it draws from its
    own stream."""
    without, with_baro = flights
    assert "baro_altitude" not in without and "baro_altitude" in with_baro
    for name in without.data_vars:
        np.testing.assert_array_equal(without[name].values, with_baro[name].values, err_msg=name)


def test_the_barometer_reads_the_altitude_with_its_errors_at_its_rate(flights):
    _, ds = flights
    reading = ds.baro_altitude.values
    sampled = np.isfinite(reading)
    assert np.flatnonzero(sampled).tolist() == list(range(0, ds.sizes["time"], 5))
    error = make_barometer(Barometer(), 0.01, 3000, seed=4).error
    np.testing.assert_allclose(reading[sampled] - (-ds.D.values[sampled]), error, atol=2e-6)  # float32 file


def test_the_altitude_filters_update_is_the_kalman_filters():
    rng = np.random.default_rng(1)
    for h in ((1.0, 0.0), (-1.0, 1.0)):
        A = rng.normal(size=(2, 2))
        P, x, z, R = A @ A.T + np.eye(2), rng.normal(size=2), rng.normal(), 0.3
        H = np.array(h)
        gain = P @ H / (H @ P @ H + R)
        expected_x, expected_P = x + gain * (z - H @ x), (np.eye(2) - np.outer(gain, H)) @ P
        work = AltitudeWork(x.copy(), P.copy(), np.ones(1))
        altitude_update(work, z, h[0], h[1], R)
        np.testing.assert_allclose(work.x, expected_x, rtol=1e-12)
        np.testing.assert_allclose(work.P, expected_P, rtol=1e-12, atol=1e-15)


def _down_error(ds) -> float:
    return float(np.sqrt(np.mean((ds.eta_hat.sel(eta="D").values - ds.D.values) ** 2)))


def test_the_gps_barometer_navigation_cuts_the_altitude_error_to_a_fraction_over_seeds():
    """The barometer's samples (0.15 m at 20 Hz) between the GPS fixes (0.3 m at 4 Hz, dead
    reckoned between them) carry the filter: the law's Down error is a fraction, seed by seed (0.30 to
    0.07 m over seeds 1 to 20, docs/control.md)."""
    ratios = []
    for seed in range(1, 7):
        options = dict(config="actual", simulation__duration=60.0, seed=seed, sensors__barometer__rate=20.0)
        reckoned = airshipsim.simulate("positioning-actual", **options)
        fused = airshipsim.simulate("positioning-actual", **options, estimator__navigation="gps-barometer")
        ratios.append(_down_error(fused) / _down_error(reckoned))
    assert max(ratios) < 0.4 and np.mean(ratios) < 0.3, ratios


def test_the_gps_barometer_navigation_needs_a_barometer():
    with pytest.raises(InputError, match="estimator.navigation = 'gps-barometer' needs a barometer"):
        load_scenario("positioning-actual", {"estimator.navigation": "gps-barometer"})
