"""Open-loop plant speed: airshipsim's compiled RK4 against JSBSim's bundled ZLT-NT airship.

Flies 300 s of simulated time in this one process: airshipsim at 0.01 s RK4 steps, JSBSim at
its default 120 Hz, and prints microseconds per step, seconds per simulated second and the ratio
(target: at most 2 us per RK4 step, at least 5 times faster than JSBSim per simulated second).

    pip install ".[bench]" && python benchmarks/bench_plant.py
"""

import time

import numpy as np

from airshipsim.model.airship import load_airship
from airshipsim.sim.open_loop import fly, initial_state

SIMULATED_S = 300.0
DT = 0.01


def best_of(repeats, function):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def airshipsim_seconds():
    airship = load_airship()
    n = int(round(SIMULATED_S / DT))
    forces = np.zeros((n, 6))
    forces[:, 0] = 20.0
    forces[:, 5] = 2.0 * np.sin(np.arange(n) * DT * 0.1)
    X0 = initial_state(ground_velocity_ned=(5.0, 0.0, 0.0))
    start = time.perf_counter()
    fly(X0, forces[:10], airship=airship)  # compile or load the cache
    first = time.perf_counter() - start
    return best_of(5, lambda: fly(X0, forces, airship=airship)), n, first


def jsbsim_seconds():
    import jsbsim

    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.load_model("ZLT-NT")
    fdm["ic/h-sl-ft"] = 1500.0
    fdm["ic/vt-kts"] = 20.0
    fdm.run_ic()
    steps = int(round(SIMULATED_S / fdm.get_delta_t()))

    def run():
        for _ in range(steps):
            fdm.run()

    return best_of(3, run), steps


def main():
    ours, n, first = airshipsim_seconds()
    print(f"airshipsim first call (compile or cache load): {first:.2f} s")
    print(f"airshipsim: {n} RK4 steps of {DT} s in {ours:.4f} s = {ours / n * 1e6:.2f} us/step, "
          f"{ours / SIMULATED_S * 1e3:.3f} ms per simulated second")
    try:
        theirs, m = jsbsim_seconds()
    except ImportError:
        print("JSBSim not installed: pip install '.[bench]'")
        return
    print(f"JSBSim ZLT-NT: {m} steps in {theirs:.4f} s = {theirs / m * 1e6:.2f} us/step, "
          f"{theirs / SIMULATED_S * 1e3:.3f} ms per simulated second")
    print(f"ratio (JSBSim / airshipsim per simulated second): {theirs / ours:.1f}x")


if __name__ == "__main__":
    main()
