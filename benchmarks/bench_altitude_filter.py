"""The altitude filter against dead reckoning, over seeds: the numbers of docs/control.md.

    python benchmarks/bench_altitude_filter.py [--seeds 20] [--scenario positioning-actual]

Flies the scenario (actual configuration, 60 s, BSMC) with a barometer of the default table,
once dead-reckoned and once with ``estimator.navigation = "gps-barometer"``, per seed, and prints
the RMS of the law's Down error (``eta_hat`` minus the true ``D``) and of the altitude tracking
error after 30 s (``D - D_ref``): their means over the seeds and the range of the ratio.
"""

import argparse

import numpy as np

import airshipsim


def rms(values) -> float:
    return float(np.sqrt(np.mean(np.square(values))))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--scenario", default="positioning-actual")
    args = parser.parse_args()
    rows = []
    for seed in range(1, args.seeds + 1):
        options = dict(config="actual", simulation__duration=60.0, seed=seed, sensors__barometer__rate=20.0)
        row = []
        for navigation in ("dead-reckoning", "gps-barometer"):
            ds = airshipsim.simulate(args.scenario, **options, estimator__navigation=navigation)
            late = ds.time.values >= 30.0
            row += [rms(ds.eta_hat.sel(eta="D").values - ds.D.values), rms((ds.D - ds.D_ref).values[late])]
        rows.append(row)
    rows = np.array(rows)
    ratio = rows[:, 2] / rows[:, 0]
    print(f"{args.scenario}, seeds 1 to {args.seeds}: the law's Down error {rows[:, 0].mean():.3f} m dead-reckoned, "
          f"{rows[:, 2].mean():.3f} m with the barometer (ratio {ratio.min():.2f} to {ratio.max():.2f}); altitude "
          f"tracking after 30 s {rows[:, 1].mean():.3f} m and {rows[:, 3].mean():.3f} m")


if __name__ == "__main__":
    main()
