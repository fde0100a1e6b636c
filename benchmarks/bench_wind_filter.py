"""The Kalman wind filter's consistency in the closed loop, over seeds: the table of docs/control.md.

    python benchmarks/bench_wind_filter.py [--seeds 20] [--controller bsmc]

Per scenario of the actual configuration: the normalised innovations of the first (North) update
at each GPS fix after the first 5 s, pooled over seeds 1 to ``--seeds``
(:mod:`airshipsim.analysis.consistency`): their count, the mean NIS with its 99 % chi-square
interval, and the autocorrelation at lags 1 to 3 with the 99 % whiteness bound.  ``windshift``
twice: whole, and without the 10 s after its shift (a step of the mean wind, which the filter's
random walk does not model).  Takes about five minutes at 20 seeds (the 3-D mission's flights
dominate).
"""

import argparse

import airshipsim
from airshipsim.analysis.consistency import innovation_consistency, normalised_innovations

SCENARIOS = ("positioning-actual", "velocity-tracking", "windshift", "mission-3d")
AFTER_SHIFT = 10.0  # s after the wind shift left out of the second windshift row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--controller", default="bsmc")
    args = parser.parse_args()
    print("| scenario | innovations | mean NIS | 99 % interval | lag 1 | lag 2 | lag 3 | whiteness bound |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for scenario in SCENARIOS:
        results = [airshipsim.simulate(scenario, controller=args.controller, seed=seed)
                   for seed in range(1, args.seeds + 1)]
        print_row(scenario, [normalised_innovations(result) for result in results])
        shift = airshipsim.load_scenario(scenario).wind.shift
        if shift is not None:
            window = (shift.time, shift.time + shift.duration + AFTER_SHIFT)
            print_row(f"{scenario}, without {window[0]:g} to {window[1]:g} s",
                      [normalised_innovations(result, exclude=window) for result in results])


def print_row(label: str, runs) -> None:
    check = innovation_consistency(runs)
    low, high = check["nis_interval"]
    lags = " | ".join(f"{check['autocorrelation'][lag]:+.3f}" for lag in (1, 2, 3))
    print(f"| {label} | {check['count']} | {check['mean_nis']:.3f} | {low:.3f} to {high:.3f} | {lags} | "
          f"{check['white_bound']:.3f} |", flush=True)

if __name__ == "__main__":
    main()
