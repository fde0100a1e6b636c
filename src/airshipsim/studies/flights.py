"""One sweep run: its scenario flown with its controller, reduced to one row of metrics.

This is what a worker (a local process or a Dask worker) executes: ``fly_chunk`` over a
chunk of runs.  A run that diverges keeps its metrics up to the divergence and its status; a
run that raises is recorded with status ``error`` and the exception's text; the chunk goes on.
"""

import json
from pathlib import Path

from airshipsim.control.registry import is_framework_law, law_of
from airshipsim.metrics.run import flown, flown_from_record, run_metrics
from airshipsim.sim.batch import stack_members
from airshipsim.sim.build import draw, prepare
from airshipsim.sim.ending import flight_message
from airshipsim.sim.files import netcdf_bytes
from airshipsim.sim.record import make_record
from airshipsim.sim.result import exit_status
from airshipsim.sim.scenario import Scenario
from airshipsim.sim.simulate import label, sampled
from airshipsim.sim.stepper import fly_drawn, law_name
from airshipsim.studies.spec import Run, run_scenario
from airshipsim.studies.store import write_durably

ERROR = "error"  # status of a run that raised (its message says what)
WORKER_DIED = "worker died"  # status of a run whose worker process died every time it was flown
FAILED = (ERROR, WORKER_DIED)  # the statuses of runs that did not fly to an outcome (a sweep exits 1)
_PREPARED = {}  # per worker: (controller, scenario without its seed) -> Prepared
_PREPARED_KEPT = 16
_RECORDS = {}  # per worker: (steps, diagnostics, actuator mode) -> record of the metrics' fields, flown into again


def cell(value):
    """A varied value as a table cell: numbers, strings and booleans as they are, lists as JSON."""
    return json.dumps(value) if isinstance(value, (list, dict, tuple)) else value


def run_row(run: Run, status: str, message: str) -> dict:
    """The row of ``run`` before its metrics."""
    return {"run_id": run.run_id, "sample": run.sample, "controller": run.controller,
            **{key: cell(value) for key, value in run.values.items()}, "status": status, "message": message}


def fly(scenario: Scenario, controller: str, keep: bool = True):
    """One flight: what its metrics read (``Flown``), its
    status and message, and with ``keep`` its labelled result (else None).  Every law flies from
    a prepared loop kept per worker (what no seed changes is built once; a baseline's or a user's
    law's is that of the gains it records, BSMC's); without ``keep`` into the record of the
    worker's last flight of the same size (whatever its scenario), and the metrics read the record
    itself (no labelled result is built).  A baseline or a user's law (``module:function``) flies
    through the step API's ``Simulator`` started on that loop, with
    its own copy of a ``CompiledLaw``'s parameters: a law's state does not pass from one run to
    the next, whatever runs a worker flew before."""
    if is_framework_law(controller):
        loop = _drawn(scenario, controller, keep)
        done = loop.fly()
        message = flight_message(loop, done)
        status = exit_status(message)
        result = label(loop, done, message) if keep else None
    else:
        scenario = sampled(scenario)
        law = law_of(controller, scenario)
        sim = fly_drawn(_drawn(scenario, "bsmc", keep), law, law_name(law))
        loop, done, (message, status) = sim.loop, sim.k, sim.outcome()
        result = sim.result() if keep else None
    if result is not None:
        return flown(result), status.value, message, result
    run = flown_from_record(loop.scenario, loop.airship, loop.t, loop.wind[:, 0:3], loop.record, done + 1)
    return run, status.value, message, None


def _drawn(scenario: Scenario, controller: str, keep: bool):
    """The loop of ``scenario`` with the gains of ``controller``, drawn from its kept
    preparation; without ``keep`` into the worker's last record of the same size, which holds only
    what the metrics read (``make_record(..., series=False)``: the loop writes nothing else)."""
    prep = _prepared(scenario, controller)
    if keep:
        return draw(prep, scenario.simulation.seed)
    shape = (prep.n, *prep.record_kind())
    if shape not in _RECORDS:
        _RECORDS[shape] = make_record(*shape, series=False)
    return draw(prep, scenario.simulation.seed, _RECORDS[shape])


def _prepared(scenario: Scenario, controller: str):
    """The ``Prepared`` loop of ``scenario`` without its seed, kept per worker."""
    unseeded = scenario.model_copy(update={"simulation": scenario.simulation.model_copy(update={"seed": 0})})
    key = (controller, unseeded.model_dump_json())
    if key not in _PREPARED:
        if len(_PREPARED) >= _PREPARED_KEPT:
            _PREPARED.pop(next(iter(_PREPARED)))
        _PREPARED[key] = prepare(scenario, controller)
    return _PREPARED[key]


def fly_run(base: Scenario, run: Run, keep: bool = True):
    """One run's row (its values, exit status and message, and every metric of
    ``airshipsim.metrics.run.run_metrics``) and, with ``keep``, its labelled result
    (None without, or if it raised)."""
    try:
        flight, status, message, result = fly(run_scenario(base, run), run.controller, keep)
        row = run_row(run, status, message)
        row.update(run_metrics(flight, flight.wrench_limits))
        return row, result
    except Exception as exc:  # noqa: BLE001 - any failure of one run is recorded, and the sweep goes on
        return run_row(run, ERROR, f"{type(exc).__name__}: {exc}"), None


def fly_chunk(base: Scenario, runs: list[Run], series: Path | None = None) -> list[dict]:
    """The rows of a chunk of runs (a worker's task); with ``series``, the chunk's results are
    also written there (NetCDF, runs on a ``member`` dimension with coordinate ``run_id``; a run
    that raised has none), before the rows are returned."""
    rows, results = [], []
    for run in runs:
        row, result = fly_run(base, run, keep=series is not None)
        rows.append(row)
        if series is not None and result is not None:
            results.append((run.run_id, result))
    if results:
        stacked = stack_members([r for _, r in results], "run_id", [i for i, _ in results])
        data = netcdf_bytes(stacked)
        write_durably(Path(series), lambda tmp: tmp.write_bytes(data))
    return rows

