"""``airshipsim reproduce``: every figure, metric and claim of section IV from one command.

Every turbulent case flies over ``seeds`` seeds (the same seed for every controller), and calm
with the same seeds (their sensor noise); the deterministic cases fly once.  Each turbulent figure
draws the seed that is median on the margins of the claims it illustrates (``FIGURE_CLAIMS``,
``figure_seed``).
"""

import json
import time
import tomllib
from pathlib import Path

import numpy as np

from airshipsim.guidance.mission import MissionGeometry
from airshipsim.io.errors import InputError
from airshipsim.io.outputs import atomic_output, check_output_folder, write_csv
from airshipsim.parallel import check_not_in_worker_start
from airshipsim.plots.interactive import trajectory_3d
from airshipsim.reproduce.cases import CONTROLLERS, DETERMINISTIC, Draw, all_cases, draw_cases, turbulent_groups
from airshipsim.reproduce.claims import CLAIMS
from airshipsim.reproduce.figures import BANDED, FIGURES, WITH_BASELINES, save_all
from airshipsim.reproduce.report import write_report
from airshipsim.reproduce.runner import compile_once, fly_draws, load_runs, run_file_name
from airshipsim.reproduce.statistics import VERDICTS, claim_row

DEFAULT_SEEDS = 40
QUICK_SEEDS = 3
SENSITIVITY_SEEDS = 10  # per variant: a share to 10 %, enough to see which assumption flips a verdict

# One departure from the paper or unpublished parameter at a time: (what changes, scenario overrides
# for every scenario, "*", for one scenario by its name, and for one controller of one scenario,
# "SCENARIO/CONTROLLER").  Turns of 150 m lengthen the 3-D
# mission to 556.5 s: it flies whole, as with 100 m turns.
SENSITIVITIES = {
    "pitot-only": ("the paper's sensing: a Pitot along the nose, no three-axis air-data probe",
                   {"*": {"sensors.air_data": False}}),
    "cg-0.4m": ("CG 0.40 m below the CV instead of 0.80 m (gondola raised from z = 1.6 to 0.69 m)",
                {"*": {"airship_changes": {"mass.component.2.position": [0.6, 0.0, 0.69]}}}),
    "munk-0.3": ("hull efficiency eta_k (Munk) 0.3 instead of 0.6",
                 {"*": {"airship_changes": {"aerodynamics.munk_efficiency": 0.3}}}),
    "exact-buoyancy": ("the law's buoyancy exact (no 0.3 kg model error)",
                       {"*": {"controller.model_error.weighting_mass": 0.0}}),
    "turns-150m": ("3-D mission turns of 150 m instead of 100 m",
                   {"mission-3d": {"mission.turn_radius": 150.0,
                                   "simulation.duration": MissionGeometry(radius=150.0).duration}}),
    "heading-path": ("3-D mission nose on the path (the paper's reference)", {"mission-3d": {"mission.heading": "path"}}),
    "heading-crab": ("3-D mission full crab heading", {"mission-3d": {"mission.heading": "crab"}}),
    "per-axis": ("the paper's per-axis clipping instead of the attitude priority",
                 {"*": {"actuation.saturation": "per-axis"}}),
}


TUNED_GAINS = Path(__file__).with_name("tuned-gains.toml")  # written by airshipsim tune --study fair-comparison


def tuned_gains(path: Path = TUNED_GAINS) -> dict:
    """The overrides of the ``tuned-gains`` sensitivity: ``{"SCENARIO/CONTROLLER": keys}`` of the
    paper's laws with the gains the fair comparison tuned (``studies/fair.py``), those tuned on
    ``positioning-actual`` for it and for the wind shift (the same positioning task), those tuned
    on ``mission-3d`` for it; the ideal cases keep their stated gains (they illustrate the theory)."""
    data = tomllib.loads(path.read_text())
    keys = {}
    for controller in CONTROLLERS:
        for scenario in ("positioning-actual", "windshift"):
            keys[f"{scenario}/{controller}"] = data["positioning-actual"][controller]["keys"]
        keys[f"mission-3d/{controller}"] = data["mission-3d"][controller]["keys"]
    return keys


SENSITIVITIES["tuned-gains"] = ("the paper's laws with the gains the fair comparison tuned (docs/tuning.md)",
                                tuned_gains())

