"""The ground: a flight that comes down to it ends there, touched down or crashed.

The ground is the level ``ground.altitude`` (m) of the scenario; a flight ends at the first step
whose state is at or below it after the airship has once risen ``LIFT_OFF_HEIGHT`` above it
(the missions start on the ground, where the unmodelled ground reaction holds the airship while
the thrust builds up: a few centimetres of sink then are not a landing), or that is more than
``MAX_PENETRATION`` below it at any time (an airship that never lifts off).  The state of
that step is kept; ``airshipsim.sim.ending.ground_message`` says how it ended: ``touched down`` when it descended no
faster than ``ground.landing_speed``, ``crashed`` otherwise, with the time and the speeds.

Contract: ``start_flight`` sets ``GroundWork.airborne`` from the initial state;
``on_the_ground`` reads the state after a step and updates it.
"""

from typing import NamedTuple

import numpy as np

from airshipsim.io.tables import Strict, key
from airshipsim.jit import block
from airshipsim.model.state import DOWN
from airshipsim.sim.blocks.context import BuildContext

LIFT_OFF_HEIGHT = 0.5  # m above the ground: clear of it (assumption: ten times the sink at the missions' start)
MAX_PENETRATION = 1.0  # m below the ground: beyond any sink before lift-off, a crash whatever the history


class GroundParams(NamedTuple):
    down: float  # m, NED Down of the ground (minus its altitude)
    landing_speed: float  # m/s, the fastest descent of a touchdown


class GroundWork(NamedTuple):
    airborne: np.ndarray  # (1,) 1 once the airship has been LIFT_OFF_HEIGHT above the ground


def make(table: "Ground", context: BuildContext) -> tuple[GroundParams, GroundWork]:
    """The ground of the ``[ground]`` ``table``, and its flag, set by ``start_flight`` when a
    flight starts (``closed_loop.fly_steps``; the block's contract, ``sim/blocks/context.py``)."""
    return GroundParams(-table.altitude, table.landing_speed), GroundWork(np.zeros(1))


@block
def start_flight(ground_params, X0, ground_work):
    """At a flight's start from ``X0``: airborne if it starts ``LIFT_OFF_HEIGHT`` above the
    ground (a loop flown again starts afresh, not airborne from its last flight)."""
    ground_work.airborne[0] = 1.0 if ground_params.down - X0[DOWN] > LIFT_OFF_HEIGHT else 0.0


@block
def on_the_ground(ground_params, X, ground_work):
    """Whether the state ``X`` after a step ends the flight on the ground (module docstring)."""
    height = ground_params.down - X[DOWN]
    if height > LIFT_OFF_HEIGHT:
        ground_work.airborne[0] = 1.0
    return (ground_work.airborne[0] != 0.0 and height <= 0.0) or height < -MAX_PENETRATION


class Ground(Strict):
    altitude: float = key(0.0, "m", "the ground's altitude: a flight that comes down to it ends there (the "
                          "missions take off from altitude 0)", ge=0, le=11000)
    landing_speed: float = key(
        1.0, "m/s", "the fastest descent a touchdown may have; faster is a crash (assumption: the 3-D mission's "
        "own 1 m/s landing speed, results.tex IV.C)", gt=0, le=5)
