"""``airshipsim tune``: a controller's gains searched by a seeded Optuna TPE sampler, every trial
flown over the same training seeds (paired) on the sweep's workers, the best flown again on
validation seeds it never saw, beside the scenario's own gains (the paper's).

The cost of one flight (docs/tuning.md) is, by default,
``J = rms_distance_m + COMMAND_WEIGHT_M * rms_command_over_limits``: the RMS distance to the
reference (m) plus 1 m times the RMS of the commanded wrench over its limits summed over the six
axes (a law that sits at its limits on one axis pays 1 m, as much as a metre of tracking error);
a flight that does not complete costs ``PENALTY_COST``.  A trial's cost is the mean over the
training seeds.  ``cost="module:function"`` takes ``function(result) -> float`` of the labelled
result instead.

Two trials are in flight at once (``PIPELINE``): the sampler proposes the next while the
workers fly one, and sees every finished trial but the one still flying; the order of its
proposals and results is the same whatever the number of workers, so a fixed sampler seed gives
the same study on one worker or many.  A trial's seeds are split over its share of the workers:
local processes, or a Dask cluster.  The study lives in ``DIR/journal.log`` (Optuna's journal
file storage): a killed study resumes with ``resume=True`` and loses no finished trial.
"""

import json
import math
import os
import time
from collections import deque
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from airshipsim.io.errors import InputError
from airshipsim.io.outputs import atomic_output, check_output_folder, write_csv
from airshipsim.metrics.intervals import mean_interval, share_interval
from airshipsim.model.airship import load_airship
from airshipsim.parallel import WorkerPool, check_not_in_worker_start, stop_pool
from airshipsim.plugin import import_named
from airshipsim.sim import search_space
from airshipsim.sim.result import ExitStatus
from airshipsim.sim.scenario import load_scenario, resolve_scenario, scenario_toml
from airshipsim.studies.engine import dask_client

COMMAND_WEIGHT_M = 1.0  # m per unit of summed RMS command over limits
# a flight that does not complete: ten times the largest RMS distance of any completed bundled run
# of the robustness sweep (under 20 m), so that a failed seed outweighs any flown one
PENALTY_COST = 1000.0
MAX_TRIALS = 10_000
STUDY_NAME = "tune"
SETTINGS_FILE = "tune.json"
JOURNAL_FILE = "journal.log"


def parse_seeds(text: str, option: str = "--seeds") -> list[int]:
    """``"A-B"`` (inclusive), ``"A"`` or ``"A,B,C"``: the seeds, non-negative integers."""
    try:
        if "-" in text:
            first, last = (int(x) for x in text.split("-", 1))
            seeds = list(range(first, last + 1))
        else:
            seeds = [int(x) for x in text.split(",")]
    except ValueError:
        raise InputError(f"{option} {text!r}: expected A-B, A or A,B,C (non-negative integers)") from None
    if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
        raise InputError(f"{option} {text!r}: expected at least one seed, none negative or repeated")
    return seeds


def parse_range(text: str) -> tuple[str, tuple[float, float]]:
    """``NAME=LOW:HIGH`` of ``--range``."""
    name, sep, bounds = text.partition("=")
    low, colon, high = bounds.partition(":")
    try:
        if not (sep and colon and name):
            raise ValueError
        return name.strip(), (float(low), float(high))
    except ValueError:
        raise InputError(f"--range {text!r}: expected NAME=LOW:HIGH, for example K1_position=0.05:1") from None


def load_cost(reference: str | None):
    """The user's cost ``module:function`` (None: the default cost)."""
    if reference is None:
        return None
    try:
        function = import_named(reference)
    except ValueError as exc:
        raise InputError(f"--cost {exc}") from None
    if not callable(function):
        raise InputError(f"--cost {reference!r}: not callable")
    return function


def default_cost(row: dict) -> float:
    """``J`` of one flight's metrics row (module docstring)."""
    if not ExitStatus(row["status"]).flown:
        return PENALTY_COST
    cost = row["rms_distance_m"] + COMMAND_WEIGHT_M * row["rms_command_over_limits"]
    return cost if math.isfinite(cost) else PENALTY_COST


