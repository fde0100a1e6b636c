"""The 3-D mission over many turbulence seeds: median and worst RMS distance to the path.

    python benchmarks/bench_mission_seeds.py [--seeds 40] [--heading path|crab|least-crab|auto]
        [--saturation attitude-priority|per-axis] [--mode wrench|actuator|both]
        [--limits paper|actuators] [--scenario mission-3d|positioning-actual] [--workers N]

For each controller (BS, SMC, BSMC) and actuation mode it flies ``mission-3d`` in the actual
configuration once per seed (the same realisation for every controller and mode within a seed)
and prints the median, the 90th percentile and the worst RMS distance (m) to the reference path
(the nearest point of the whole sampled path, in 3-D), the number of seeds above 20 m, the median
seconds the law's Fy and Mx are beyond the paper's limits, and the flights that neither completed
nor touched down (the mission ends on the ground).
``--mode both`` prints wrench and actuator mode side by side; ``--scenario positioning-actual``
flies the positioning instead (its RMS distance to the reference, ``metrics/run.py``).  The
bundled seed is one draw among them: docs/results.md quotes this table, not one seed.
"""

import argparse
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from airshipsim.sim.result import ExitStatus

CONTROLLERS = ("bs", "smc", "bsmc")


def fly(job):
    """RMS distance to the path (m), seconds the law's Fy and Mx are beyond the paper's limits,
    status and message of one run."""
    import airshipsim
    from airshipsim.metrics.run import distance_to_path, run_metrics

    controller, seed, heading, saturation, mode, limits, scenario = job
    overrides = {"mission__heading": heading} if heading else {}
    overrides.update(actuation__saturation=saturation, actuation__mode=mode, actuation__limits=limits)
    ds = airshipsim.simulate(scenario, controller=controller, config="actual", seed=seed, **overrides)
    paper_limits = np.asarray(ds.attrs["wrench_limits"])
    rms = (float(np.sqrt(np.mean(distance_to_path(ds) ** 2))) if scenario == "mission-3d" else
           run_metrics(ds, paper_limits)["rms_distance_m"])
    dt = float(ds.time.values[1] - ds.time.values[0])
    saturated = (np.abs(ds.force_demand.values) > paper_limits).sum(axis=0) * dt
    return rms, float(saturated[1]), float(saturated[3]), ds.attrs["status"], ds.attrs["message"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=40)
    parser.add_argument("--heading", choices=("path", "crab", "least-crab", "auto"), default=None,
                        help="default: the scenario's own (auto: least-crab in wrench mode, crab on the actuators)")
    parser.add_argument("--saturation", choices=("attitude-priority", "per-axis"), default="attitude-priority")
    parser.add_argument("--mode", choices=("wrench", "actuator", "both"), default="wrench")
    parser.add_argument("--limits", choices=("paper", "actuators"), default="paper", help="wrench mode's limits")
    parser.add_argument("--scenario", choices=("mission-3d", "positioning-actual"), default="mission-3d")
    parser.add_argument("--workers", type=int, default=os.cpu_count())
    args = parser.parse_args()
    modes = ("wrench", "actuator") if args.mode == "both" else (args.mode,)
    seeds = range(1, args.seeds + 1)
    jobs = [(c, seed, args.heading, args.saturation, mode, args.limits, args.scenario) for mode in modes
            for c in CONTROLLERS for seed in seeds]
    with ProcessPoolExecutor(args.workers) as pool:
        results = list(pool.map(fly, jobs))
    print(f"{args.scenario}, actual configuration, heading '{args.heading or 'auto (scenario)'}', "
          f"saturation '{args.saturation}', wrench limits '{args.limits}', seeds 1..{args.seeds}")
    print(f"{'mode':9s} {'controller':10s} {'median':>8s} {'p90':>8s} {'worst':>8s} {'>20 m':>6s} {'Fy > 30 s':>9s} "
          f"{'Mx > 10 s':>9s} not flown")
    for m, mode in enumerate(modes):
        for i, controller in enumerate(CONTROLLERS):
            start = (m * len(CONTROLLERS) + i) * args.seeds
            rows = results[start:start + args.seeds]
            rms = np.array([r[0] for r in rows])
            fy, mx = np.median([r[1] for r in rows]), np.median([r[2] for r in rows])
            failed = sum(not ExitStatus(r[3]).flown for r in rows)
            print(f"{mode:9s} {controller:10s} {np.median(rms):8.2f} {np.percentile(rms, 90):8.2f} {rms.max():8.2f} "
                  f"{int((rms > 20).sum()):6d} {fy:9.1f} {mx:9.1f} {failed:8d}")
    for job, row in zip(jobs, results):
        if not ExitStatus(row[3]).flown:
            print(f"not flown: {job[4]} {job[0]} seed {job[1]}: {row[4]}")


if __name__ == "__main__":
    main()
