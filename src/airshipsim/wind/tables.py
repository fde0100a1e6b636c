"""The ``[wind]`` table of a scenario: the mean wind, its shift, the Dryden gusts and, under each
registered name, an added wind model's table (``wind/registry.py``)."""

from typing import Literal

from airshipsim.io.tables import Strict, WithAdded, key
from airshipsim.model.ranges import MAX_ANGLE_DEG, MAX_DURATION, MAX_WIND
from airshipsim.wind.registry import WIND_MODELS


class Shift(Strict):
    time: float = key(..., "s", "when the wind shift starts", ge=0, le=MAX_DURATION)
    speed: float = key(..., "m/s", "the mean wind after the shift", ge=0, le=MAX_WIND)
    from_deg: float = key(..., "deg", "direction the wind blows from after the shift", ge=-MAX_ANGLE_DEG,
                          le=MAX_ANGLE_DEG)
    duration: float = key(0.0, "s", "the shift's ramp (0: a step)", ge=0, le=MAX_DURATION)
    form: Literal["air-mass", "frozen"] = key(
        "air-mass", "", "how the shift acts (docs/model.md, gust forms): 'air-mass', the wind changes in time "
        "everywhere, so the air mass accelerates as a whole (pressure-gradient push); 'frozen', a wind front the "
        "airship flies through (its ground momentum is kept)")


class Turbulence(Strict):
    sigma: float = key(..., "m/s", "horizontal intensity (the paper's standard deviation); vertical from the "
                       "MIL-F-8785C ratio; at most 5 m/s, beyond the standard's severe low-altitude intensities",
                       ge=0, le=5.0)
    altitude: float = key(50.0, "m", "for the MIL-F-8785C scale lengths (its low-altitude forms hold below "
                          "1000 ft)", gt=0, le=304.8)
    convection_speed: float = key(0.0, "m/s", "0: the gust field is convected at the airspeed of the reference "
                                  "motion, |v_d - v_w| (MIL-F-8785C, Taylor), floored at 2 m/s for hover",
                                  ge=0, le=2 * MAX_WIND)


class Wind(WithAdded):
    """``[wind]``; a wind model added with ``wind/registry.py::register_wind_model`` flies with its
    ``[wind.NAME]`` table."""

    added_what, registered_by = "wind model", "airshipsim.wind.registry.register_wind_model"
    speed: float = key(0.0, "m/s", "mean wind speed", ge=0, le=MAX_WIND)
    from_deg: float = key(0.0, "deg", "direction the mean wind blows from", ge=-MAX_ANGLE_DEG, le=MAX_ANGLE_DEG)
    shift: Shift | None = None
    turbulence: Turbulence | None = None

    @classmethod
    def added_tables(cls):
        return {name: model.table for name, model in WIND_MODELS.items()}