def flight_cost(scenario, controller: str, cost_reference: str | None) -> dict:
    """One flight's cost, status and message (in a worker)."""
    from airshipsim.metrics.run import run_metrics
    from airshipsim.studies.flights import fly

    user = load_cost(cost_reference)
    try:
        flight, status, message, result = fly(scenario, controller, keep=user is not None)
        if user is None:
            row = {"status": status, **run_metrics(flight, flight.wrench_limits)}
            return {"cost": default_cost(row), "status": status, "message": message}
        value = float(user(result)) if ExitStatus(status).flown else PENALTY_COST
        if not math.isfinite(value):
            raise ValueError(f"the cost {cost_reference} returned {value}")
        return {"cost": value, "status": status, "message": message}
    except Exception as exc:  # noqa: BLE001 - a failed flight is a trial's penalty, the study goes on
        return {"cost": PENALTY_COST, "status": "error", "message": f"{type(exc).__name__}: {exc}"}


def seed_costs(base, controller: str, keys: dict, seeds: list[int], cost_reference: str | None) -> list[dict]:
    """A worker's task: the costs of the gains ``keys`` (dotted scenario keys) over ``seeds``."""
    rows = []
    for seed in seeds:
        start = time.perf_counter()
        row = flight_cost(resolve_scenario(base, seed=seed, overrides=keys), controller, cost_reference)
        rows.append({"seed": seed, **row, "seconds": time.perf_counter() - start})
    return rows


PIPELINE = 3  # trials in flight at once: the sampler proposes the next while the workers fly the others


@contextmanager
def executor(workers: int, scheduler: str | None):
    """``(submit, gather)`` on the workers: ``submit(function, *args)`` returns a handle,
    ``gather(handles)`` their results in order.  One process pool (or Dask client) for the whole
    study, its workers' compiled code and kept preparations reused from trial to trial; with one
    worker, in this process (``submit`` computes at once)."""
    if scheduler is not None:
        with dask_client(scheduler, workers) as client:
            yield (lambda *task: client.submit(*task, pure=False)), client.gather
    elif workers == 1:
        yield (lambda function, *args: function(*args)), list
    else:
        pool = WorkerPool(workers)
        try:
            yield pool.submit, lambda futures: [pool.result(f) for f in futures]
        finally:
            stop_pool(pool)


def submit_costs(submit, base, controller, keys, seeds, cost_reference, chunks) -> list:
    """Handles of the tasks that fly the gains ``keys`` over ``seeds``, split into ``chunks``."""
    parts = [list(p) for p in np.array_split(np.asarray(seeds), min(chunks, len(seeds))) if len(p)]
    return [submit(seed_costs, base, controller, keys, [int(s) for s in part], cost_reference) for part in parts]


def costs_over(run, base, controller, keys, seeds, cost_reference, chunks) -> list[dict]:
    """The seeds' cost rows of the gains ``keys`` (``run``: an ``executor``'s pair)."""
    submit, gather = run
    return [row for rows in gather(submit_costs(submit, base, controller, keys, seeds, cost_reference, chunks))
            for row in rows]


def _settings(scenario, controller, seeds, validate_seeds, cost, sampler_seed, overrides, gains) -> dict:
    return {"scenario": str(scenario), "controller": controller, "seeds": seeds, "validate_seeds": validate_seeds,
            "cost": cost, "sampler_seed": sampler_seed, "set": overrides,
            "space": {g.name: [g.low, g.high] for g in gains}}


def _open_study(out: Path, settings: dict, resume: bool, sampler_seed: int):
    """The study in ``out`` (a new one, or the one ``resume`` continues); trials a kill left
    running are marked failed (their flights are lost, the finished trials kept)."""
    import optuna
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    saved = out / SETTINGS_FILE
    if saved.exists():
        earlier = json.loads(saved.read_text())
        if not resume:
            raise InputError(f"{out}: holds a tuning study already; --resume continues it, or choose another folder")
        changed = [k for k in settings if earlier.get(k) != settings[k]]
        if changed:
            raise InputError(f"{out}: --resume of another study: {', '.join(changed)} differ from {saved}")
    elif resume:
        raise InputError(f"{out}: --resume, but no tuning study was started there ({SETTINGS_FILE} is missing)")
    else:
        with atomic_output(saved) as tmp:
            tmp.write_text(json.dumps(settings, indent=1))
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = JournalStorage(JournalFileBackend(str(out / JOURNAL_FILE)))
    sampler = optuna.samplers.TPESampler(seed=sampler_seed)
    study = optuna.create_study(study_name=STUDY_NAME, storage=storage, sampler=sampler, direction="minimize",
                                load_if_exists=True)
    for trial in study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
        study.tell(trial.number, state=optuna.trial.TrialState.FAIL)
    return study


