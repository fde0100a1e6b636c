"""The ranges of the flight conditions the model is built for, each with its reason: every
input that sets one (a scenario's key, a command's option, ``trim``'s arguments) is checked
against them before anything is computed from it."""

import math

MAX_AIRSPEED = 30.0  # m/s: twice the fastest trim the aerodynamics are checked at (docs/model.md)
MAX_WIND = 20.0  # m/s: the aerodynamic model is built for airspeeds of an 11 m airship (docs/model.md)
MAX_ALTITUDE = 11000.0  # m: the ISA troposphere, the atmosphere model's reach (model/atmosphere.py)
MAX_DISTANCE = 1.0e5  # m: a flat earth's NED frame; 100 km from its origin the earth's curve is 0.8 km
MAX_ANGLE_DEG = 360.0  # deg: an angle beyond a turn is a typing error, not a direction
MAX_DURATION = 1.0e6  # s: 11.6 days, beyond any airship mission (a run's arrays are checked next)
MIN_RATE = 0.01  # Hz: a sensor that samples less than once in 100 s is none
MAX_RATE = 1000.0  # Hz: above this a sensor samples faster than any step of the loop (simulation.dt >= 1e-4 s)
MIN_DT = 1.0e-4  # s: the finest step; the 0.5 s lag and the sensors' rates need nothing finer
MAX_SEED = 2**63 - 1  # the largest seed every writer (NetCDF's int64 attribute) and NumPy take
MAX_GAIN = 1.0e4  # a controller's gain: 20 000 times the paper's largest (the tuning's search spaces end at 5), a
# typing error beyond
MAX_RUNS = 100_000  # a sweep's runs: hours of flights on a workstation, seconds to validate and about 1 kB each
# to list; a larger sweep is a typo more often than not (``--max-runs``, ``sweep(max_runs=...)`` raise it)


def check_airspeed(what: str, value: float, low: float = 0.0, high: float = MAX_AIRSPEED) -> float:
    """``value`` (m/s) if finite and within ``[low, high]``, else a ``ValueError`` naming ``what``."""
    if not (math.isfinite(value) and low <= value <= high):
        raise ValueError(f"{what} = {value:g} m/s: expected {low:g} to {high:g} m/s, the airspeeds the model is "
                         "built for (model/ranges.py)")
    return value
