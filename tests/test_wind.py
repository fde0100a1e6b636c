"""Mean wind, wind shift and Dryden turbulence (MIL-F-8785C)."""

import math

import numpy as np
import pytest

from airshipsim.wind import (
    DrydenTurbulence,
    MeanWind,
    WindShift,
    mil_8785c_intensities,
    mil_8785c_scale_lengths,
    wind_vector,
)


def test_wind_from_the_north_blows_south():
    np.testing.assert_allclose(wind_vector(2.0, 0.0), [-2.0, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(wind_vector(2.0, 90.0), [0.0, -2.0, 0.0], atol=1e-15)


def test_wind_shift_ramps_speed_and_turns_the_short_way():
    wind = MeanWind(2.0, 350.0, WindShift(time=10.0, speed=4.0, from_deg=10.0, duration=4.0))
    before, middle, after = wind.sample(np.array([5.0, 12.0, 20.0]))
    np.testing.assert_allclose(before, wind_vector(2.0, 350.0))
    np.testing.assert_allclose(middle, wind_vector(3.0, 0.0), atol=1e-12)
    np.testing.assert_allclose(after, wind_vector(4.0, 10.0), atol=1e-12)
    step = MeanWind(1.0, 0.0, WindShift(time=1.0, speed=3.0, from_deg=90.0))
    np.testing.assert_allclose(step.sample(np.array([0.99, 1.0])), [wind_vector(1, 0), wind_vector(3, 90)], atol=1e-12)


def test_scale_lengths_and_intensities_match_the_table():
    L_u, L_v, L_w = mil_8785c_scale_lengths(100.0)
    assert (round(L_u), round(L_v), round(L_w)) == (263, 263, 100)
    assert round(mil_8785c_scale_lengths(50.0)[0]) == 202
    s_u, _, s_w = mil_8785c_intensities(100.0, 15.4)
    assert (round(s_u, 2), round(s_w, 2)) == (2.13, 1.54)


def _autocorrelation(x, lag):
    x = x - x.mean()
    return float(np.mean(x[:-lag] * x[lag:]) / np.mean(x * x))


def test_dryden_variance_and_correlation_within_statistical_bounds():
    """Seeded long run: variance sigma^2 and the Dryden autocorrelations
    R_u(tau) = exp(-V tau / L), R_v(tau) = (1 - V tau / 2L) exp(-V tau / L)."""
    V, dt, n = 20.0, 0.05, 400_000
    turbulence = DrydenTurbulence((1.0, 0.7, 0.5), (200.0, 200.0, 50.0), V)
    gusts = turbulence.sample(n, dt, np.random.default_rng(7), mean_from_deg=180.0)  # frame = NED
    u, v, w = gusts[:, 0], gusts[:, 1], gusts[:, 2]
    T = n * dt
    for series, sigma, L in ((u, 1.0, 200.0), (v, 0.7, 200.0), (w, 0.5, 50.0)):
        bound = 4 * math.sqrt(2 * L / V / T)  # four standard errors of the sample variance
        assert series.var() == pytest.approx(sigma**2, rel=bound)
    lag = int(round(200.0 / V / dt))
    assert _autocorrelation(u, lag) == pytest.approx(math.exp(-1.0), abs=0.05)
    assert _autocorrelation(v, lag) == pytest.approx(0.5 * math.exp(-1.0), abs=0.05)


def test_paper_intensity_is_horizontal_with_the_mil_vertical_ratio():
    turbulence = DrydenTurbulence.at_altitude(50.0, sigma=1.0)
    assert turbulence.sigma[:2] == (1.0, 1.0)
    assert turbulence.sigma[2] == pytest.approx(0.63, abs=0.005)


def _correlation_time(x, dt):
    """Lag (s) at which the autocorrelation of ``x`` first falls below 1/e."""
    x = x - x.mean()
    spectrum = np.fft.rfft(x, 2 * len(x))
    r = np.fft.irfft(spectrum * np.conj(spectrum))[: len(x)]
    return dt * int(np.argmax(r / r[0] < math.exp(-1.0)))


def test_gust_corner_frequency_scales_with_the_airspeed():
    """MIL-F-8785C convects the frozen field at the airspeed: the along-wind gust's correlation
    time is L_u / V, so at 7 m/s it is 3.5 times shorter than at 2 m/s, at the same variance."""
    turbulence = DrydenTurbulence.at_altitude(50.0, sigma=1.0)
    L_u, dt, n = turbulence.L[0], 0.05, 400_000
    times = {}
    for V in (2.0, 7.0):
        u = turbulence.sample(n, dt, np.random.default_rng(11), mean_from_deg=180.0, airspeed=V)[:, 0]
        times[V] = _correlation_time(u, dt)
        assert times[V] == pytest.approx(L_u / V, rel=0.15)
        assert u.var() == pytest.approx(1.0, rel=4 * math.sqrt(2 * L_u / V / (n * dt)))
    assert times[2.0] / times[7.0] == pytest.approx(3.5, rel=0.15)


def test_gusts_along_a_changing_airspeed_keep_their_variance():
    """Exact variable-step discretisation: an airspeed history from hover to 12 m/s and back
    leaves every component's variance at sigma^2 (stationary in space)."""
    turbulence = DrydenTurbulence((1.0, 0.7, 0.5), (60.0, 60.0, 20.0), 0.0)
    n, dt = 400_000, 0.02
    airspeed = 7.0 + 5.0 * np.sin(np.arange(n) * dt / 30.0)
    gusts = turbulence.sample(n, dt, np.random.default_rng(2), mean_from_deg=180.0, airspeed=airspeed)
    distance = float(np.sum(airspeed) * dt)
    for axis, sigma, L in ((0, 1.0, 60.0), (1, 0.7, 60.0), (2, 0.5, 20.0)):
        bound = 4 * math.sqrt(2 * L / distance)
        assert gusts[:, axis].var() == pytest.approx(sigma**2, rel=bound)


def test_second_order_step_noise_is_the_exact_discrete_covariance():
    """The Cholesky factor of the v and w filters' step noise squares to the closed form of
    ``Q = P - Ad P Ad^T`` (``P = I / 4``, ``Ad = e^-h [[1 + h, h], [-h, 1 - h]]``):
    ``Q00 = P(3, 2h) / 4`` (the regularised incomplete gamma function), ``Q10 = h^2 e^-2h / 2``,
    ``Q11 = (1 - e^-2h (1 - 2h + 2h^2)) / 4``.  ``Q00`` is of order ``h^3`` and is formed by a
    difference of order-1 terms: its relative error grows as ``eps / h^2`` (1e-7 at ``h = 1e-3``)."""
    from scipy.special import gammainc

    from airshipsim.wind.dryden import _second_order_steps

    h = np.array([1e-3, 1e-2, 0.1, 1.0, 5.0])
    Ad, Lq = np.empty((5, 2, 2)), np.empty((5, 2, 2))
    _second_order_steps(h, Ad, Lq)
    Q = Lq @ Lq.transpose(0, 2, 1)
    e = np.exp(-2 * h)
    q00, q10 = 0.25 * gammainc(3, 2 * h), 0.5 * h**2 * e
    q11 = 0.25 * (-np.expm1(-2 * h) + e * (2 * h - 2 * h**2))
    cancellation = 1e-13 / np.minimum(h, 1.0) ** 2  # relative, of Q00 and its Cholesky factor's square
    for computed, exact in ((Q[:, 0, 0], q00), (Q[:, 1, 0], q10)):
        assert np.all(np.abs(computed - exact) <= cancellation * exact), computed / exact - 1
    np.testing.assert_allclose(Q[:, 1, 1], q11, rtol=1e-11)


def test_same_seed_gives_identical_gusts_and_a_floor_for_hover():
    turbulence = DrydenTurbulence.at_altitude(50.0, sigma=1.0, convection_speed=0.0)
    np.testing.assert_array_equal(turbulence.speeds(3, airspeed=[0.0, 0.5, 6.0]), [2.0, 2.0, 6.0])
    a = turbulence.sample(1000, 0.01, np.random.default_rng(5))
    b = turbulence.sample(1000, 0.01, np.random.default_rng(5))
    c = turbulence.sample(1000, 0.01, np.random.default_rng(6))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_gusts_are_those_of_the_generators_white_noise_table():
    """The gusts are those of ``rng.standard_normal((n, m))``, after the stationary start, run
    through the exact steps of the forming filters, value for value."""
    dryden = DrydenTurbulence.at_altitude(30.0, sigma=1.0)
    n, dt, airspeed = 3000, 0.01, np.linspace(2.0, 8.0, 3000)
    filters = dryden.forming_filters(n, dt, airspeed)
    gusts = dryden.sample(n, dt, np.random.default_rng(11), mean_from_deg=0.0, filters=filters)
    rng, expected = np.random.default_rng(11), np.empty((n, 3))
    for axis, (Ad, Lq, c) in enumerate(filters):
        m = Ad.shape[1]
        s = rng.standard_normal(1) if m == 1 else 0.5 * rng.standard_normal(2)
        white = rng.standard_normal((n, m))
        for k in range(n):
            expected[k, axis] = c @ s
            s = Lq[k] @ white[k] + Ad[k] @ s
    psi = math.radians(180.0)
    north = math.cos(psi) * expected[:, 0] - math.sin(psi) * expected[:, 1]
    np.testing.assert_allclose(gusts[:, 0], north, rtol=0, atol=1e-12)
    np.testing.assert_allclose(gusts[:, 2], expected[:, 2], rtol=0, atol=1e-12)


def test_preparations_in_one_wind_share_their_forming_filters():
    """A sweep's controllers of one sample share the gusts' forming filters (the same wind and
    reference airspeed); another wind gets its own."""
    from airshipsim.sim.build import prepare
    from airshipsim.sim.scenario import load_scenario

    calm_ish = load_scenario("mission-3d", {"config": "actual", "wind.speed": 1.0})
    bs, bsmc = prepare(calm_ish, "bs"), prepare(calm_ish, "bsmc")
    assert bs.context.wind.filters and bs.context.wind.filters is bsmc.context.wind.filters
    windy = prepare(load_scenario("mission-3d", {"config": "actual", "wind.speed": 3.0}), "bs")
    assert windy.context.wind.filters is not bs.context.wind.filters
    assert not np.array_equal(windy.context.wind.filters[0][0], bs.context.wind.filters[0][0])  # convected at other airspeeds
