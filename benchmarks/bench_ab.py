"""A change's speed against an earlier commit, measured where a shared machine's load cannot bias it:
both versions flown in one process, in alternation, and judged by the paired ratio.

    python benchmarks/bench_ab.py [COMMIT] [--pairs 60]

Extracts the package of ``COMMIT`` (default ``HEAD~1``; needs git and the repository) into a
temporary folder as ``airshipsim_ab`` (its imports renamed; its compiled code cached apart, a
first run compiles it, one to two minutes), then times the 3-D mission's closed loop
(``Loop.fly``, no diagnostics) and the open-loop plant (``bench_plant.py``'s 300 s) of both
versions one after the other, ``--pairs`` times each.  Prints the best and median times and the
median and quartiles of the ratio new / old over the pairs: a neighbour's load that moves single
timings by a third moves both members of a pair alike.  On 2026-12-20, the plant's wrench terms
summed as numbers against ``7663cb5``: medians 0.93 to 0.98 for the open loop in eight runs, 0.80
to 1.04 for the closed loop (0.96 the median of seven), whose ratio moves from one process to the
next with where each version's compiled code lands.
"""

import argparse
import importlib
import importlib.util
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPOSITORY = Path(__file__).resolve().parents[1]
RENAMED = "airshipsim_ab"


def extract(commit: str, folder: Path) -> None:
    """The package of ``commit`` as ``folder/airshipsim_ab``, every import of ``airshipsim`` and its
    bundled data (airships, scenarios, sweeps) renamed, so that it flies its own."""
    done = subprocess.run(["git", "-C", str(REPOSITORY), "archive", commit, "src/airshipsim"], capture_output=True)
    if done.returncode != 0:
        sys.exit(f"bench_ab.py: cannot extract the package of commit {commit!r} from {REPOSITORY}: "
                 f"{done.stderr.decode().strip()}")
    archive = done.stdout
    subprocess.run(["tar", "-x", "-C", str(folder)], input=archive, check=True)
    package = folder / RENAMED
    (folder / "src" / "airshipsim").rename(package)
    for path in package.rglob("*.py"):
        text = path.read_text()
        text = re.sub(r"\bairshipsim\.", f"{RENAMED}.", text)
        text = re.sub(r"\bfrom airshipsim import\b", f"from {RENAMED} import", text)
        text = text.replace('resources.files("airshipsim")', f'resources.files("{RENAMED}")')  # its own data files
        path.write_text(text)


def flights(package: str) -> tuple:
    """The closed loop's and the open loop's flights of ``package``, each compiled and flown once."""
    scenario = importlib.import_module(f"{package}.sim.scenario")
    build = importlib.util.find_spec(f"{package}.sim.build") and importlib.import_module(f"{package}.sim.build")
    build = build or importlib.import_module(f"{package}.sim.simulate")  # a commit before the build had its module
    open_loop = importlib.import_module(f"{package}.sim.open_loop")
    airship = importlib.import_module(f"{package}.model.airship").load_airship()
    loop = build.build_loop(scenario.load_scenario("mission-3d", {"simulation.diagnostics": False}), "bsmc")
    n = 30000
    forces = np.zeros((n, 6))
    forces[:, 0] = 20.0
    forces[:, 5] = 2.0 * np.sin(np.arange(n) * 0.01 * 0.1)
    X0 = open_loop.initial_state(ground_velocity_ned=(5.0, 0.0, 0.0))

    def plant():
        open_loop.fly(X0, forces, airship=airship)

    loop.fly()
    plant()
    return loop.fly, plant


def paired(old, new, pairs: int) -> tuple:
    """Milliseconds of ``old`` and ``new`` flown one after the other ``pairs`` times, which one
    first alternating (the second of a pair finds the caches as the first left them)."""
    times = np.empty((pairs, 2))
    for i in range(pairs):
        for j in ((0, 1) if i % 2 == 0 else (1, 0)):
            start = time.perf_counter()
            (old, new)[j]()
            times[i, j] = 1e3 * (time.perf_counter() - start)
    return times[:, 0], times[:, 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("commit", nargs="?", default="HEAD~1")
    parser.add_argument("--pairs", type=int, default=60)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        extract(args.commit, Path(tmp))
        sys.path.insert(0, tmp)
        old_flights, new_flights = flights(RENAMED), flights("airshipsim")
        for name, old, new in zip(("closed loop, mission-3d", "open-loop plant, 300 s"), old_flights, new_flights):
            old_ms, new_ms = paired(old, new, args.pairs)
            ratio = new_ms / old_ms
            print(f"{name}: {args.commit} best {old_ms.min():.2f} ms, median {np.median(old_ms):.2f}; this tree best "
                  f"{new_ms.min():.2f} ms, median {np.median(new_ms):.2f}; new / old over {args.pairs} pairs: median "
                  f"{np.median(ratio):.3f} (quartiles {np.percentile(ratio, 25):.3f} to {np.percentile(ratio, 75):.3f})")


if __name__ == "__main__":
    main()
