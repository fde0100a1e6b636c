"""Fly the draws in parallel over the cores, with a progress bar.

A worker flies one draw (every case of a group with one seed), computes its metrics and the
margins of the claims that read the group, and returns only those: a draw's runs stay in the
worker unless the draw is kept for the figures, whose runs go to ``DIR/runs``.
"""

import os
import time
from concurrent.futures import as_completed, wait
from pathlib import Path

import xarray as xr
from tqdm import tqdm

from airshipsim.io.outputs import PARTIAL
from airshipsim.jit import PROGRESS_EVERY_S, compile_progress, is_compiled
from airshipsim.parallel import WorkerPool, stop_pool
from airshipsim.reproduce.cases import Case, Draw
from airshipsim.sim.closed_loop import Shape
from airshipsim.sim.files import save_result

FIGURE_PRECISION = "float32"  # run files: every figure and metric is reported to far fewer digits
BAND_STEP_S = 0.5  # the figures' 5-95 % bands across seeds are drawn from samples this far apart
BAND_VARIABLES = ("N", "E", "D", "N_error", "E_error", "D_error", "airspeed")


def band_series(result: xr.Dataset) -> dict:
    """The variables the figures draw as bands across seeds, every ``BAND_STEP_S``."""
    t = result.time.values
    every = max(1, int(round(BAND_STEP_S / (t[1] - t[0]))))
    series = {"time": t[::every]}
    for name in BAND_VARIABLES:
        values = result[name[0]] - result[f"{name[0]}_ref"] if name.endswith("_error") else result[name]
        series[name] = values.values[::every].astype(FIGURE_PRECISION)
    return series


FIGURE_SAMPLES = 5000  # a run file keeps at most about this many times: a figure column shows far fewer


