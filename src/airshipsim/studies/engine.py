"""Run a sweep: chunks of runs on a local process pool or a Dask cluster, each finished chunk
written durably as it completes; a killed sweep resumes where it stopped.

``sweep(spec, out=...)`` is the Python entry point (``airshipsim sweep`` the command).  The table
does not depend on the engine or the number of workers: every run's randomness is its own
(``sweep/spec.py``), and the table is sorted by ``run_id``.
"""

import os
import tomllib
from concurrent.futures import as_completed
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager

import pandas as pd
from tqdm import tqdm

from airshipsim.control.registry import CONTROLLERS, law_of
from airshipsim.io.errors import InputError, validate
from airshipsim.io.outputs import check_output_folder
from airshipsim.model.ranges import MAX_RUNS
from airshipsim.parallel import MAIN_GUARD, WorkerPool, check_not_in_worker_start, stop_pool
from airshipsim.sim.scenario import dump_toml
from airshipsim.studies.flights import WORKER_DIED, fly_chunk, run_row
from airshipsim.studies.spec import SEED_KEY, SweepSpec, base_scenario, check_run_count, check_runs, expand, load_sweep
from airshipsim.studies.store import SweepFolder

POOL_RESTARTS = 3  # a worker that dies: the pool is replaced and its chunks redone, this many times


def resolved_sweep(spec: SweepSpec, base) -> dict:
    """The sweep as ``spec.toml`` holds it: its keys and the fully resolved base scenario (a
    changed bundled scenario makes it another sweep)."""
    data = spec.model_dump(exclude_none=True)
    data["base_scenario"] = base.model_dump(exclude_none=True)
    return tomllib.loads(dump_toml(data))


def sweep(spec: str | os.PathLike | dict | SweepSpec, out: str | os.PathLike, workers: int | None = None,
          scheduler: str | None = None, resume: bool = False, force: bool = False, keep_series: bool = False,
          progress: bool = True, report: bool = True, max_runs: int = MAX_RUNS) -> pd.DataFrame:
    """Run a sweep (a Monte Carlo study or a parameter sweep) into a folder.

    Parameters
    ----------
    spec : str, path, dict or SweepSpec
        A bundled sweep's name, a sweep file (docs/sweeps.md), its tables as a dict or a ``SweepSpec``.
    out : str or path
        The output folder: ``runs.parquet``, ``report.html``, the finished parts.
    workers : int, optional
        Local processes (default every core; 1 flies in this process).
    scheduler : str, optional
        ``"local"`` for a Dask ``LocalCluster`` of ``workers`` processes, or a Dask scheduler's
        address (``tcp://host:8786``).
    resume : bool, default False
        Demand that ``out`` holds this sweep started before (finished runs are always kept and
        skipped).
    force : bool, default False
        Discard another sweep's runs in ``out`` and start anew.
    keep_series : bool, default False
        Also write the time series of the chunks it flies, one NetCDF file per chunk in
        ``out/series`` (the runs on a ``member`` dimension, coordinate ``run_id``; on a cluster
        the workers write there, so ``out`` must be a folder they share).
    progress : bool, default True
        Show a progress bar.
    report : bool, default True
        Write ``report.html``.
    max_runs : int, default ``MAX_RUNS`` (100 000)
        The most runs the sweep may have: a larger one is refused before it is expanded.

    Returns
    -------
    pandas.DataFrame
        The runs table: one row per run, its varied keys, status, message and metrics.
    """
    check_not_in_worker_start("airshipsim.sweep")
    if isinstance(spec, dict):  # the tables of a sweep file, as Python
        spec = validate(SweepSpec, spec, "sweep")
    elif not isinstance(spec, (str, os.PathLike, SweepSpec)):
        raise TypeError(f"spec: expected a bundled sweep's name, a sweep file, its tables (a dict) or a SweepSpec, "
                        f"got {spec!r} ({type(spec).__name__})")
    if resume and force:
        raise InputError("sweep: --resume (demand this sweep's runs) and --force (discard them) contradict each other; "
                         "give one")
    spec, source = (spec, "sweep") if isinstance(spec, SweepSpec) else load_sweep(spec)
    check_run_count(spec, source, max_runs)
    base = base_scenario(spec, source)
    check_laws(spec, base, source)
    runs = expand(spec)
    check_runs(spec, base, runs, source)
    with SweepFolder(check_output_folder(out, "sweep folder")).locked() as folder:
        folder.open(resolved_sweep(spec, base), resume=resume, force=force)
        table = fly_sweep(spec, base, runs, folder, workers, scheduler, keep_series, progress)
        if report:
            from airshipsim.studies.report import write_report

            write_report(folder.folder / "report.html", spec, table, base)
    return table


