"""``airshipsim reproduce``: every figure, metric and claim of section IV from one command."""

import csv
import time
from pathlib import Path

from airshipsim.model.airship import load_airship
from airshipsim.plots.figures import save_all
from airshipsim.plots.report import write_report
from airshipsim.reproduce.cases import all_cases
from airshipsim.reproduce.claims import evaluate
from airshipsim.reproduce.metrics import run_metrics
from airshipsim.reproduce.runner import compile_once, run_all


def _write_csv(path: Path, rows: list[dict]):
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)


def reproduce(out: Path, quick: bool = False, workers: int | None = None, progress: bool = True,
              seed: int | None = None) -> dict:
    """Run every case, then write figures, metrics.csv, claims.csv and report.html into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    compile_s = compile_once()
    start = time.perf_counter()
    cases = all_cases(quick, seed)
    runs = run_all(cases, out, workers, progress)
    simulate_s = time.perf_counter() - start
    limits = load_airship().plant().wrench_max
    metrics = {name: run_metrics(ds, limits) for name, ds in runs.items()}
    by_case = {c.name: c for c in cases}
    metric_rows = [{"case": name, "scenario": by_case[name].scenario, "controller": by_case[name].controller,
                    "variant": by_case[name].label, **row} for name, row in metrics.items()]
    _write_csv(out / "metrics.csv", metric_rows)
    verdicts = evaluate(runs, metrics)
    claim_rows = [v.row() for v in verdicts]
    _write_csv(out / "claims.csv", claim_rows)
    figures = save_all(runs, out / "figures")
    total_s = time.perf_counter() - start
    seeds = f", seed {seed} for every scenario" if seed is not None else ""
    summary = (f"{len(cases)} simulations{' (quick: shortened runs)' if quick else ''}{seeds}; compilation or cache load "
               f"{compile_s:.1f} s, simulations {simulate_s:.1f} s, everything after compilation {total_s:.1f} s.")
    write_report(out / "report.html", figures, metric_rows, claim_rows, summary)
    holds = sum(v.holds for v in verdicts)
    return {"claims_hold": holds, "claims": len(verdicts), "compile_s": compile_s, "simulate_s": simulate_s,
            "total_s": total_s, "summary": summary, "verdicts": verdicts}