# The claims each turbulent figure illustrates (docs/claims.md): its seed is median on their margins.
FIGURE_CLAIMS = {"actual-path": (11, 12), "actual-responses": (11, 12, 13, 14), "actual-forces": (15, 16, 17, 18),
                 "actual-forces-start": (16, 17, 18), "windshift": (19, 20), "mission-3d": (21,),
                 "mission-velocities": (21, 22), "mission-euler": (21,), "mission-air": (23,), "mission-forces": (24,),
                 "mission-moments": (24,)}


def figure_seed(results: dict, group: str, claims: tuple, seeds: list[int]) -> int:
    """The seed median on the margins of ``claims``: each part's margins ranked over the seeds
    (0 lowest, 1 highest), the seed whose ranks lie closest to one half in sum (the lowest seed of
    a tie)."""
    score = dict.fromkeys(seeds, 0.0)
    for claim_id in claims:
        per_seed = {s: results[Draw(group, s)]["claims"][claim_id][1] for s in seeds}
        for part in per_seed[seeds[0]]:
            values = np.array([per_seed[s][part].value for s in seeds], dtype=float)
            ranks = np.argsort(np.argsort(np.where(np.isfinite(values), values, -np.inf), kind="stable"), kind="stable")
            for s, rank in zip(seeds, ranks):
                score[s] += abs(rank / max(len(seeds) - 1, 1) - 0.5)
    return min(seeds, key=lambda s: (score[s], s))


def figure_seeds(results: dict, seeds: list[int]) -> dict:
    """``{figure: seed}`` of every turbulent figure (``FIGURE_CLAIMS``)."""
    group_of = {name: name.split("-")[0] for name in FIGURE_CLAIMS}
    return {name: figure_seed(results, group_of[name], claims, seeds) for name, claims in FIGURE_CLAIMS.items()}


def claim_rows(results: dict, seeds: list[int]) -> tuple[list[dict], list[dict]]:
    """The rows of ``claims.csv`` and of ``claim_parts.csv``."""
    rows, parts = [], []
    for claim in sorted(CLAIMS, key=lambda c: c.id):
        if claim.group == DETERMINISTIC:
            row, part_rows = claim_row(claim, [results[Draw(DETERMINISTIC)]["claims"][claim.id][1]], None)
        else:
            draws, calm = ([results[Draw(claim.group, s, calm)]["claims"][claim.id][1] for s in seeds]
                           for calm in (False, True))
            row, part_rows = claim_row(claim, draws, calm)
        rows.append(row)
        parts += part_rows
    return rows, parts


def figure_runs(runs: dict, seed: int | None) -> dict:
    """``{case: Dataset}`` a figure draws: the deterministic runs, and those of ``seed`` (files
    ``CASE-seedN.nc``) under their cases' names."""
    suffix = f"-seed{seed}"
    chosen = {name: ds for name, ds in runs.items() if "-seed" not in name}
    chosen.update({name[: -len(suffix)]: ds for name, ds in runs.items() if name.endswith(suffix)})
    return chosen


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


BAND_PERCENTILES = (5.0, 95.0)


def seed_bands(results: dict, groups: list[str], seeds: list[int]) -> dict:
    """``{case: {variable: (time, low, high)}}``: the 5 and 95 % percentiles across the seeds
    (a run that stopped early is NaN beyond its end)."""
    bands = {}
    for group in groups:
        for name in results[Draw(group, seeds[0])]["series"]:
            per_seed = [results[Draw(group, s)]["series"][name] for s in seeds]
            longest = max(per_seed, key=lambda x: len(x["time"]))
            bands[name] = {}
            for variable in per_seed[0]:
                if variable == "time":
                    continue
                table = np.full((len(per_seed), len(longest["time"])), np.nan)
                for row, x in zip(table, per_seed):
                    row[: len(x[variable])] = x[variable]
                low, high = np.nanpercentile(table, BAND_PERCENTILES, axis=0)
                bands[name][variable] = (longest["time"], low, high)
    return bands


def draw_jobs(cases: list, seeds: list[int], runs_dir: str | None, overrides: dict | None = None) -> list:
    """The deterministic draw (its runs kept in ``runs_dir``), and each turbulent group per seed, calm
    and turbulent."""
    groups = turbulent_groups(cases)
    draws = [Draw(DETERMINISTIC)] + [Draw(g, s, calm) for g in groups for calm in (True, False) for s in seeds]
    return [(d, draw_cases(cases, d, overrides), runs_dir if d.group == DETERMINISTIC else None) for d in draws]