def _write_run(result: xr.Dataset, path: Path):
    """Write a run file for the figures, in float32 and thinned to about ``FIGURE_SAMPLES``
    times (metrics and claims are computed at the full rate before), through a temporary name."""
    every = -(-result.sizes["time"] // FIGURE_SAMPLES)
    thinned = result.isel(time=slice(None, None, every))
    thinned.attrs["thinned_every"] = every
    save_result(thinned, path, dtype=FIGURE_PRECISION)


def run_file_name(case: Case, draw: Draw) -> str:
    """The name of a kept run's file in the runs folder: ``CASE.nc``, or ``CASE-seedN.nc``."""
    return f"{case.name}.nc" if draw.seed is None else f"{case.name}-seed{draw.seed}.nc"


def fly_draw(draw: Draw, cases: list[Case], runs_dir: str | None) -> dict:
    """Fly the cases of one draw; returns ``{"metrics": {case: row}, "claims": {id: (values, margins)},
    "series": {case: band_series}}`` (series of seeded draws only)."""
    from airshipsim.metrics.run import run_metrics
    from airshipsim.reproduce.claims import evaluate_group
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import simulate

    runs, metrics, series = {}, {}, {}
    for case in cases:
        result = simulate(load_scenario(case.scenario, case.overrides), controller=case.controller)
        result.attrs.update(case=case.name, group=case.group, label=case.label, draw=draw.label)
        runs[case.name], metrics[case.name] = result, run_metrics(result, result.attrs["wrench_limits"])
        if draw.seed is not None and not draw.figure:
            series[case.name] = band_series(result)
        if runs_dir is not None:
            _write_run(result, Path(runs_dir) / run_file_name(case, draw))
    return {"metrics": metrics, "claims": evaluate_group(draw.group, runs, metrics), "series": series}


def warm_ups(cases: list[Case]) -> dict[Shape, list[Case]]:
    """One case of each controller the reproduction flies in each shape of loop (``closed_loop.Shape``),
    by shape: their short flights compile everything the cases fly.  A baseline's flight also
    compiles its callback and the step API's step, which it shares with a user's law."""
    from airshipsim.sim.build import shape_of_scenario
    from airshipsim.sim.scenario import load_scenario

    by_shape = {}
    for case in cases:
        flights = by_shape.setdefault(shape_of_scenario(load_scenario(case.scenario, case.overrides)), {})
        flights.setdefault(case.controller, case)
    return {shape: list(flights.values()) for shape, flights in by_shape.items()}


def warm_up(cases: list[Case]):
    """Fly each of ``cases`` for 0.05 s: what it flies is compiled, or loaded from the disk cache."""
    from airshipsim.sim.scenario import load_scenario
    from airshipsim.sim.simulate import simulate

    for case in cases:
        simulate(load_scenario(case.scenario, {**case.overrides, "simulation.duration": 0.05}), case.controller)


def compile_once(cases: list[Case], workers: int | None = None, say=print) -> float:
    """Compile (or load from the disk cache) every kernel the ``cases`` fly, once rather than in
    every worker; returns seconds.  Each shape of loop not in the cache yet is about a minute of
    compiling by itself: they compile side by side, one process each, on up to ``workers`` cores
    (default every core), saying every ``PROGRESS_EVERY_S`` how many are done; on one core, in
    this process with ``compile_progress``."""
    start = time.perf_counter()
    flights = warm_ups(cases)
    missing = [shape for shape in flights if not is_compiled(shape.kernel_name)]
    if not missing:  # each flight loads what it flies from the cache, in the process that flies it
        return time.perf_counter() - start
    workers = min(workers or os.cpu_count() or 1, len(missing))
    kinds = ", ".join(shape.name for shape in missing)
    announce = (f"compiling the simulation loop of each kind of flight the reproduction flies ({kinds}), once, "
                f"{workers or 1} at a time: about a minute each on a quiet machine, several under load (later runs load "
                "them from the cache)")
    if workers <= 1:
        with compile_progress(say, announce=announce):
            for cases_of_shape in flights.values():
                warm_up(cases_of_shape)
        return time.perf_counter() - start
    say(announce)
    pool = WorkerPool(workers)
    try:
        pending = {pool.submit(warm_up, flights[shape]): shape for shape in missing}
        while pending:
            done, _ = wait(pending, timeout=PROGRESS_EVERY_S)
            for future in done:
                pool.result(future)
                pending.pop(future)
            if pending:
                now = [shape.name for future, shape in pending.items() if future.running()]
                say(f"compiling: {time.perf_counter() - start:.0f} s, {len(missing) - len(pending)} of {len(missing)} done, "
                    f"now {', '.join(now)}")
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown()
    say(f"compiled the {len(missing)} kinds of flight in {time.perf_counter() - start:.0f} s; later runs load them from "
        "the cache")
    return time.perf_counter() - start


def fly_draws(jobs: list[tuple[Draw, list[Case], str | None]], workers: int | None = None, progress: bool = True,
              description: str = "flights") -> dict:
    """Fly every ``(draw, cases, runs_dir)`` job (``workers`` processes, default every core);
    returns ``{draw: fly_draw's result}`` in the jobs' order, whatever order they finished in (the
    rows of metrics.csv follow it)."""
    workers = workers or os.cpu_count() or 1
    results = {}
    bar = tqdm(total=sum(len(cases) for _, cases, _ in jobs), desc=description, unit="run", disable=not progress)
    if workers == 1:
        for draw, cases, runs_dir in jobs:
            results[draw] = fly_draw(draw, cases, runs_dir)
            bar.update(len(cases))
    else:
        pool = WorkerPool(workers)
        try:
            futures = {pool.submit(fly_draw, draw, cases, runs_dir): (draw, len(cases)) for draw, cases, runs_dir in jobs}
            for future in as_completed(futures):
                draw, count = futures[future]
                results[draw] = pool.result(future)
                bar.update(count)
        except BaseException:  # an interrupt or a failure: stop the workers now, not after their tasks
            stop_pool(pool)
            for runs_dir in {d for _, _, d in jobs if d}:
                for partial in Path(runs_dir).glob(f".*{PARTIAL}*"):  # a file a stopped worker was writing
                    partial.unlink(missing_ok=True)
            raise
        pool.shutdown()
    bar.close()
    return {draw: results[draw] for draw, _, _ in jobs}


def load_runs(runs_dir: Path, names) -> dict:
    """``{case: Dataset}`` of the run files ``names`` kept for the figures (a folder's other files,
    its user's own, are not read)."""
    return {Path(name).stem: xr.load_dataset(Path(runs_dir) / name) for name in sorted(names)}
