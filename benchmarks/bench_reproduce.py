"""The cost of the full reproduction and its split: compilation, flights, statistics, figures.

    python benchmarks/bench_reproduce.py [--seeds 40] [--workers N] [--out DIR]

Runs ``airshipsim reproduce`` in-process (once compiled, the target is at most 4 minutes on 2
cores with 40 seeds) and prints each phase's seconds and its share of the total.
"""

import argparse
import tempfile
from pathlib import Path

from airshipsim.reproduce.main import DEFAULT_SEEDS, reproduce


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=DEFAULT_SEEDS)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--out", default=None, help="output folder (default: a temporary one)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        result = reproduce(Path(args.out or tmp), workers=args.workers, seeds=args.seeds, progress=False)
    phases = {name: result[f"{name}_s"] for name in ("compile", "flights", "statistics", "figures")}
    total = sum(phases.values())
    print(f"airshipsim reproduce, {args.seeds} seeds")
    for name, seconds in phases.items():
        print(f"{name:11s} {seconds:7.1f} s  {seconds / total:5.1%}")
    print(f"{'total':11s} {total:7.1f} s  (target after compilation: 240 s; ratio {total / 240:.2f})")


if __name__ == "__main__":
    main()
