"""A batch: one scenario flown once per seed, what no seed changes prepared once, the members on
threads (the compiled code releases the GIL) into one stacked record."""

import os
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import xarray as xr

from airshipsim.control.law_contract import ControllerLike
from airshipsim.control.registry import is_framework_law, law_of
from airshipsim.io.tables import integer
from airshipsim.sim.build import check_size, draw, prepare
from airshipsim.sim.ending import flight_message
from airshipsim.sim.record import make_record_stack, member_record
from airshipsim.sim.result import stacked_result
from airshipsim.sim.scenario import ScenarioLike, resolve_scenario
from airshipsim.sim.simulate import sampled
from airshipsim.sim.stepper import fly_drawn, law_name


def batch(scenario: ScenarioLike, controller: ControllerLike = "bsmc", seeds: Iterable[int] = range(1, 11),
          config: str | None = None,
          workers: int | None = None, **overrides) -> xr.Dataset:
    """Fly the scenario once per seed, the members stacked.

    What no seed changes (airship, gains, reference, actuation, the wind's mean and forming
    filters) is prepared once, then each member draws its wind, turbulence and noise and flies
    into its own rows of one stacked record, labelled once for all members at the end.  The
    members fly on threads (the compiled code releases the GIL), each from its own seed: the
    result is the same for any number of them.

    Parameters
    ----------
    scenario : str, path or Scenario
        As ``simulate``'s.
    controller : str, callable or CompiledLaw, default ``"bsmc"``
        As ``simulate``'s; each member flies its own copy of a ``CompiledLaw``'s parameters.
    seeds : iterable of int, default 1 to 10
        One member per seed.
    config : {"ideal", "actual"}, optional
        The configuration preset over the scenario's.
    workers : int, optional
        Threads (default: one per core).
    **overrides
        Scenario keys by their dotted path, ``__`` for the dots.

    Returns
    -------
    xarray.Dataset
        The members on a ``member`` dimension (coordinate ``seed``) over the scenario's time;
        ``status`` and ``message`` per member; a member that diverged is NaN after its end.
    """
    scenario = resolve_scenario(scenario, config, None, overrides)
    try:
        seeds = [integer("batch: seeds", s) for s in seeds]
    except TypeError as exc:
        if "expected an integer" in str(exc):
            raise
        raise TypeError(f"batch: seeds: expected an iterable of integers, got {seeds!r}") from None
    if not seeds:
        raise ValueError("batch: no seeds to fly (seeds is empty)")
    own = not is_framework_law(controller)  # a law from outside the paper's
    law, name = None, controller
    if own:
        scenario = sampled(scenario)
        law = law_of(controller, scenario)
        name = law_name(law)
    prep = prepare(scenario, "bsmc" if own else controller)
    check_size(prep.scenario, prep.n, len(seeds))
    records = make_record_stack(len(seeds), prep.n, *prep.record_kind())
    winds = np.empty((len(seeds), prep.n + 1, 3))

    def fly_member(i: int) -> tuple[str, int]:
        loop = draw(prep, seeds[i], member_record(records, i))
        if own:
            sim = fly_drawn(loop, law, name)
            message, done = sim.outcome()[0], sim.k
        else:
            done = loop.fly()
            message = flight_message(loop, done)
        winds[i] = loop.wind[:, 0:3]
        return message, done + 1

    messages, ends = zip(*on_threads(fly_member, len(seeds), workers or os.cpu_count() or 1))
    return stacked_result(prep.scenario, name, prep.airship, prep.t, winds, records, prep.actuation.params.mode, "seed",
                          seeds, list(messages), list(ends))


def on_threads(function, count: int, workers: int) -> list:
    """``[function(i) for i in range(count)]`` on ``workers`` threads; on an exception (or Ctrl-C)
    the calls not started are cancelled and it is raised once those running have returned."""
    if workers <= 1 or count <= 1:
        return [function(i) for i in range(count)]
    pool = ThreadPoolExecutor(min(workers, count))
    try:
        return [future.result() for future in [pool.submit(function, i) for i in range(count)]]
    finally:
        pool.shutdown(cancel_futures=True)


def _same(a, b) -> bool:
    return bool(np.array_equal(a, b)) if isinstance(a, np.ndarray) or isinstance(b, np.ndarray) else a == b


class MemberStack:
    """Results written one after another into arrays on a ``member`` dimension, over the time
    ``t`` (s; default the template's), NaN after a shorter member's end; the attributes kept are
    those every member shares, ``status`` and ``message`` become per-member variables."""

    def __init__(self, template: xr.Dataset, count: int, t=None):
        t = template["time"].values if t is None else np.asarray(t)
        # not filled: each member's rows are written by add, the rows after its end NaN there
        self.data = {name: (("member", *var.dims), np.empty((count, len(t), *var.shape[1:])), var.attrs)
                     for name, var in template.data_vars.items()}
        self.coords = {**template.coords, "time": ("time", t, template["time"].attrs)}
        self.attrs = dict(template.attrs)
        self.status, self.message = [""] * count, [""] * count
        self.added = np.zeros(count, dtype=bool)

    def add(self, i: int, member: xr.Dataset):
        for name, (_, values, _) in self.data.items():
            values[i, : member.sizes["time"]] = member[name].values
            values[i, member.sizes["time"]:] = np.nan
        self.attrs = {k: v for k, v in self.attrs.items() if _same(member.attrs.get(k), v)}
        self.status[i], self.message[i] = member.attrs["status"], member.attrs["message"]
        self.added[i] = True

    def dataset(self, label: str, labels: list) -> xr.Dataset:
        for _, values, _ in self.data.values():
            values[~self.added] = np.nan
        stacked = xr.Dataset(self.data, coords={**self.coords, label: ("member", labels)}, attrs=self.attrs)
        return stacked.assign(status=("member", self.status), message=("member", self.message))


def stack_members(members: list, label: str, labels: list) -> xr.Dataset:
    """Members on a ``member`` dimension labelled by the coordinate ``label`` (``labels``), on the
    longest member's time (``MemberStack``)."""
    stack = MemberStack(max(members, key=lambda m: m.sizes["time"]), len(members))
    for i, member in enumerate(members):
        stack.add(i, member)
    return stack.dataset(label, labels)


