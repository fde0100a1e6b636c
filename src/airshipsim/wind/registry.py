"""Wind models added from outside the package, sampled before the flight as the package's own are
(the mean wind, its shift, the Dryden gusts): a table and a function of time.

Contract of a model added as ``register_wind_model(NAME, WindModel(...))``, flown by a scenario
that holds its ``[wind.NAME]`` table:

* ``sample(table, t, stream) -> wind``: the NED wind (m/s), an array ``(len(t), 3)`` at the step
  boundaries ``t`` (s), drawn from ``stream`` if it is random (the model's own stream of the
  run's seed: every other draw of the run stays as it was).  It is added to the mean wind and the
  gusts; the loop takes it linear within a step, as it does the others;
* ``air_mass``: whether its changes in time are an air mass accelerating as a whole (a pressure
  gradient pushes the airship too, as in the mean wind shift's ``air-mass`` form) or a frozen field
  the airship flies through (``frozen``: its ground momentum is kept).

Like the package's, an added wind is the same everywhere at a time: a wind that depends on where
the airship is has no place in the table drawn before the flight.
"""

from typing import Callable, NamedTuple

import numpy as np

from airshipsim.io.errors import InputError


class WindModel(NamedTuple):
    """A wind model added from outside the package (the module's contract)."""

    table: type  # its [wind.NAME] table, an io.tables.Strict
    sample: Callable  # sample(table, t, stream) -> (len(t), 3) NED wind, m/s
    description: str  # one line for the docs
    air_mass: bool = True  # its changes accelerate the air mass as a whole (False: a frozen field)


WIND_MODELS: dict[str, WindModel] = {}


def register_wind_model(name: str, model: WindModel):
    """Add ``model`` under ``name``: a scenario's ``[wind.NAME]`` table flies it."""
    if name in WIND_MODELS:
        raise ValueError(f"a wind model named {name!r} is already registered")
    if not name.isidentifier():
        raise ValueError(f"wind model {name!r}: a name is an identifier (it names a table)")
    WIND_MODELS[name] = model


def added_wind(name: str, table, t: np.ndarray, stream) -> np.ndarray:
    """The wind of the model ``name`` over the times ``t`` (s), checked: ``(len(t), 3)``, finite."""
    wind = np.asarray(WIND_MODELS[name].sample(table, t, stream), dtype=float)
    if wind.shape != (len(t), 3):
        raise InputError(f"key 'wind.{name}': its model's sample gave an array of shape {wind.shape}; expected "
                         f"(len(t), 3) = ({len(t)}, 3), the NED wind at each step boundary")
    if not np.all(np.isfinite(wind)):
        raise InputError(f"key 'wind.{name}': its model's sample gave non-finite winds, first at "
                         f"t = {t[np.flatnonzero(~np.isfinite(wind).all(axis=1))[0]]:g} s")
    return wind
