"""The first flight on a fresh machine and every one after: ``airshipsim simulate`` cold and warm.

    python benchmarks/bench_first_flight.py [--scenario positioning-ideal] [--warm 3]

Runs ``airshipsim simulate SCENARIO --out FILE`` as a whole process with an empty compiled-code
cache (``AIRSHIPSIM_CACHE_DIR`` pointed at a new folder: the first run on a fresh machine, which
compiles the simulation core), then ``--warm`` times with that cache filled, and prints the cold
time, the warm median, their ratio, and the compile progress the cold run reported (functions
compiled, seconds).  docs/benchmarks.md quotes it.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def timed(command, env) -> tuple[float, str]:
    start = time.perf_counter()
    run = subprocess.run(command, check=True, capture_output=True, text=True, env=env)
    return time.perf_counter() - start, run.stderr


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="positioning-ideal")
    parser.add_argument("--warm", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        env = {**os.environ, "AIRSHIPSIM_CACHE_DIR": str(Path(folder) / "cache")}
        env.pop("NUMBA_CACHE_DIR", None)
        command = [sys.executable, "-m", "airshipsim", "simulate", args.scenario, "--out", str(Path(folder) / "r.nc")]
        cold, progress = timed(command, env)
        warm = [timed(command, env)[0] for _ in range(args.warm)]
    compiled = [line for line in progress.splitlines() if "compiled " in line and " function" in line]
    print(f"airshipsim simulate {args.scenario}: cold (empty cache) {cold:.1f} s, warm median {np.median(warm):.2f} s "
          f"over {args.warm}, ratio {cold / np.median(warm):.0f}")
    print(f"  the cold run said: {compiled[-1].removeprefix('airshipsim: ') if compiled else '(no compile line)'}")


if __name__ == "__main__":
    main()
