"""The step API's cost per control period, against the compiled loop's, on positioning-actual.

    python benchmarks/bench_step_api.py

Prints microseconds per step of: the compiled closed loop (the paper's law inside), the step API
with a constant wrench (the loop's own cost from Python), the tutorial's PD compiled with Numba
(run inside the compiled loop), the PID baseline (a ``CompiledLaw``) and the same PD in Python,
through ``airshipsim.simulate(..., controller=law)``; and the ratios to the compiled loop.  Targets: the step
API at most 20 us per step; a compiled user law within 10 % of the built-in one.  Also the first flight of a user's
``CompiledLaw`` (a PD whose gain is a parameter), which compiles its C callback in this process.
"""

import sys
import time
from collections import namedtuple
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_step_api import _gained_pd, pd_law  # noqa: E402

import airshipsim  # noqa: E402
from airshipsim.sim.build import build_loop  # noqa: E402
from airshipsim.sim.scenario import load_scenario  # noqa: E402
from airshipsim.sim.stepper import Simulator  # noqa: E402

HOVER = np.zeros(6)  # N, N m: the empty law's wrench (a constant array, frozen into the compiled law)


def per_step(function, steps, repeats=3):
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best / steps * 1e6


def main():
    scenario = load_scenario("positioning-actual")
    steps = int(round(scenario.simulation.duration / scenario.simulation.dt)) + 1
    loop = build_loop(scenario, "bsmc")
    loop.fly()
    compiled = per_step(loop.fly, steps)
    sim = Simulator(scenario)
    sim.reset()

    def step_api():
        sim.reset()
        status, f = "running", np.zeros(6)
        while status == "running":
            _, status = sim.step(f)

    step_api()
    stepped = per_step(step_api, steps)
    python_law = per_step(lambda: airshipsim.simulate(scenario, controller=pd_law), steps, repeats=1)
    import numba

    pd_compiled = numba.njit(pd_law)
    airshipsim.simulate(scenario, controller=pd_compiled)  # compile it
    user_compiled = per_step(lambda: airshipsim.simulate(scenario, controller=pd_compiled), steps)
    hover = numba.njit(lambda t, m: HOVER)  # the contract's own cost: a law that does nothing, allocates nothing
    airshipsim.simulate(scenario, controller=hover)
    contract = per_step(lambda: airshipsim.simulate(scenario, controller=hover), steps)
    flight = per_step(lambda: airshipsim.simulate(scenario, controller="bsmc"), steps)
    airshipsim.simulate(scenario, controller="pid")  # load its callback
    baseline = per_step(lambda: airshipsim.simulate(scenario, controller="pid"), steps)
    gains = namedtuple("Gains", "gain out")(1.0, np.zeros(6))
    start = time.perf_counter()
    airshipsim.simulate(scenario, controller=airshipsim.CompiledLaw(_gained_pd, gains, "pd"), simulation__duration=1.0)
    first_flight = time.perf_counter() - start
    print(f"positioning-actual, {steps} steps, us per step (best of runs)")
    print(f"compiled loop, paper's law   {compiled:7.2f}")
    print(f"step API, constant wrench    {stepped:7.2f}  ({stepped / compiled:5.1f} x compiled; target <= 20 us)")
    print(f"built-in law, simulate()     {flight:7.2f}  (the run with its set-up and labelled result)")
    print(f"compiled empty law, run      {contract:7.2f}  ({contract / flight:5.2f} x the built-in law's run: the "
          "contract's own cost; target <= 1.10)")
    print(f"compiled user law (PD), run  {user_compiled:7.2f}  ({user_compiled / flight:5.2f} x; the PD allocates "
          "its arrays each step)")
    print(f"PID baseline (CompiledLaw)   {baseline:7.2f}  ({baseline / flight:5.2f} x the built-in law's run)")
    print(f"a CompiledLaw of yours: its first flight (1 s of positioning) {first_flight:.2f} s, compiling its "
          "C callback in this process")
    print(f"Python law (tutorial PD)     {python_law:7.2f}  ({python_law / compiled:5.1f} x compiled)")


if __name__ == "__main__":
    main()