def check_laws(spec: SweepSpec, base, source) -> None:
    """Import each law named ``module:function`` in this process, before any run: one that
    cannot be imported or is not a law is an ``InputError`` naming the sweep file (a worker would
    record every run of it as an error)."""
    for controller in spec.controllers:
        if controller not in CONTROLLERS:
            try:
                law_of(controller, base)
            except (ValueError, TypeError) as exc:
                raise InputError(f"{source}: key 'controllers': {exc}") from None


def fly_sweep(spec: SweepSpec, base, runs, folder: SweepFolder, workers, scheduler, keep_series, progress):
    """Fly the runs whose chunks ``folder`` does not hold yet, and return the compacted table."""
    chunks = [runs[i: i + spec.chunk_size] for i in range(0, len(runs), spec.chunk_size)]
    varied = [*spec.varied, *([SEED_KEY] if SEED_KEY not in spec.varied else [])]
    if not folder.runs.exists() or any(folder.parts.glob("chunk-*.parquet")):
        todo = [i for i in range(len(chunks)) if i not in folder.finished_chunks()]
        bar = tqdm(total=len(runs), initial=len(runs) - sum(len(chunks[i]) for i in todo), unit="run",
                   desc=spec.name, disable=not progress, smoothing=0.1)
        try:
            execute(base, chunks, todo, folder, bar, workers, scheduler, keep_series)
        finally:
            bar.close()
    return folder.compact(len(chunks), varied)


def execute(base, chunks, todo, folder: SweepFolder, bar, workers, scheduler, keep_series=False):
    """Fly the chunks ``todo``, writing each one's part as it finishes."""
    def done(index, rows):
        folder.write_part(index, rows)
        bar.update(len(rows))

    tasks = {i: (base, chunks[i], folder.series_path(i) if keep_series else None) for i in todo}
    if scheduler is not None:
        _on_dask(tasks, done, scheduler, workers)
    elif (workers or os.cpu_count() or 1) == 1:
        for index, task in tasks.items():
            done(index, fly_chunk(*task))
    else:
        _on_pool(tasks, done, workers or os.cpu_count())


def _on_pool(tasks, done, workers):
    """A local process pool; a worker that dies breaks the pool: it is replaced and the chunks not
    yet written are flown again, at most ``POOL_RESTARTS`` times, then one by one, a chunk
    that still kills its worker being recorded as ``worker died``."""
    pending = list(tasks)
    for _ in range(POOL_RESTARTS + 1):
        if not pending:
            return
        pending = _pool_round(tasks, pending, done, workers)
    for index in pending:
        if _pool_round(tasks, [index], done, 1):
            done(index, [run_row(run, WORKER_DIED, "its worker process died each time it flew this chunk")
                         for run in tasks[index][1]])


def _pool_round(tasks, pending, done, workers) -> list[int]:
    """Fly ``pending`` on a fresh pool; returns the chunks left when a worker died (else [])."""
    pool = WorkerPool(min(workers, len(pending)))
    left = set(pending)
    try:
        futures = {pool.submit(fly_chunk, *tasks[i]): i for i in pending}
        for future in as_completed(futures):
            index = futures[future]
            try:
                rows = pool.result(future)
            except BrokenProcessPool:
                break
            done(index, rows)
            left.discard(index)
    except BaseException:  # an interrupt: stop the workers now; what was written stays
        stop_pool(pool)
        raise
    stop_pool(pool)
    return sorted(left)


@contextmanager
def dask_client(scheduler: str, workers: int | None):
    """A Dask client: ``"local"`` starts a ``LocalCluster`` of ``workers`` processes on this
    machine (loopback), else the scheduler at the given address; closed (and the cluster with it)
    on leaving."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise InputError("--scheduler needs Dask: pip install 'airshipsim[cluster]'") from None
    cluster = None
    if scheduler == "local":
        try:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None)
        except RuntimeError as exc:  # "Nanny failed to start": its worker process died as it started
            raise InputError(f"--scheduler local: the LocalCluster's workers could not start "
                             f"({str(exc).rstrip('.')}; their errors are above); {MAIN_GUARD}") from None
    try:
        client = Client(cluster if cluster is not None else scheduler, timeout="30s")
    except (OSError, TimeoutError) as exc:
        if cluster is not None:
            cluster.close()
        raise InputError(f"--scheduler {scheduler}: cannot reach the Dask scheduler ({exc})") from None
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _on_dask(tasks, done, scheduler, workers):
    """A Dask cluster (``dask_client``).  Dask reschedules the tasks of a worker that dies."""
    from dask.distributed import as_completed as dask_completed

    with dask_client(scheduler, workers) as client:
        futures = {client.submit(fly_chunk, *task, pure=False, retries=POOL_RESTARTS): i for i, task in tasks.items()}
        for future in dask_completed(futures):
            index = futures[future]
            try:
                rows = future.result()
            except Exception as exc:  # noqa: BLE001 - a chunk whose workers kept dying (KilledWorker)
                rows = [run_row(run, WORKER_DIED, f"{type(exc).__name__}: {exc}") for run in tasks[index][1]]
            done(index, rows)
