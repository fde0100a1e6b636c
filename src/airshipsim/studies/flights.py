"""One sweep run: its scenario flown with its controller, reduced to one row of metrics.

This is what a worker (a local process or a Dask worker) executes: :func:`fly_chunk` over a
chunk of runs.  A run that diverges keeps its metrics up to the divergence and its status; a
run that raises is recorded with status ``error`` and the exception's text; the chunk goes on.
"""

import json
from importlib import import_module
from pathlib import Path

import numpy as np

from airshipsim.control.framework import VARIANTS
from airshipsim.reproduce.metrics import run_metrics
from airshipsim.sim.files import compressed
from airshipsim.sim.scenario import Scenario
from airshipsim.sim.simulate import draw, fly_loop, prepare, simulate, stack_members
from airshipsim.studies.spec import Run, run_scenario
from airshipsim.studies.store import write_durably

ERROR = "error"  # status of a run that raised (its message says what)
CRASHED = "crashed"  # status of a run whose worker process died every time it was flown
_PREPARED = {}  # per worker: (controller, scenario without its seed) -> [Prepared, record of its last flight]
_PREPARED_KEPT = 16


def cell(value):
    """A varied value as a table cell: numbers, strings and booleans as they are, lists as JSON."""
    return json.dumps(value) if isinstance(value, (list, dict, tuple)) else value


def run_row(run: Run, status: str, message: str) -> dict:
    """The row of ``run`` before its metrics."""
    return {"run_id": run.run_id, "sample": run.sample, "controller": run.controller,
            **{key: cell(value) for key, value in run.values.items()}, "status": status, "message": message}


def user_law(reference: str):
    """The callable ``law(t, m)`` named ``module:function``."""
    module, _, name = reference.partition(":")
    try:
        return getattr(import_module(module), name)
    except (ImportError, AttributeError) as exc:
        raise ValueError(f"controller {reference!r}: cannot import it ({exc})") from None


def fly(scenario: Scenario, controller: str, reuse: bool = False):
    """The result of one flight: the framework's laws from a prepared loop kept per worker (what
    no seed changes is built once), the baselines and user laws through ``simulate``.  With
    ``reuse`` the flight goes into the record of the last one of the same preparation, so the
    result before it must no longer be needed (the sweep keeps only its metrics)."""
    if controller not in VARIANTS:
        law = controller if ":" not in controller else user_law(controller)
        return simulate(scenario, controller=law)
    unseeded = scenario.model_copy(update={"simulation": scenario.simulation.model_copy(update={"seed": 0})})
    key = (controller, unseeded.model_dump_json())
    if key not in _PREPARED:
        if len(_PREPARED) >= _PREPARED_KEPT:
            _PREPARED.pop(next(iter(_PREPARED)))
        _PREPARED[key] = [prepare(scenario, controller), None]
    kept = _PREPARED[key]  # the preparation and the record of its last flight
    loop = draw(kept[0], scenario.simulation.seed, kept[1] if reuse else None)
    kept[1] = loop.record
    return fly_loop(loop)


def fly_run(base: Scenario, run: Run, reuse: bool = False):
    """One run's row (its values, exit status and message, and every metric of
    :func:`airshipsim.reproduce.metrics.run_metrics`) and its result (None if it raised; with
    ``reuse``, see :func:`fly`, valid until the next run)."""
    try:
        result = fly(run_scenario(base, run), run.controller, reuse)
        row = run_row(run, result.attrs["status"], result.attrs["message"])
        row.update(run_metrics(result, np.asarray(result.attrs["wrench_limits"])))
        return row, result
    except Exception as exc:  # noqa: BLE001 - any failure of one run is recorded, and the sweep goes on
        return run_row(run, ERROR, f"{type(exc).__name__}: {exc}"), None


def fly_chunk(base: Scenario, runs: list[Run], series: Path | None = None) -> list[dict]:
    """The rows of a chunk of runs (a worker's task); with ``series``, the chunk's results are
    also written there (NetCDF, runs on a ``member`` dimension with coordinate ``run_id``; a run
    that raised has none), before the rows are returned."""
    rows, results = [], []
    for run in runs:
        row, result = fly_run(base, run, reuse=series is None)
        rows.append(row)
        if series is not None and result is not None:
            results.append((run.run_id, result))
    if results:
        stacked = stack_members([r for _, r in results], "run_id", [i for i, _ in results])
        write_durably(Path(series), lambda tmp: stacked.to_netcdf(tmp, engine="h5netcdf", encoding=compressed(stacked)))
    return rows

