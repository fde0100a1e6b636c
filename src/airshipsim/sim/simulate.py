"""The front door: ``simulate(scenario, controller=...)`` returns a labelled ``xarray.Dataset``.

A law of the unified framework is flown by the compiled loop the build makes
(``airshipsim.sim.build``); any other law through the step API (``airshipsim.sim.stepper``),
called back from inside the same loop when it is compiled.
"""

import xarray as xr

from airshipsim.control.law_contract import ControllerLike
from airshipsim.control.registry import is_framework_law, law_of
from airshipsim.sim.build import Loop, build_loop
from airshipsim.sim.ending import flight_message
from airshipsim.sim.result import labelled_result
from airshipsim.sim.scenario import Scenario, ScenarioLike, resolve_scenario
from airshipsim.sim.stepper import fly_law


def simulate(scenario: ScenarioLike, controller: ControllerLike = "bsmc", config: str | None = None,
             seed: int | None = None, **overrides) -> xr.Dataset:
    """Fly a scenario with a controller and return the labelled result.

    Parameters
    ----------
    scenario : str, path or Scenario
        A bundled scenario's name (``airshipsim scenarios``), a TOML file or a ``Scenario``.
    controller : str, callable or CompiledLaw, default ``"bsmc"``
        A law of the unified framework (``bs``, ``smc``, ``bsmc``, ``bsmc1``), a baseline
        (``pid``, ``lqr``) or any controller of ``airshipsim.CONTROLLERS``; a law named
        ``"module:function"``; or your own law: a callable ``law(t, m)`` returning the 6 wrench
        values (N, N m) from the ``Measurement`` ``m``, flown through the step API (inside the
        compiled loop if it is a Numba function), or a ``CompiledLaw``.
    config : {"ideal", "actual"}, optional
        The configuration preset over the scenario's.
    seed : int, optional
        The seed of the wind, turbulence and sensor noise over the scenario's.
    **overrides
        Scenario keys by their dotted path, ``__`` for the dots: ``wind__speed=3.0``.

    Returns
    -------
    xarray.Dataset
        The flight on a ``time`` coordinate (s), every variable with its units
        (docs/results.md), the scenario, the controller and the exit ``status`` in its attributes.
    """
    scenario = resolve_scenario(scenario, config, seed, overrides)
    if is_framework_law(controller):
        return run(scenario, controller)
    scenario = sampled(scenario)
    return fly_law(scenario, law_of(controller, scenario))


def sampled(scenario: Scenario) -> Scenario:
    """The scenario with a law from outside the loop: sampled (the ideal preset's continuous law is
    the paper's, evaluated at each RK4 stage); the recorded scenario says so."""
    if scenario.resolved_configuration().control != "continuous":
        return scenario
    configuration = scenario.configuration.model_copy(update={"control": "sampled"})
    return scenario.model_copy(update={"configuration": configuration})


def run(scenario: Scenario, controller: str) -> xr.Dataset:
    """Fly a validated scenario with a controller and label the result."""
    return fly_loop(build_loop(scenario, controller))


def fly_loop(loop: Loop) -> xr.Dataset:
    """Fly a drawn loop and label the result."""
    done = loop.fly()
    return label(loop, done, flight_message(loop, done))


def label(loop: Loop, done: int, message: str) -> xr.Dataset:
    """The labelled result of the first ``done`` steps of ``loop``'s flight."""
    return labelled_result(loop.scenario, loop.controller, loop.airship, loop.t[: done + 1],
                           loop.wind[: done + 1, 0:3], loop.record, done, loop.mode, message)
