"""``airshipsim reproduce``: every figure, metric and claim of section IV from one command.

Every turbulent case flies over ``seeds`` seeds (the same seed for every controller) and once
calm; the deterministic cases fly once.  The figures draw the median seed of each turbulent group
(the seed whose mean RMS distance to the reference over the controllers is the median).
"""

import csv
import time
from pathlib import Path

import numpy as np

from airshipsim.plots.figures import save_all
from airshipsim.plots.report import write_report
from airshipsim.reproduce.cases import CONTROLLERS, DETERMINISTIC, Draw, all_cases, draw_cases, turbulent_groups
from airshipsim.reproduce.claims import CLAIMS
from airshipsim.reproduce.runner import compile_once, fly_draws, load_runs
from airshipsim.reproduce.statistics import claim_row

DEFAULT_SEEDS = 40
QUICK_SEEDS = 3


def _write_csv(path: Path, rows: list[dict]):
    partial = path.with_suffix(".partial")
    with open(partial, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    partial.replace(path)


def median_seed(results: dict, group: str, seeds: list[int]) -> int:
    """The seed whose mean RMS distance to the reference over the controllers is the (lower) median."""
    score = {s: np.mean([results[Draw(group, s)]["metrics"][f"{group}-{c}"]["rms_distance_m"] for c in CONTROLLERS])
             for s in seeds}
    ordered = sorted(seeds, key=lambda s: (score[s], s))
    return ordered[(len(ordered) - 1) // 2]


def claim_rows(results: dict, seeds: list[int]) -> list[dict]:
    rows = []
    for claim in sorted(CLAIMS, key=lambda c: c.id):
        if claim.group == DETERMINISTIC:
            rows.append(claim_row(claim, [results[Draw(DETERMINISTIC, figure=True)]["claims"][claim.id][1]], None))
        else:
            draws = [results[Draw(claim.group, s)]["claims"][claim.id][1] for s in seeds]
            rows.append(claim_row(claim, draws, results[Draw(claim.group, calm=True)]["claims"][claim.id][1]))
    return rows


def metric_rows(results: dict, cases: list) -> list[dict]:
    """One row per case and draw; a median-seed figure draw adds only the extra controller's rows."""
    by_name = {c.name: c for c in cases}
    rows = []
    for draw, result in results.items():
        seen = results[Draw(draw.group, draw.seed)]["metrics"] if draw.figure and draw.seed is not None else {}
        rows += [{"case": name, "draw": draw.label, "scenario": by_name[name].scenario,
                  "controller": by_name[name].controller, "variant": by_name[name].label, **row}
                 for name, row in result["metrics"].items() if name not in seen]
    return rows


def reproduce(out: Path, quick: bool = False, workers: int | None = None, progress: bool = True,
              seeds: int | None = None, say=print) -> dict:
    """Run every draw, then write figures, metrics.csv, claims.csv and report.html into ``out``."""
    out = Path(out)
    runs_dir = out / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    for stale in runs_dir.glob("*.nc"):
        stale.unlink()
    say("compiling the simulation kernels (a minute or two the first time; then loaded from the cache)")
    compile_s = compile_once()
    seed_list = list(range(1, (seeds or (QUICK_SEEDS if quick else DEFAULT_SEEDS)) + 1))
    cases = all_cases(quick)
    groups = turbulent_groups(cases)
    start = time.perf_counter()
    ideal = Draw(DETERMINISTIC, figure=True)
    jobs = [(ideal, draw_cases(cases, ideal), str(runs_dir))]
    jobs += [(d, draw_cases(cases, d), None) for g in groups for d in [Draw(g, calm=True)] + [Draw(g, s) for s in seed_list]]
    results = fly_draws(jobs, workers, progress)
    figure_draws = [Draw(g, median_seed(results, g, seed_list), figure=True) for g in groups]
    figure_jobs = [(d, draw_cases(cases, d), str(runs_dir)) for d in figure_draws]
    results.update(fly_draws(figure_jobs, workers, progress, "median-seed runs for the figures"))
    flights_s = time.perf_counter() - start
    start = time.perf_counter()
    metrics = metric_rows(results, cases)
    _write_csv(out / "metrics.csv", metrics)
    claims = claim_rows(results, seed_list)
    _write_csv(out / "claims.csv", claims)
    statistics_s = time.perf_counter() - start
    start = time.perf_counter()
    say("drawing the figures")
    medians = {d.group: d.seed for d in figure_draws}
    figures = save_all(load_runs(runs_dir), out / "figures")
    figures_s = time.perf_counter() - start
    counts = {v: sum(r["verdict"] == v for r in claims) for v in ("holds", "indeterminate", "contradicted")}
    summary = (f"{sum(len(c) for _, c, _ in jobs + figure_jobs)} flights{' (quick: shortened runs)' if quick else ''}: "
               f"{len(seed_list)} seeds for each turbulent group, the deterministic cases once; figures of "
               f"turbulent cases draw the median seed ({', '.join(f'{g}: {s}' for g, s in medians.items())}). "
               f"Compilation or cache load {compile_s:.1f} s, flights {flights_s:.1f} s, statistics "
               f"{statistics_s:.1f} s, figures {figures_s:.1f} s.")
    notes = {name: f"Turbulent case: the run of the median seed ({medians[name.split('-')[0]]} of {len(seed_list)}); "
             "claims.csv judges every seed." for name in figures if name.split("-")[0] in medians}
    write_report(out / "report.html", figures, metrics, claims, summary, notes)
    return {"counts": counts, "claims": claims, "summary": summary, "compile_s": compile_s, "flights_s": flights_s,
            "statistics_s": statistics_s, "figures_s": figures_s, "seeds": len(seed_list)}
