"""Sweep throughput: runs of mission-3d (actual configuration, BSMC, metrics only, no series) at 1
and 2 workers, their scaling, and the memory against the number of runs.

    python benchmarks/bench_sweep.py [--runs 1000] [--repeats 2]

Target (issue: Monte Carlo robustness): 1000 runs in at most 30 s on the 2-core machine, at least
1.8 times from 1 to 2 workers, memory flat in the number of runs.  Each run draws its own
turbulence and noise (a sample of the sweep seed); the flight's loop is the same compiled one as
``airshipsim simulate``.  This process keeps the memory its runs free, as each worker of the pool
does (``airshipsim.memory``), so that one worker here and two in the pool fly alike; a run's parts
and page faults are also printed as they were before it did, and what a new worker's start costs.
The 1- and 2-worker timings are repeated in alternation and the least of each is judged, as
``timeit`` takes it: on a shared machine a neighbour's load moved the 2-worker timing from 25.2
to 37.9 s within two hours of 2026-12-20, and the same flight from 24 to 52 ms.
"""

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import airshipsim
from airshipsim.memory import keep_freed_memory
from airshipsim.sim.scenario import load_scenario
from airshipsim.sim.simulate import run
from airshipsim.studies.spec import Random, SweepSpec


def spec(runs: int) -> SweepSpec:
    return SweepSpec(name="bench", scenario="mission-3d", config="actual", controllers=["bsmc"], seed=1,
                     chunk_size=10, set={"simulation.diagnostics": False}, random=Random(count=runs))


def timed(runs: int, workers: int, folder: Path) -> float:
    start = time.perf_counter()
    table = airshipsim.sweep(spec(runs), out=folder, workers=workers, progress=False, report=False)
    seconds = time.perf_counter() - start
    assert len(table) == runs and (table.status == "completed").all()
    return seconds


def run_parts(runs: int = 10) -> tuple:
    """Median milliseconds of a run's parts in a worker: drawing, flying into a record of only the
    metrics' fields, reading the metrics from it (as ``studies.flights.fly`` does without kept
    series); the flight into a full record, as a labelled run's; and the page faults of a run."""
    import numpy as np

    from airshipsim.metrics.run import flown_from_record, run_metrics
    from airshipsim.sim.build import draw, prepare
    from airshipsim.sim.record import make_record

    scenario = load_scenario("mission-3d", {"config": "actual", "simulation.diagnostics": False})
    prep, parts, faults = prepare(scenario, "bsmc"), [], []
    record, full = make_record(prep.n, *prep.record_kind(), series=False), make_record(prep.n, *prep.record_kind())
    for seed in range(1, runs + 1):
        faulted = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        start = time.perf_counter()
        loop = draw(prep, seed, record)
        drawn = time.perf_counter()
        done = loop.fly()
        flown = time.perf_counter()
        flight = flown_from_record(loop.scenario, loop.airship, loop.t, loop.wind[:, 0:3], record, done + 1)
        run_metrics(flight, flight.wrench_limits)
        metrics = time.perf_counter()
        faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faulted)
        labelled = draw(prep, seed, full)
        again = time.perf_counter()
        labelled.fly()
        parts.append((drawn - start, flown - drawn, metrics - flown, time.perf_counter() - again))
    return (*(1e3 * np.median(parts, axis=0)), np.median(faults))


WORKER_START = """
import json, time
start = time.perf_counter()
from airshipsim.studies.flights import fly
from airshipsim.sim.scenario import load_scenario
from airshipsim.sim.build import prepare
imported = time.perf_counter()
prepare(load_scenario("mission-3d", {"config": "actual", "simulation.diagnostics": False}), "bsmc")
print(json.dumps([imported - start, time.perf_counter() - imported]))
"""


def worker_start() -> tuple[float, float]:
    """Seconds a new process takes, as a pool's worker does, to import what a run needs and to
    prepare its first 3-D mission (the compiled code loaded from the cache, SciPy's signal
    package for the heading reference)."""
    out = subprocess.run([sys.executable, "-c", WORKER_START], capture_output=True, text=True, check=True).stdout
    return tuple(json.loads(out))


def listed(seconds) -> str:
    return ", ".join(f"{t:.1f}" for t in seconds)


def peak_mb(who) -> float:
    return resource.getrusage(who).ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=2, help="timings at 1 and at 2 workers, in alternation "
                        "(the least of each is judged)")
    args = parser.parse_args()
    runs, repeats = args.runs, max(args.repeats, 1)
    run(load_scenario("mission-3d", {"simulation.duration": 1.0, "mission.partial": True}), "bsmc")  # compile
    given_back = run_parts()  # as glibc does by default, before this process is set as a worker
    kept = keep_freed_memory()
    ones, twos = [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        small = timed(max(runs // 10, 1), 1, tmp / "small")
        small_mb = peak_mb(resource.RUSAGE_SELF)
        for repeat in range(repeats):
            ones.append(timed(runs, 1, tmp / f"one-{repeat}"))
            twos.append(timed(runs, 2, tmp / f"two-{repeat}"))
        one_mb = peak_mb(resource.RUSAGE_SELF)
        two_mb = peak_mb(resource.RUSAGE_CHILDREN)
    one, two = min(ones), min(twos)
    steps = runs * (int(round(495.0 / 0.01)) + 1)
    print(f"mission-3d, actual, bsmc: {runs} runs of 495 s (metrics only), the least of {repeats} timings "
          f"in alternation")
    print(f"1 worker   {one:7.1f} s   {runs / one:6.2f} runs/s   {steps / one / 1e6:5.2f} M steps/s   (timings {listed(ones)} s)")
    print(f"2 workers  {two:7.1f} s   {runs / two:6.2f} runs/s   {steps / two / 1e6:5.2f} M steps/s   "
          f"scaling {one / two:4.2f} x (target >= 1.8)   (timings {listed(twos)} s)")
    print(f"target: {runs} runs in <= {30 * runs / 1000:.0f} s on 2 workers: {'met' if two <= 30 * runs / 1000 else 'not met'}"
          f" ({two / (30 * runs / 1000):.1f} x the target time)")
    for memory, parts in (("kept, as in a worker" if kept else "given back: no glibc mallopt", run_parts()),
                          ("given back, as by default", given_back)):
        draw_ms, fly_ms, metrics_ms, full_ms, faults = parts
        print(f"a run (median of 10), freed memory {memory}: draw {draw_ms:.1f} ms, flight {fly_ms:.1f} ms (into a "
              f"record of the metrics' fields; {full_ms:.1f} ms into a full one), metrics from the record "
              f"{metrics_ms:.1f} ms; {faults:.0f} page faults")
    imported_s, prepared_s = worker_start()
    print(f"a worker's start: imports {imported_s:.2f} s, first preparation of the 3-D mission {prepared_s:.2f} s")
    print(f"peak memory, 1 worker: {small_mb:.0f} MB after {max(runs // 10, 1)} runs ({small:.1f} s), {one_mb:.0f} MB after "
          f"{repeats * runs} more; a worker of the 2-worker pool: {two_mb:.0f} MB")


if __name__ == "__main__":
    main()
