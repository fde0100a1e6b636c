"""The 3-D mission over many turbulence seeds: median and worst RMS distance to the path.

    python benchmarks/bench_mission_seeds.py [--seeds 40] [--heading path|crab|least-crab]
        [--saturation attitude-priority|per-axis] [--workers N]

For each controller (BS, SMC, BSMC) it flies ``mission-3d`` in the actual configuration once per
seed (the same realisation for every controller within a seed) and prints the median, the 90th
percentile and the worst RMS distance (m) to the reference path (the nearest point of the whole
sampled path, in 3-D), the number of seeds above 20 m, and the seconds Fy and Mx spend saturated.
The bundled seed is one draw among them: docs/results.md quotes this table, not one seed.
"""

import argparse
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

CONTROLLERS = ("bs", "smc", "bsmc")


def fly(job):
    """RMS distance to the path (m) and seconds of saturated Fy and Mx of one run."""
    import airshipsim
    from airshipsim.reproduce.metrics import distance_to_path

    controller, seed, heading, saturation = job
    overrides = {"mission__heading": heading} if heading else {}
    overrides["actuation__saturation"] = saturation
    ds = airshipsim.simulate("mission-3d", controller=controller, config="actual", seed=seed, **overrides)
    distance = distance_to_path(ds)
    limits = np.asarray(ds.attrs["wrench_limits"])
    dt = float(ds.time.values[1] - ds.time.values[0])
    saturated = (np.abs(ds.force.values) >= 0.999 * limits).sum(axis=0) * dt
    return float(np.sqrt(np.mean(distance**2))), float(saturated[1]), float(saturated[3]), ds.attrs["status"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=40)
    parser.add_argument("--heading", choices=("path", "crab", "least-crab"), default=None,
                        help="default: the scenario's own (least-crab)")
    parser.add_argument("--saturation", choices=("attitude-priority", "per-axis"), default="attitude-priority")
    parser.add_argument("--workers", type=int, default=os.cpu_count())
    args = parser.parse_args()
    jobs = [(c, seed, args.heading, args.saturation) for c in CONTROLLERS for seed in range(1, args.seeds + 1)]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(fly, jobs))
    print(f"mission-3d, actual configuration, heading '{args.heading or 'least-crab (scenario)'}', "
          f"saturation '{args.saturation}', seeds 1..{args.seeds}")
    print(f"{'controller':10s} {'median':>8s} {'p90':>8s} {'worst':>8s} {'>20 m':>6s} {'Fy sat s':>9s} {'Mx sat s':>9s}"
          " diverged")
    for i, controller in enumerate(CONTROLLERS):
        rows = results[i * args.seeds:(i + 1) * args.seeds]
        rms = np.array([r[0] for r in rows])
        fy, mx = np.median([r[1] for r in rows]), np.median([r[2] for r in rows])
        diverged = sum(r[3] != "completed" for r in rows)
        print(f"{controller:10s} {np.median(rms):8.2f} {np.percentile(rms, 90):8.2f} {rms.max():8.2f} "
              f"{int((rms > 20).sum()):6d} {fy:9.1f} {mx:9.1f} {diverged:8d}")


if __name__ == "__main__":
    main()