def sensitivity_rows(cases: list, baseline: list[dict], seeds: list[int], workers, progress) -> list[dict]:
    """``sensitivity.csv``: each claim's share and verdict with one change at a time (and the baseline)."""
    rows = [{"variant": "baseline", "change": "none (the bundled scenarios)", "seeds": len(seeds), "id": r["id"],
             "share_holds": r["share_holds"], "verdict": r["verdict"], "verdict_calm": r["verdict_calm"]}
            for r in baseline]
    for name, (change, overrides) in SENSITIVITIES.items():
        results = fly_draws(draw_jobs(cases, seeds, None, overrides), workers, progress, f"sensitivity {name}")
        rows += [{"variant": name, "change": change, "seeds": len(seeds), "id": r["id"], "share_holds": r["share_holds"],
                  "verdict": r["verdict"], "verdict_calm": r["verdict_calm"]} for r in claim_rows(results, seeds)[0]]
    return rows


def _flips(claims: list[dict], sensitivity: list[dict]):
    """Add to each claim's note the variants whose verdict differs from the baseline's over the same
    seeds (the sensitivity's fewer seeds can give the unchanged scenarios another verdict than the
    full run's)."""
    baseline = {s["id"]: s["verdict"] for s in sensitivity if s["variant"] == "baseline"}
    for row in claims:
        flipped = [s["variant"] for s in sensitivity if s["id"] == row["id"] and s["variant"] != "baseline"
                   and s["verdict"] != baseline[row["id"]]]
        row["note"] += f"; verdict differs with: {', '.join(flipped)}" if flipped else "; no sensitivity changes it"


OUTPUTS = ("metrics.csv", "claims.csv", "claim_parts.csv", "sensitivity.csv", "report.html")
MANIFEST = ".airshipsim-reproduction.json"  # the files a reproduction wrote, relative to its folder


def _clear_earlier(out: Path, say):
    """Remove the files an earlier reproduction into ``out`` wrote, as its manifest lists them
    (saying how many), so that none is left stale; every other file in the folder is the user's
    and stays."""
    manifest = out / MANIFEST
    if not manifest.is_file():
        return
    try:
        listed = json.loads(manifest.read_text())["files"]
    except (OSError, ValueError, KeyError, TypeError):
        raise InputError(f"{manifest}: not a reproduction's manifest (expected JSON with its 'files'); remove it "
                         "or reproduce into another folder") from None
    earlier = [out / name for name in listed if _inside(out, out / name) and (out / name).is_file()]
    if earlier:
        say(f"removing the {len(earlier)} files the earlier reproduction in {out} wrote (runs, figures, tables, "
            f"report, as {MANIFEST} lists them); the folder's other files stay")
    for path in earlier:
        path.unlink()
    manifest.unlink()


def _inside(folder: Path, path: Path) -> bool:
    """Whether ``path`` lies within ``folder`` (a manifest names no file outside it)."""
    return path.resolve().is_relative_to(folder.resolve())


def _write_manifest(out: Path, runs_dir: Path, jobs) -> list[str]:
    """Write the manifest of what this reproduction writes into ``out`` (its tables and report, its
    figures and the run files ``jobs`` keep) and return the names of those run files."""
    run_names = [run_file_name(case, draw) for draw, kept, folder in jobs if folder is not None for case in kept]
    files = ([out / name for name in OUTPUTS] + [runs_dir / name for name in run_names]
             + [out / "figures" / f"{name}.{suffix}" for name in FIGURES for suffix in ("png", "pdf")])
    with atomic_output(out / MANIFEST) as tmp:
        tmp.write_text(json.dumps({"files": sorted(str(f.relative_to(out)) for f in files)}, indent=1))
    return run_names


