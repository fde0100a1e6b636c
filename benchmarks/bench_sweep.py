"""Sweep throughput: runs of mission-3d (actual configuration, BSMC, metrics only, no series) at 1
and 2 workers, their scaling, and the memory against the number of runs.

    python benchmarks/bench_sweep.py [--runs 1000]

Target (issue: Monte Carlo robustness): 1000 runs in at most 30 s on the 2-core machine, at least
1.8 times from 1 to 2 workers, memory flat in the number of runs.  Each run draws its own
turbulence and noise (a sample of the sweep seed); the flight's loop is the same compiled one as
``airshipsim simulate``.
"""

import argparse
import resource
import tempfile
import time
from pathlib import Path

import airshipsim
from airshipsim.studies.spec import Random, SweepSpec
from airshipsim.sim.simulate import run
from airshipsim.sim.scenario import load_scenario


def spec(runs: int) -> SweepSpec:
    return SweepSpec(name="bench", scenario="mission-3d", config="actual", controllers=["bsmc"], seed=1,
                     chunk_size=10, set={"simulation.diagnostics": False}, random=Random(count=runs))


def timed(runs: int, workers: int, folder: Path) -> float:
    start = time.perf_counter()
    table = airshipsim.sweep(spec(runs), out=folder, workers=workers, progress=False, report=False)
    seconds = time.perf_counter() - start
    assert len(table) == runs and (table.status == "completed").all()
    return seconds


def peak_mb(who) -> float:
    return resource.getrusage(who).ru_maxrss / 1024


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    runs = parser.parse_args().runs
    run(load_scenario("mission-3d", {"simulation.duration": 1.0, "mission.partial": True}), "bsmc")  # compile
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        small = timed(max(runs // 10, 1), 1, tmp / "small")
        small_mb = peak_mb(resource.RUSAGE_SELF)
        one = timed(runs, 1, tmp / "one")
        one_mb = peak_mb(resource.RUSAGE_SELF)
        two = timed(runs, 2, tmp / "two")
        two_mb = peak_mb(resource.RUSAGE_CHILDREN)
    steps = runs * (int(round(495.0 / 0.01)) + 1)
    print(f"mission-3d, actual, bsmc: {runs} runs of 495 s (metrics only)")
    print(f"1 worker   {one:7.1f} s   {runs / one:6.2f} runs/s   {steps / one / 1e6:5.2f} M steps/s")
    print(f"2 workers  {two:7.1f} s   {runs / two:6.2f} runs/s   {steps / two / 1e6:5.2f} M steps/s   "
          f"scaling {one / two:4.2f} x (target >= 1.8)")
    print(f"target: {runs} runs in <= {30 * runs / 1000:.0f} s on 2 workers: {'met' if two <= 30 * runs / 1000 else 'not met'}"
          f" ({two / (30 * runs / 1000):.1f} x the target time)")
    print(f"peak memory, 1 worker: {small_mb:.0f} MB after {max(runs // 10, 1)} runs ({small:.1f} s), {one_mb:.0f} MB after "
          f"{runs} more; a worker of the 2-worker pool: {two_mb:.0f} MB")


if __name__ == "__main__":
    main()
