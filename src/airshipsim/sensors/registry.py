"""Sensors added from outside the package: a measurement model is a table, the parameters it
draws before the flight from a stream of its own, and a reading compiled with Numba, called back
from inside the compiled loop at every step of a measured flight.

Contract of a sensor added as ``register_sensor(NAME, SensorModel(...))``:

* ``table``: its ``[sensors.NAME]`` table (an ``airshipsim.io.tables.Strict``); a scenario that
  holds the table flies the sensor when its sensing is ``measured``;
* ``make(table, context) -> params``: its parameters, a named tuple of numbers and arrays
  (``airshipsim.callbacks.pack_params``), its errors drawn from ``context.stream``, its own stream
  of the run's seed (``sampling.named_stream``), so that adding it leaves every other draw unchanged;
* ``read(t, k, X, params, out)``: a Numba function that writes the ``width`` values of its reading
  at step ``k`` (time ``t``, s) of the true state ``X`` (``model/state.py``) into ``out`` (NaN
  between its samples);
* ``components``, ``units``, ``meaning``: the record's columns and the result variable ``NAME``
  (a dimension ``NAME_component`` when it has more than one).

The readings of every added sensor sit one after another, in the order of their names, in the
``readings`` the navigation estimator is given (``airshipsim.estimators.registry``) and the
record keeps.  ``read`` is compiled into a C callback once per process (not cached on disk: the
cache's index would name the user's module); a ``read`` that raises leaves NaN.
"""

from functools import cache
from typing import Callable, NamedTuple

import numba
import numpy as np
from numba import types

from airshipsim.callbacks import pack_params, signal, unpack_params
from airshipsim.model.state import N_STATE
from airshipsim.sensors.sampling import named_stream

SIGNATURE = types.void(types.float64, types.int64, types.CPointer(types.float64), types.CPointer(types.float64),
                       types.voidptr)  # read(t, k, X, out, params)
ADDRESS, PARAMS, START, WIDTH = range(4)  # the columns of AddedSensors.table
BUILT_IN = ("barometer",)  # the optional sensors of the package, with tables of their own in [sensors]


class SensorModel(NamedTuple):
    """A measurement model added from outside the package (the module's contract)."""

    table: type  # its [sensors.NAME] table, an io.tables.Strict
    make: Callable  # make(table, context: SensorContext) -> params
    read: Callable  # a Numba function read(t, k, X, params, out)
    components: tuple[str, ...]  # the name of each value of a reading
    units: str | tuple[str, ...]  # UDUNITS-2: one for all, or one per component
    meaning: str  # the result variable's long_name


class SensorContext(NamedTuple):
    """What ``SensorModel.make`` is given besides its table."""

    dt: float  # the loop's step, s
    n: int  # the flight's steps (the state is sampled at n + 1 step boundaries)
    seed: int  # the run's seed
    stream: np.random.Generator  # the sensor's own stream of the seed


class AddedSensors(NamedTuple):
    """The added sensors of one run, as the loop reads them."""

    table: np.ndarray  # (sensors, 4) int64: the callback's address, its parameters' address, first column, width
    width: int  # the readings' columns, all sensors
    held: tuple  # the parameters and their words, which the loop reads at their addresses: keep while it flies


SENSORS: dict[str, SensorModel] = {}
NO_SENSORS = AddedSensors(np.zeros((0, 4), dtype=np.int64), 0, ())


def register_sensor(name: str, model: SensorModel):
    """Add ``model`` under ``name``: a scenario's ``[sensors.NAME]`` table flies it."""
    if name in SENSORS or name in BUILT_IN:
        raise ValueError(f"a sensor named {name!r} is already registered")
    if not name.isidentifier():
        raise ValueError(f"sensor {name!r}: a name is an identifier (it names a table and a result variable)")
    if not model.components or (not isinstance(model.units, str) and len(model.units) != len(model.components)):
        raise ValueError(f"sensor {name!r}: one or more components, and one unit or one per component")
    SENSORS[name] = model


def added_sensors(tables: dict, dt: float, n: int, seed: int) -> AddedSensors:
    """The sensors of ``tables`` (name: its validated table, in the order of the names) for ``n``
    steps of ``dt`` seconds, each drawing from its own stream of ``seed``."""
    if not tables:
        return NO_SENSORS
    rows, held = [], []
    for (name, table), columns in zip(tables.items(), reading_columns(tables).values()):
        model = SENSORS[name]
        params = model.make(table, SensorContext(dt, n, seed, named_stream(seed, name)))
        try:
            words = pack_params(params)
        except TypeError as exc:
            raise TypeError(f"sensor {name!r}: its make's parameters cannot pass to its read: {exc}") from None
        width = columns.stop - columns.start
        rows.append((sensor_callback(model.read, numba.typeof(params), width), words.ctypes.data, columns.start, width))
        held.extend((params, words))
    return AddedSensors(np.array(rows, dtype=np.int64), readings_width(tables), tuple(held))


def reading_columns(names) -> dict[str, slice]:
    """The columns of each sensor of ``names`` (in their order) in the readings."""
    columns, start = {}, 0
    for name in names:
        width = len(SENSORS[name].components)
        columns[name] = slice(start, start + width)
        start += width
    return columns


def readings_width(names) -> int:
    """The columns of the readings of the sensors ``names``."""
    return sum(len(SENSORS[name].components) for name in names)


def sensor_callback(read, kind, width: int) -> int:
    """The address of the C callback (``SIGNATURE``) that calls ``read`` with the parameters of
    Numba type ``kind`` and the ``width`` values of the reading."""
    return _compile_callback(read, kind, width).address


@cache  # once per function, parameters' type, width and process
def _compile_callback(read, kind, width):
    @numba.cfunc(SIGNATURE)
    def callback(t, k, X, out, params):
        reading = signal(out, width)
        reading[:] = np.nan
        try:
            read(t, k, signal(X, N_STATE), unpack_params(params, kind), reading)
        except Exception:  # noqa: BLE001 - the NaN is the reading of a sensor that failed
            return

    return callback
