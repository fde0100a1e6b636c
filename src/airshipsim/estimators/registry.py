"""Navigation estimators added from outside the package: a table, the parameters and state made
before the flight, and an update compiled with Numba, called back from inside the compiled loop at
every step of a measured flight.

Contract of an estimator added as ``register_navigation(NAME, NavigationEstimator(...))``, flown
by a scenario's ``estimator.navigation = "NAME"`` (its ``[estimator.NAME]`` table optional, its
defaults otherwise):

* ``make(table, context) -> params``: its parameters and state, a named tuple of numbers and
  arrays (``airshipsim.callbacks.pack_params``; what it writes into its arrays persists from one
  step to the next), from its table and the ``NavigationContext`` (the step, the GPS period, the
  scenario's ``[sensors]`` table, the columns of each added sensor in the readings);
* ``update(m, params, eta_hat, x_hat)``: a Numba function that, given the ``NavigationInput`` of
  the step, writes the position and attitude the law sees into ``eta_hat`` (N, E, D, q0..q3) and
  may write the body rates into ``x_hat[3:6]`` (the wind estimator writes ``x_hat[0:3]`` after
  it).  Both arrive holding the dead reckoning's estimate of the step
  (``sim/blocks/navigation.py``), which it refines or replaces.

``update`` is compiled into a C callback once per process (not cached on disk: the cache's index
would name the user's module); an ``update`` that raises leaves ``eta_hat`` NaN, which stops the
flight as diverged at that step.
"""

from functools import cache
from typing import Callable, NamedTuple

import numba
import numpy as np
from numba import types

from airshipsim.callbacks import pack_params, signal, unpack_params

DOUBLES = types.CPointer(types.float64)
SIGNATURE = types.void(types.float64, types.int64, *[DOUBLES] * 8, types.voidptr)
# update(t, fix, gps, attitude, rates, air, baro, readings, eta_hat, x_hat, params)
BUILT_IN = ("dead-reckoning", "gps-barometer")  # the package's own (sim/blocks/navigation.py)


class NavigationEstimator(NamedTuple):
    """A navigation estimator added from outside the package (the module's contract)."""

    table: type  # its [estimator.NAME] table, an io.tables.Strict (every key with a default)
    make: Callable  # make(table, context: NavigationContext) -> params
    update: Callable  # a Numba function update(m: NavigationInput, params, eta_hat, x_hat)
    description: str  # one line for the docs


class NavigationContext(NamedTuple):
    """What ``NavigationEstimator.make`` is given besides its table."""

    dt: float  # the loop's step, s
    n: int  # the flight's steps
    seed: int  # the run's seed
    gps_every: int  # steps between GPS fixes
    sensors: object  # the scenario's [sensors] table (the noise figures a filter is tuned by)
    readings: dict  # name: the slice of each added sensor's values in NavigationInput.readings


class NavigationInput(NamedTuple):
    """What an added estimator is given at each step (the sensors block's ``SensorWork``)."""

    t: float  # the time, s
    fix: bool  # a new GPS fix at this step
    gps: np.ndarray  # (6,) the last fix: NED position (m) and ground velocity (m/s)
    attitude: np.ndarray  # (4,) the measured attitude quaternion
    rates: np.ndarray  # (3,) the gyros' body rates, rad/s
    air: np.ndarray  # (3,) the measured body air velocity, m/s
    baro: np.ndarray  # (1,) the barometer's altitude (m; NaN: none, or no sample at this step)
    readings: np.ndarray  # the added sensors' values (sensors/registry.py), in the order of their names


NAVIGATORS: dict[str, NavigationEstimator] = {}


def register_navigation(name: str, estimator: NavigationEstimator):
    """Add ``estimator`` under ``name``: a scenario's ``estimator.navigation = "NAME"`` flies it."""
    if name in NAVIGATORS or name in BUILT_IN:
        raise ValueError(f"a navigation estimator named {name!r} is already registered")
    if not name.isidentifier():
        raise ValueError(f"navigation estimator {name!r}: a name is an identifier (it names a table)")
    NAVIGATORS[name] = estimator


def navigation_kinds() -> tuple[str, ...]:
    """The choices of ``estimator.navigation``: the package's and the registered ones."""
    return (*BUILT_IN, *NAVIGATORS)


def added_navigation(name: str, table, context: NavigationContext) -> tuple[int, int, tuple]:
    """The addresses of the callback and of the parameters of the estimator ``name`` made from
    ``table`` (None: its defaults), and what must be kept while the loop reads them."""
    estimator = NAVIGATORS[name]
    params = estimator.make(table if table is not None else estimator.table(), context)
    try:
        words = pack_params(params)
    except TypeError as exc:
        raise TypeError(f"navigation estimator {name!r}: its make's parameters cannot pass to its update: "
                        f"{exc}") from None
    width = max((columns.stop for columns in context.readings.values()), default=0)
    return navigation_callback(estimator.update, numba.typeof(params), width), words.ctypes.data, (params, words)


def navigation_callback(update, kind, width: int) -> int:
    """The address of the C callback (``SIGNATURE``) that calls ``update`` with the parameters of
    Numba type ``kind`` and ``width`` readings."""
    return _compile_callback(update, kind, width).address


@cache  # once per function, parameters' type, width and process
def _compile_callback(update, kind, width):
    @numba.cfunc(SIGNATURE)
    def callback(t, fix, gps, attitude, rates, air, baro, readings, eta_hat, x_hat, params):
        estimate = signal(eta_hat, 7)
        try:
            m = NavigationInput(t, fix != 0, signal(gps, 6), signal(attitude, 4), signal(rates, 3), signal(air, 3),
                                signal(baro, 1), signal(readings, width))
            update(m, unpack_params(params, kind), estimate, signal(x_hat, 6))
        except Exception:  # noqa: BLE001 - the NaN stops the flight at this step
            estimate[:] = np.nan

    return callback

