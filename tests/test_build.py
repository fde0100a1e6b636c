"""The build (sim/build.py): every block made by ``make(table, context)`` in its module, the blocks
that draw nothing made once per ``prepare`` and each seed flying its own copy of their work."""

import re

import numpy as np

import airshipsim
from airshipsim.sim import closed_loop as cl
from airshipsim.sim.blocks.context import fresh
from airshipsim.sim.build import draw, prepare
from airshipsim.sim.scenario import load_scenario

MISSION = {"config": "actual", "simulation.duration": 20.0, "mission.partial": True}  # least crab, Kalman, gusts
PREPARED_ONCE = ("plant", "reference", "estimator", "law", "actuation", "ground")


def _arrays(work):
    """The arrays of a block's work, nested named tuples flattened."""
    if isinstance(work, np.ndarray):
        return [work]
    return [array for part in work for array in _arrays(part)]


def test_each_seed_flies_its_own_work_and_the_prepared_blocks_stay_as_made():
    """Two draws of one ``prepare`` flown one after the other are the same bits: no block's state
    (the wind filter's estimate, the crab heading's wind, the lags, the density anchor) carries
    from one flight into the next, and the prepared templates are the arrays their ``make`` gave."""
    prep = prepare(load_scenario("mission-3d", MISSION), "bsmc")
    as_made = {name: [a.copy() for a in _arrays(fresh(getattr(prep, name)).work)] for name in PREPARED_ONCE}
    first = draw(prep, 1)  # a seed whose 20 s are flown whole (seed 3 touches down after lift-off)
    assert first.fly() == prep.n
    second = draw(prep, 1)
    assert second.fly() == prep.n
    for name, values in zip(first.record._fields, first.record):
        np.testing.assert_array_equal(getattr(second.record, name), values, err_msg=name)
    for name in PREPARED_ONCE:
        flown = _arrays(getattr(first.spec, name).work)
        assert not any(np.shares_memory(a, b) for a in flown for b in _arrays(getattr(prep, name).work)), name
        for kept, made in zip(_arrays(getattr(prep, name).work), as_made[name]):
            np.testing.assert_array_equal(kept, made, err_msg=name)
    assert not np.array_equal(first.spec.estimator.work.w_est, prep.estimator.work.w_est)  # the flight moved its own


def test_the_loop_spec_holds_each_block_as_its_contract_names_it():
    """Each entry of ``LoopSpec`` is the ``Block[Params, Work]`` its annotation names, as the
    block's ``make`` gave it (the sampled actual flight and the continuous ideal one)."""
    for scenario in ("positioning-actual", "positioning-ideal"):
        spec = draw(prepare(load_scenario(scenario, {"simulation.duration": 1.0}), "bsmc"), 1).spec
        blocks = 0
        for name, annotation in cl.LoopSpec.__annotations__.items():
            named = re.fullmatch(r"Block\[(\w+), (\w+)\]", getattr(annotation, "__forward_arg__", str(annotation)))
            if named is None:
                continue
            blocks += 1
            entry = getattr(spec, name)
            assert (type(entry.params).__name__, type(entry.work).__name__) == named.groups(), (scenario, name)
        assert blocks == 8


def test_with_the_true_state_the_wind_estimator_changes_no_flight():
    """A law that sees the true state is given the true wind, so switching the wind estimator on
    changes nothing it flies, the crab heading's wind filter included: it starts at the wind the
    law is given (``start_crab_wind``), in gusts that make the true wind at t = 0 differ from the
    estimator's mean-wind start."""
    overrides = {"config": "ideal", "simulation.duration": 20.0, "mission.partial": True, "mission.heading": "crab"}
    runs = [airshipsim.simulate(load_scenario("mission-3d", {**overrides, "configuration.estimator": estimator}),
                                "bsmc") for estimator in (False, True)]
    for variable in ("N", "E", "D", "psi", "u", "v", "force"):
        np.testing.assert_array_equal(runs[1][variable].values, runs[0][variable].values, err_msg=variable)
    prep = prepare(load_scenario("mission-3d", {**overrides, "configuration.estimator": True}), "bsmc")
    start = draw(prep, prep.scenario.simulation.seed).wind[0, 0:3]
    assert np.linalg.norm(start - prep.estimator.work.w_est) > 0.05  # m/s: the gusts at t = 0