def distributions(gains):
    from optuna.distributions import FloatDistribution

    return {g.name: FloatDistribution(g.low, g.high, log=g.log) for g in gains}


def check_tune_inputs(controller: str, trials: int, seeds, validate_seeds, gains, bound, say):
    """Bad input, in one line, before any trial flies."""
    if not 1 <= trials <= MAX_TRIALS:
        raise InputError(f"--trials {trials}: expected 1 to {MAX_TRIALS} (a larger study is several)")
    search_space.check_ranges(controller, gains, bound)
    overlap = sorted(set(seeds) & set(validate_seeds))
    if overlap:
        say(f"airshipsim: warning: seeds {overlap} are both training and validation seeds; the validation is "
            "then not on unseen turbulence")


def probe_cost(base, controller, seed, cost_reference):
    """The user's cost on one flight of the scenario's own gains, before the study: a cost that
    fails or is not finite is refused now, not at the first trial."""
    row = seed_costs(base, controller, {}, [seed], cost_reference)[0]
    if row["status"] == "error":
        raise InputError(f"--cost {cost_reference}: {row['message']}")


def tune(scenario: str | os.PathLike, controller: str, trials: int, seeds: list[int] | str, out: str | os.PathLike,
         validate_seeds: list[int] | str | None = None, workers: int | None = None,
         scheduler: str | None = None, resume: bool = False, cost: str | None = None, sampler_seed: int = 0,
         overrides: dict | None = None, ranges: dict | None = None, progress: bool = True,
         say: Callable[[str], object] = print) -> dict:
    """Tune a controller's gains (Optuna TPE) on training seeds, validated on others.

    Parameters
    ----------
    scenario : str or path
        A bundled scenario's name or a scenario file, with ``overrides`` (dotted keys).
    controller : str
        The controller whose gains are searched (its search space: docs/tuning.md).
    trials : int
        Trials of the study; each flies every training seed.
    seeds : list of int or str
        The training seeds (``"A-B"`` inclusive, or a list).
    out : str or path
        The output folder: ``trials.parquet``, ``tuned.toml``, ``validation.csv``, ``report.html``
        and the journal that resumes a killed study.
    validate_seeds : list of int or str, optional
        Seeds the best gains and the scenario's own are flown on afterwards, disjoint from ``seeds``.
    workers, scheduler, resume, progress
        As ``airshipsim.sweep``'s.
    cost : str, optional
        A cost ``"module:function"`` over the runs' metrics (default: docs/tuning.md's).
    sampler_seed : int, default 0
        The TPE sampler's seed.
    overrides : dict, optional
        Scenario keys by their dotted path.
    ranges : dict, optional
        ``{gain: (low, high)}`` over the declared search space.
    say : callable, default print
        Where the study's lines go.

    Returns
    -------
    dict
        The best gains, the best cost and the validation's summary.
    """
    check_not_in_worker_start("airshipsim.tune")
    seeds = parse_seeds(seeds) if isinstance(seeds, str) else [int(s) for s in seeds]
    validate_seeds = (parse_seeds(validate_seeds, "--validate-seeds") if isinstance(validate_seeds, str)
                      else list(validate_seeds or []))
    overrides = dict(overrides or {})
    base = load_scenario(scenario, overrides)
    bound = search_space.disturbance_bound(base, load_airship(base.airship, base.airship_changes))
    gains = search_space.space(controller, ranges, bound)
    user = load_cost(cost)
    check_tune_inputs(controller, trials, seeds, validate_seeds, gains, bound, say)
    if user is not None:
        probe_cost(base, controller, seeds[0], cost)
    out = check_output_folder(out, "tuning folder")
    study = _open_study(out, _settings(scenario, controller, seeds, validate_seeds, cost, sampler_seed, overrides,
                                       gains), resume, sampler_seed)
    workers = workers or os.cpu_count() or 1
    space = distributions(gains)
    import optuna
    from tqdm import tqdm

    done = len(study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,)))
    bar = tqdm(total=trials, initial=min(done, trials), unit="trial", desc=f"tune {controller}", disable=not progress)
    chunks = max(1, workers // PIPELINE)  # each trial in flight on its share of the workers
    with executor(workers, scheduler) as run:
        asked, flying = done, deque()
        while done < trials:
            while len(flying) < PIPELINE and asked < trials:  # the same order of asks and tells for any workers
                trial = study.ask(space)
                keys = search_space.overrides(controller, trial.params)
                flying.append((trial, time.perf_counter(), submit_costs(run[0], base, controller, keys, seeds, cost,
                                                                        chunks)))
                asked += 1
            trial, start, handles = flying.popleft()
            rows = [row for rows in run[1](handles) for row in rows]
            trial.set_user_attr("flights", {"costs": [r["cost"] for r in rows],
                                            "statuses": [r["status"] for r in rows],
                                            "seconds": time.perf_counter() - start,
                                            "flight_seconds": sum(r["seconds"] for r in rows)})
            study.tell(trial, float(np.mean([r["cost"] for r in rows])))
            done += 1
            bar.update(1)
        bar.close()
        best = study.best_trial
        tuned_keys = search_space.overrides(controller, best.params)
        validation = (validate(run, base, controller, tuned_keys, validate_seeds, cost, workers)
                      if validate_seeds else [])
    return write_outputs(out, study, base, controller, gains, tuned_keys, validation, seeds, validate_seeds)


def validate(run, base, controller, tuned_keys, seeds, cost, workers) -> list[dict]:
    """The scenario's own gains and the tuned ones flown on the validation seeds (paired)."""
    paper = costs_over(run, base, controller, {}, seeds, cost, workers)
    tuned = costs_over(run, base, controller, tuned_keys, seeds, cost, workers)
    return [{"seed": p["seed"], "cost_scenario_gains": p["cost"], "cost_tuned": t["cost"],
             "improvement": p["cost"] - t["cost"], "status_scenario_gains": p["status"], "status_tuned": t["status"]}
            for p, t in zip(paper, tuned)]


def validation_summary(rows: list[dict]) -> dict:
    """Means and 95 % bootstrap intervals of the costs and of the paired improvement (scenario's
    gains minus tuned), and the share of seeds the tuned gains improve (metrics/intervals.py)."""
    if not rows:
        return {}
    summary = {"seeds": len(rows)}
    for column in ("cost_scenario_gains", "cost_tuned", "improvement"):
        x = np.array([r[column] for r in rows], dtype=float)
        low, high = mean_interval(x) if len(x) > 1 else (float(x[0]), float(x[0]))
        summary[column] = {"mean": float(np.mean(x)), "low": low, "high": high}
    share, low, high = share_interval(sum(r["improvement"] > 0 for r in rows), len(rows))
    summary["share_improved"] = {"share": share, "low": low, "high": high}
    return summary


def trials_table(study, gains, seeds):
    """One row per trial: its number, gains, cost per seed and mean, state, times."""
    import pandas as pd

    rows = []
    for t in study.get_trials(deepcopy=False):
        flights = t.user_attrs.get("flights", {"costs": [math.nan] * len(seeds)})
        rows.append({"trial": t.number, **{g.name: t.params.get(g.name, math.nan) for g in gains},
                     **{f"cost_seed_{s}": c for s, c in zip(seeds, flights["costs"])},
                     "cost": t.value if t.value is not None else math.nan, "status": t.state.name.lower(),
                     "seconds": flights.get("seconds", math.nan), "flight_seconds": flights.get("flight_seconds", math.nan)})
    return pd.DataFrame(rows)


def write_outputs(out, study, base, controller, gains, tuned_keys, validation, seeds, validate_seeds) -> dict:
    from airshipsim.studies.tune_report import write_tune_report

    table = trials_table(study, gains, seeds)
    with atomic_output(out / "trials.parquet") as tmp:
        table.to_parquet(tmp, index=False)
    tuned = resolve_scenario(base, overrides=tuned_keys)
    with atomic_output(out / "tuned.toml") as tmp:
        tmp.write_text(f"# {controller} gains tuned by airshipsim tune ({len(table)} trials, training seeds "
                       f"{seeds[0]}..{seeds[-1]}); fly it with: airshipsim simulate tuned.toml --controller "
                       f"{controller}\n" + scenario_toml(tuned))
    if validation:
        write_csv(out / "validation.csv", validation)
    summary = validation_summary(validation)
    best = study.best_trial
    write_tune_report(out / "report.html", study, table, gains, controller, base, best.params,
                      search_space.current(controller, base), validation, summary)
    return {"controller": controller, "best": dict(best.params), "best_cost": float(best.value),
            "trials": len(table), "validation": summary, "tuned": tuned}