def reproduce(out: Path, quick: bool = False, workers: int | None = None, progress: bool = True,
              seeds: int | None = None, sensitivity: bool = False, say=print) -> dict:
    """Run every draw, then write figures, metrics.csv, claims.csv and report.html into ``out``."""
    check_not_in_worker_start("airshipsim.reproduce")
    out = check_output_folder(out, "reproduction")
    runs_dir = check_output_folder(out / "runs", "reproduction's run files")
    _clear_earlier(out, say)
    cases = all_cases(quick)
    compile_s = compile_once(cases, workers, say)
    seed_list = list(range(1, (seeds or (QUICK_SEEDS if quick else DEFAULT_SEEDS)) + 1))
    groups = turbulent_groups(cases)
    start = time.perf_counter()
    jobs = draw_jobs(cases, seed_list, str(runs_dir))
    run_names = _write_manifest(out, runs_dir, jobs)  # listed before any is written: a killed run's files go next time
    results = fly_draws(jobs, workers, progress)
    seeds_by_figure = {name: seed for name, seed in figure_seeds(results, seed_list).items()
                       if name.split("-")[0] in groups}
    figure_draws = sorted({Draw(name.split("-")[0], seed, figure=True) for name, seed in seeds_by_figure.items()},
                          key=lambda d: (d.group, d.seed))
    figure_jobs = [(d, draw_cases(cases, d), str(runs_dir)) for d in figure_draws]
    run_names = _write_manifest(out, runs_dir, jobs + figure_jobs)
    results.update(fly_draws(figure_jobs, workers, progress, "runs of the figures' seeds"))
    flights_s = time.perf_counter() - start
    start = time.perf_counter()
    metrics = metric_rows(results, cases)
    write_csv(out / "metrics.csv", metrics)
    claims, parts = claim_rows(results, seed_list)
    write_csv(out / "claim_parts.csv", parts)
    statistics_s = time.perf_counter() - start
    sensitivity_s, table = 0.0, []
    if sensitivity:
        start = time.perf_counter()
        sensitivity_seeds = seed_list[:SENSITIVITY_SEEDS]
        table = sensitivity_rows(cases, claim_rows(results, sensitivity_seeds)[0], sensitivity_seeds, workers,
                                 progress)
        write_csv(out / "sensitivity.csv", table)
        _flips(claims, table)
        sensitivity_s = time.perf_counter() - start
    write_csv(out / "claims.csv", claims)
    start = time.perf_counter()
    runs = load_runs(runs_dir, run_names)
    runs_by_figure = {name: figure_runs(runs, seeds_by_figure.get(name)) for name in FIGURES}
    figures = save_all(runs_by_figure, out / "figures", seed_bands(results, groups, seed_list), progress)
    mission = {name: ds for name, ds in runs_by_figure["mission-3d"].items() if name.startswith("mission-")}
    interactive = trajectory_3d(mission, f"3-D mission (results.tex), seed {seeds_by_figure.get('mission-3d')}") \
        if mission else None
    figures_s = time.perf_counter() - start
    counts = {v: sum(r["verdict"] == v for r in claims) for v in VERDICTS}
    flights = sum(len(c) for _, c, _ in jobs + figure_jobs)
    summary = (f"{flights} flights{' (quick: shortened runs)' if quick else ''}: "
               f"{len(seed_list)} seeds for each turbulent group, turbulent and calm (their sensor noise), the "
               f"deterministic cases once, and the figures' seeds again with the baselines. "
               f"Compilation or cache load {compile_s:.1f} s, flights {flights_s:.1f} s, statistics "
               f"{statistics_s:.1f} s, figures {figures_s:.1f} s.")
    notes = {name: f"Turbulent case: seed {seed}, median of {len(seed_list)} on the margins of claims "
             + ", ".join(str(i) for i in FIGURE_CLAIMS[name])
             + (f"; shaded: the 5 to 95 % range across the {len(seed_list)} seeds" if name in BANDED else "")
             + "; claims.csv judges every seed."
             + (" Dashed: the PID and LQR baselines, beside the paper's laws (in no claim)." if name in WITH_BASELINES
                else "")
             + (" Each axis spans the paper's laws; a baseline may leave it." if name == "actual-responses" else "")
             for name, seed in seeds_by_figure.items()}
    if sensitivity:
        summary += (f" Sensitivity: {len(SENSITIVITIES)} variants with {len(sensitivity_seeds)} seeds each, "
                    f"{sensitivity_s:.1f} s.")
    write_report(out / "report.html", figures, claims, parts, summary, notes, table, interactive)
    return {"counts": counts, "claims": claims, "parts": parts, "summary": summary, "flights": flights,
            "figure_seeds": seeds_by_figure, "compile_s": compile_s, "flights_s": flights_s,
            "statistics_s": statistics_s, "figures_s": figures_s, "sensitivity_s": sensitivity_s,
            "seeds": len(seed_list)}
