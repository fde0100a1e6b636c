"""A command's start-up: the CLI's shortest flight against Python importing NumPy, in one run.

    python benchmarks/bench_startup.py [--pairs 5]

Times, in alternation ``--pairs`` times (a neighbour's load moves both members of a pair alike),
``airshipsim simulate positioning-ideal --set simulation.duration=1 --out FILE`` and
``python -c "import numpy"`` as whole processes, and prints their medians and the median ratio.
Then it splits one such run into its parts, measured inside one fresh process: importing the
command line, importing the simulation (Numba and the compiled core's modules), reading the
scenario, the first flight (loading the compiled code from the cache, then 1 s of flight), and
labelling and writing the result.  docs/benchmarks.md quotes it.
"""

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

PARTS = """
import time
start = time.perf_counter()
import airshipsim.cli
marks = [("import the command line", time.perf_counter())]
import airshipsim.sim.simulate as simulate
marks.append(("import the simulation (Numba, the core's modules)", time.perf_counter()))
scenario = simulate.resolve_scenario("positioning-ideal", overrides={"simulation__duration": 1.0})
marks.append(("read and validate the scenario", time.perf_counter()))
loop = simulate.build_loop(scenario, "bsmc")
marks.append(("prepare and draw the loop", time.perf_counter()))
done = loop.fly()
marks.append(("first flight: load the compiled code, fly 1 s", time.perf_counter()))
from airshipsim.sim.ending import flight_message
result = simulate.label(loop, done, flight_message(loop, done))
marks.append(("label the result", time.perf_counter()))
from airshipsim.sim.files import save_result
save_result(result, OUT)
marks.append(("write the NetCDF file", time.perf_counter()))
last = start
for name, t in marks:
    print(f"{name}\\t{t - last:.3f}")
    last = t
"""


def wall(command) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=5)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        out = str(Path(folder) / "start.nc")
        cli = [sys.executable, "-m", "airshipsim", "simulate", "positioning-ideal", "--set",
               "simulation.duration=1", "--out", out]
        numpy = [sys.executable, "-c", "import numpy"]
        wall(cli)  # the compiled core in the cache (a first run compiles it)
        pairs = [(wall(cli), wall(numpy)) for _ in range(args.pairs)]
        cli_s, numpy_s = np.array(pairs).T
        print(f"airshipsim simulate (1 s flight): median {np.median(cli_s):.2f} s (best {cli_s.min():.2f}); "
              f"python -c 'import numpy': median {np.median(numpy_s):.3f} s; "
              f"ratio {np.median(cli_s / numpy_s):.1f} over {args.pairs} pairs")
        parts = subprocess.run([sys.executable, "-c", PARTS.replace("OUT", repr(out))], check=True,
                               capture_output=True, text=True).stdout
        print("one fresh process, part by part (s):")
        for line in parts.strip().splitlines():
            name, seconds = line.split("\t")
            print(f"  {float(seconds):6.3f}  {name}")


if __name__ == "__main__":
    main()
