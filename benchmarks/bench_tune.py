"""Tuning speed: trials per minute of ``airshipsim tune positioning-actual`` with 8 seeds a trial
on 2 workers, and what the engine (the sampler, the journal, the dispatch to the workers) adds
to the flights' own time.

The flights' own time of a trial is the sum of its flights' times in the workers over the number
of workers (they fly in parallel).  The study's time is its steady state: from the completion of
the trial that fills the pipeline (the first ones are proposed before the worker processes have
started) to the last completion, the sampler's proposals and the journal's writes included, over
the trials completed in between.  Prints both and their ratio.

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
        trials = study.get_trials()
        table = pd.read_parquet(f"{out}/trials.parquet")
    from airshipsim.studies.tune import PIPELINE

    first = PIPELINE - 1  # the last trial proposed before the workers started
    span = (trials[-1].datetime_complete - trials[first].datetime_complete).total_seconds()
    steady = table.iloc[first + 1:]
    flights = steady.flight_seconds.sum() / args.workers
    print(f"{args.trials} trials of 8 seeds on {args.workers} workers in {total:.1f} s, outputs and the workers' start "
          f"included; steady state: {len(steady)} trials in {span:.2f} s, {len(steady) / span * 60:.0f} trials per minute")
    print(f"flights' own time {flights:.2f} s ({steady.flight_seconds.sum() / (8 * len(steady)) * 1e3:.1f} ms a "
          f"flight), the study's {span:.2f} s: the engine adds {span / flights - 1:.1%} (target: at most 10 %)")


if __name__ == "__main__":
    main()
