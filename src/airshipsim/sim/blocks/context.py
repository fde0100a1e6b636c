"""The one contract by which every block is made: ``make(table, context) -> (Params, Work)``.

A block's ``make`` reads its own scenario table as ``table`` and everything else from the
``BuildContext``: the flight's configuration, airship and steps, the other tables it reads (each
``make`` names them), and what was made before it.  The build (``airshipsim.sim.build``) makes
the blocks in one order, and a field of the context is set only once its block is made, so that
an unmet dependency is an ``AttributeError`` on ``None`` at build time, not a wrong flight.

* Blocks that draw nothing (the reference, the wind estimator, the law, the actuation, the
  ground) are made once per ``prepare``, ``seed`` None; each seed flies its own copy of their
  work (``fresh``), so that a batch's threads share their parameters.
* Blocks that draw (the sensors; the navigation, whose added estimator may draw) are made per
  seed, with its number and its sensors' stream.
"""

import copy
from dataclasses import dataclass, field
from typing import Generic, NamedTuple, TypeVar

import numpy as np

Params, Work = TypeVar("Params"), TypeVar("Work")


class Block(NamedTuple, Generic[Params, Work]):
    """One block of the loop: its parameters, fixed for the flight, and its work (what it keeps
    from one step to the next, and its scratch)."""

    params: Params
    work: Work


@dataclass(frozen=True)
class BuildContext:
    """What a block's ``make(table, context)`` reads besides its own table (module docstring)."""

    scenario: object  # the Scenario: the other blocks' tables a make reads, and its name for the errors
    controller: str  # the law of the unified framework ("bs", "smc", "bsmc", "bsmc1")
    configuration: object  # the ResolvedConfiguration the flight flies
    airship: object  # the airships.Airship
    plant: object  # its PlantParams
    dt: float  # the step (s)
    n: int  # the steps of the flight
    reference: object = None  # the ReferenceParams, once made: the wind plan's gust convection reads them
    wind: object = None  # the WindPlan, once made: the wind estimator reads its gusts
    seed: int | None = None  # the seed's number (None while preparing: nothing is drawn then)
    noise: np.random.Generator | None = None  # the sensors' stream of the seed
    sensors: object = None  # the SensorParams, once drawn: the navigation reads them
    held: list = field(default_factory=list)  # what the loop reads at added blocks' addresses: kept with it


def fresh(block: Block) -> Block:
    """``block`` with a copy of its work: the state a flight starts from, the template untouched."""
    return Block(block.params, copy.deepcopy(block.work))
