"""Closed-loop speed: the whole loop (sensors, estimator, law, lag, plant RK4) on mission-3d in the
actual configuration, beside the open-loop plant and JSBSim's ZLT-NT stepped in the same run.

Target: at most 3 us per closed-loop step, i.e. a 350 s mission in about 0.1 s once compiled; and
``airshipsim.simulate`` end to end at least 10 times faster than JSBSim's open loop for the same
simulated time.  Also prints that call's page faults and what its preparation alone costs
(``sim/simulate.py::prepare``, the 3-D reference and the forming filters built anew).

    pip install ".[bench]" && python benchmarks/bench_closed_loop.py [--keep-freed-memory]

With ``--keep-freed-memory`` this process keeps the memory its runs free for the next ones, as the
``airshipsim`` command and the pools' workers do (``airshipsim.memory``).
"""

import argparse
import resource
import time

from bench_plant import airshipsim_seconds, best_of, jsbsim_seconds

import airshipsim
from airshipsim.memory import keep_freed_memory
from airshipsim.sim.build import build_loop
from airshipsim.sim.scenario import load_scenario


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep-freed-memory", action="store_true", help="as the airshipsim command does")
    kept = parser.parse_args().keep_freed_memory and keep_freed_memory()
    lean = build_loop(load_scenario("mission-3d", {"simulation.diagnostics": False}), "bsmc")
    lean.fly()
    lean_s = best_of(5, lean.fly)
    scenario = load_scenario("mission-3d")
    start = time.perf_counter()
    loop = build_loop(scenario, "bsmc")
    build = time.perf_counter() - start
    start = time.perf_counter()
    loop.fly()
    first = time.perf_counter() - start
    steps = len(loop.t) - 1
    seconds = best_of(5, loop.fly)
    simulated = scenario.simulation.duration
    print(f"mission-3d ({simulated:.0f} s, actual, bsmc): inputs built in {build:.3f} s; first flight "
          f"(compile or cache load) {first:.2f} s")
    print(f"closed loop (sensors, estimator, law, lag, plant): {steps} steps in {lean_s:.4f} s = "
          f"{lean_s / steps * 1e6:.2f} us/step, {lean_s / simulated * 350:.3f} s per 350 s of mission")
    print(f"with the Lyapunov diagnostics (the default): {seconds / steps * 1e6:.2f} us/step")
    open_loop, n_open, _ = airshipsim_seconds()
    print(f"open-loop plant: {open_loop / n_open * 1e6:.2f} us/step; closed loop / open loop: "
          f"{seconds / steps / (open_loop / n_open):.2f}")
    try:
        jsb, m = jsbsim_seconds()
    except ImportError:
        print("JSBSim not installed: pip install '.[bench]'")
        return
    per_sim_s = jsb / 300.0
    print(f"JSBSim ZLT-NT open loop: {jsb / m * 1e6:.2f} us/step; JSBSim / airshipsim closed loop per simulated "
          f"second: {per_sim_s / (seconds / simulated):.1f}x")
    from airshipsim.guidance.mission import _mission_path, mission_3d
    from airshipsim.sim.build import _forming_filters, prepare
    from airshipsim.sim.scenario import resolve_scenario

    def cleared():  # as in a first call: the 3-D reference and the gusts' forming filters built anew
        mission_3d.cache_clear()
        _mission_path.cache_clear()
        _forming_filters.cache_clear()

    def fresh():
        cleared()
        airshipsim.simulate("mission-3d", controller="bsmc", config="actual")

    end_to_end = best_of(3, fresh)
    faulted = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    fresh()
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faulted
    actual = resolve_scenario("mission-3d", "actual")
    preparation = best_of(3, lambda: (cleared(), prepare(actual, "bsmc")))  # after: it warms the heap
    again = best_of(3, lambda: airshipsim.simulate("mission-3d", controller="bsmc", config="actual"))
    jsb_same = per_sim_s * simulated
    print(f"airshipsim.simulate('mission-3d', 'bsmc', 'actual') end to end (scenario, reference, inputs, flight, "
          f"labelled result; freed memory {'kept' if kept else 'given back, as by default'}): {end_to_end:.3f} s "
          f"for {simulated:.0f} s ({again:.3f} s called again, the reference and filters kept); JSBSim's open loop "
          f"for the same simulated time {jsb_same:.3f} s: {jsb_same / end_to_end:.1f}x faster "
          f"({jsb_same / again:.1f}x called again; target >= 10x); {faults} page faults a fresh call; "
          f"its preparation alone (airship, gains, reference, actuation, forming filters) {preparation * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
