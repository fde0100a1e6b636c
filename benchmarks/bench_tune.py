"""Tuning speed: trials per minute of ``airshipsim tune positioning-actual`` with 8 seeds a trial
on 2 workers, and what the engine (the sampler, the journal, the dispatch to the workers) adds
to the flights' own time.

The flights' own time of a trial is the sum of its flights' times in the workers over the number
of workers (they fly in parallel); the study's time runs from the second trial's start to the
last one's end (the first starts the worker processes), the sampler's asks and the journal's
writes included.  Prints both and their ratio.

    python benchmarks/bench_tune.py [--trials 60] [--workers 2]
"""

import argparse
import tempfile
import time

import pandas as pd

from airshipsim.studies.tune import tune


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=60)
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        tune("positioning-actual", "bsmc", args.trials, list(range(1, 9)), out, workers=args.workers, progress=False,
             say=lambda *_: None)
        total = time.perf_counter() - start
        import optuna
        from optuna.storages import JournalStorage
        from optuna.storages.journal import JournalFileBackend

        study = optuna.load_study(study_name="tune", storage=JournalStorage(JournalFileBackend(f"{out}/journal.log")))
        trials = study.get_trials()[1:]
        table = pd.read_parquet(f"{out}/trials.parquet").iloc[1:]
    span = (trials[-1].datetime_complete - trials[0].datetime_start).total_seconds()
    flights = table.flight_seconds.sum() / args.workers
    print(f"{args.trials} trials of 8 seeds on {args.workers} workers in {total:.1f} s (the first trial starts the "
          f"workers); trials 2 to {args.trials}: {span:.2f} s, {len(trials) / span * 60:.0f} trials per minute")
    print(f"flights' own time {flights:.2f} s ({table.flight_seconds.sum() / (8 * len(trials)) * 1e3:.1f} ms a "
          f"flight), the study's {span:.2f} s: the engine adds {span / flights - 1:.1%} (target: at most 10 %)")


if __name__ == "__main__":
    main()
