"""A barometric altimeter: the altitude ``-D`` with white noise and a bias that walks.

    h_k = -D(t_k) + b_k + nu_k,    b_{k+1} = b_k + sigma_w sqrt(T) xi_k,    b_0 ~ N(0, sigma_0^2)

at ``rate`` samples per second (period ``T``), ``nu_k ~ N(0, noise^2)``, ``xi_k ~ N(0, 1)``.  The
bias stands for what a static-pressure altimeter cannot tell from a change of altitude: the
ambient pressure's drift (weather), the sensor's thermal drift and the offset left by the
pre-flight zeroing.  Every number is the scenario's ``[sensors.barometer]`` table; the errors of
the whole flight are drawn before it from the barometer's own stream
(``airshipsim.sensors.sampling.named_stream``).
"""

import math
from typing import NamedTuple

import numpy as np

from airshipsim.io.tables import Strict, key
from airshipsim.jit import block
from airshipsim.model.ranges import MAX_RATE, MIN_RATE
from airshipsim.model.state import DOWN
from airshipsim.sensors.sampling import every, named_stream

STREAM = "barometer"


class Barometer(Strict):
    """``[sensors.barometer]``: a barometric altimeter (absent: none)."""

    rate: float = key(20.0, "Hz", "samples per second (from one in 100 s to 1000 a second)", ge=MIN_RATE, le=MAX_RATE)
    noise: float = key(0.15, "m", "white noise of one sample, standard deviation (an assumption: an MS5611-class "
                       "sensor resolves 0.012 mbar, 0.1 m, at its finest oversampling; the static port adds some)",
                       ge=0, le=100)
    bias_walk: float = key(0.02, "m/s^0.5", "random walk of the bias (an assumption: 0.2 m of weather and thermal "
                           "drift in 100 s)", ge=0, le=10)
    initial_bias: float = key(1.0, "m", "standard deviation of the bias at the start (an assumption: what a "
                              "pre-flight zeroing against the GPS leaves)", ge=0, le=1000)


class BarometerParams(NamedTuple):
    every: int  # steps between samples (0: no barometer)
    error: np.ndarray  # (samples,) bias plus noise of each sample, m
    noise_variance: float  # nu's, m^2
    bias_walk_variance: float  # sigma_w^2, m^2/s
    initial_bias_variance: float  # sigma_0^2, m^2


NO_BAROMETER = BarometerParams(0, np.zeros(1), 0.0, 0.0, 0.0)


def make_barometer(table: Barometer | None, dt: float, n: int, seed: int) -> BarometerParams:
    """The barometer of ``table`` (None: none) over ``n`` steps of ``dt`` seconds, its errors drawn
    from its own stream of ``seed``: the initial bias, the bias's steps, then the noise."""
    if table is None:
        return NO_BAROMETER
    period = every(table.rate, dt)
    samples = n // period + 1
    rng = named_stream(seed, STREAM)
    bias = np.empty(samples)
    bias[0] = table.initial_bias * rng.standard_normal()
    steps = table.bias_walk * math.sqrt(period * dt) * rng.standard_normal(samples - 1)
    bias[1:] = bias[0] + np.cumsum(steps)
    error = bias + table.noise * rng.standard_normal(samples)
    return BarometerParams(period, error, table.noise**2, table.bias_walk**2, table.initial_bias**2)


@block
def barometer_altitude(Bp, X, k):
    """The barometer's altitude reading (m) at step ``k`` (a sample: ``k % Bp.every == 0``) of
    the state ``X``."""
    return -X[DOWN] + Bp.error[k // Bp.every]
