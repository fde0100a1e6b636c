"""When a sensor samples, and the random stream it draws its noise from."""

import zlib

import numpy as np


def every(rate_hz: float, dt: float) -> int:
    """Steps of ``dt`` seconds between samples at ``rate_hz`` (at least 1)."""
    return max(1, int(round(1.0 / (rate_hz * dt))))


def named_stream(seed: int, name: str) -> np.random.Generator:
    """The random stream of the sensor ``name`` in the run of ``seed``: a child of the seed's
    ``SeedSequence`` keyed by the name (its CRC-32), so that a sensor added to a scenario leaves
    every other draw of the run unchanged, whatever the order the sensors are listed in (the run's
    own streams are the children 0 and 1, ``sim/build.py::draw``)."""
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(zlib.crc32(name.encode()),))))
