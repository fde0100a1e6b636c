"""``airshipsim tune --study fair-comparison``: BS, SMC, BSMC, PID and LQR tuned by the same
optimiser with the same budget on the paper's positioning and 3-D mission, on training seeds,
and judged with their scenario's gains and their tuned gains on validation seeds none of them
saw (docs/results.md, "Are the paper's conclusions robust to tuning?").

Writes ``DIR/SCENARIO/CONTROLLER/`` (each study's folder, ``airshipsim.studies.tune.tune``),
``DIR/summary.csv`` (one row per scenario and controller) and ``DIR/tuned-gains.toml`` (the
tuned gains as dotted scenario keys, per scenario and controller: the file that
``reproduce --sensitivity``'s ``tuned-gains`` variant reads, bundled as
``reproduce/tuned-gains.toml``).
"""

from pathlib import Path

from airshipsim.io.outputs import atomic_output, check_output_folder, write_csv
from airshipsim.sim import search_space
from airshipsim.sim.scenario import dump_toml
from airshipsim.studies.tune import SETTINGS_FILE, tune

SCENARIOS = ("positioning-actual", "mission-3d")
CONTROLLERS = ("bs", "smc", "bsmc", "pid", "lqr")
TRAINING_SEEDS = list(range(1, 9))  # 8 seeds a trial
VALIDATION_SEEDS = list(range(101, 121))  # 20 seeds, disjoint from the training seeds and from reproduce's 1 to 40
DEFAULT_TRIALS = 100  # per controller and scenario: the same budget for each
SAMPLER_SEED = 0


def fair_comparison(out: Path, trials: int | None = None, workers: int | None = None, scheduler: str | None = None,
                    resume: bool = False, sampler_seed: int = SAMPLER_SEED, progress: bool = True,
                    say=print) -> list[dict]:
    """Tune every controller on every scenario alike (the same ``sampler_seed`` for each: another
    seed is another run of the optimiser); returns the rows of ``summary.csv``."""
    out = check_output_folder(out, "fair-comparison folder")
    trials = trials or DEFAULT_TRIALS
    rows, tuned = [], {}
    for scenario in SCENARIOS:
        for controller in CONTROLLERS:
            folder = out / scenario / controller
            say(f"{scenario} / {controller}: {trials} trials on seeds {TRAINING_SEEDS[0]}-{TRAINING_SEEDS[-1]}, "
                f"validated on {VALIDATION_SEEDS[0]}-{VALIDATION_SEEDS[-1]}")
            result = tune(scenario, controller, trials, TRAINING_SEEDS, folder, validate_seeds=VALIDATION_SEEDS,
                          workers=workers, scheduler=scheduler, resume=resume and (folder / SETTINGS_FILE).exists(),
                          sampler_seed=sampler_seed, progress=progress, say=say)
            v = result["validation"]
            rows.append({"scenario": scenario, "controller": controller, "trials": result["trials"],
                         "training_cost_best": result["best_cost"],
                         **{f"{name}_{part}": v[name][part] for name in ("cost_scenario_gains", "cost_tuned",
                                                                          "improvement") for part in ("mean", "low",
                                                                                                      "high")},
                         "share_improved": v["share_improved"]["share"],
                         "share_improved_low": v["share_improved"]["low"],
                         "share_improved_high": v["share_improved"]["high"]})
            tuned.setdefault(scenario, {})[controller] = search_space.overrides(controller, result["best"])
    write_csv(out / "summary.csv", rows)
    with atomic_output(out / "tuned-gains.toml") as tmp:
        tmp.write_text(f"# written by airshipsim tune --study fair-comparison --trials {trials}: per scenario and "
                       f"controller, the tuned gains as dotted scenario keys (training seeds {TRAINING_SEEDS[0]}-"
                       f"{TRAINING_SEEDS[-1]}, sampler seed {sampler_seed})\n"
                       + dump_toml({s: {c: {"keys": keys} for c, keys in by.items()} for s, by in tuned.items()}))
    return rows
