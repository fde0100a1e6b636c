"""``report.html`` of a tuning study: the optimisation history, the gains' importances, the tuned
gains beside the scenario's own (the paper's), and both flown on the validation seeds."""

import html
import math
from pathlib import Path

import numpy as np

from airshipsim.io.outputs import atomic_output, save_figure
from airshipsim.plots.html import STYLE, image_uri, table_html
from airshipsim.plots.style import controller_colour, figure, plt


def history_figure(table, path: Path) -> Path:
    """Each completed trial's mean cost over the training seeds, and the best so far."""
    fig, ax = figure(1, 1, 2.4)
    done = table[table.status == "complete"]
    ax.plot(done.trial, done.cost, "o", ms=2.5, color="0.55", label="trial")
    ax.plot(done.trial, np.minimum.accumulate(done.cost.to_numpy()), color=controller_colour("bsmc"), label="best so far")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("cost J (m), mean over the training seeds")
    ax.legend(loc="upper right", frameon=False)
    save_figure(fig, path)
    plt.close(fig)
    return path


def importance_figure(importances: dict, path: Path) -> Path:
    """The gains' importances (Optuna's default evaluator, PED-ANOVA), largest on top."""
    names = list(importances)[::-1]
    fig, ax = figure(1, 1, 0.4 + 0.22 * len(names))
    ax.barh(names, [importances[n] for n in names], color=controller_colour("bs"))
    ax.set_xlabel("importance (PED-ANOVA, shares summing to 1)")
    save_figure(fig, path)
    plt.close(fig)
    return path


def validation_figure(rows: list[dict], path: Path) -> Path:
    """Each validation seed's cost with the scenario's gains and the tuned ones (paired)."""
    fig, ax = figure(1, 1, 2.4)
    paper = np.array([r["cost_scenario_gains"] for r in rows])
    tuned = np.array([r["cost_tuned"] for r in rows])
    for a, b in zip(paper, tuned):
        ax.plot([0, 1], [a, b], color="0.75", lw=0.6)
    ax.plot(np.zeros_like(paper), paper, "o", ms=3, color=controller_colour("smc"), label="scenario's gains")
    ax.plot(np.ones_like(tuned), tuned, "o", ms=3, color=controller_colour("bsmc"), label="tuned")
    ax.set_xticks([0, 1], ["scenario's gains", "tuned"])
    ax.set_xlim(-0.4, 1.4)
    ax.set_ylabel("cost J (m) per validation seed")
    save_figure(fig, path)
    plt.close(fig)
    return path


def importances_of(study) -> dict:
    """Optuna's importances (PED-ANOVA: how much each gain tells the best trials from the rest),
    or none with fewer than two distinct completed trials."""
    import optuna

    complete = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    if len({t.value for t in complete}) < 2:
        return {}
    return optuna.importance.get_param_importances(study)


def _interval(entry: dict) -> str:
    return f"{entry['mean']:.3g} (95 %: {entry['low']:.3g} to {entry['high']:.3g})"


def write_tune_report(path: Path, study, table, gains, controller, base, best: dict, current: dict,
                      validation: list[dict], summary: dict) -> Path:
    """The page, self-contained (its figures embedded, each also a PNG beside it)."""
    done = table[table.status == "complete"]
    gains_rows = [{"gain": g.name, "unit": g.unit, "range": f"{g.low:g} to {g.high:g}{' (log)' if g.log else ''}",
                   "scenario's": current.get(g.name, math.nan), "tuned": best[g.name], "meaning": g.meaning}
                  for g in gains]
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>airshipsim tune: {html.escape(controller)} on "
             f"{html.escape(base.name)}</title><style>{STYLE}</style></head><body>",
             f"<h1>Tuning {html.escape(controller)} on {html.escape(base.name)}</h1>",
             f"<p>{len(done)} completed trials of {len(table)} (Optuna's TPE sampler); best mean cost over the training "
             f"seeds {float(done.cost.min()):.4g} m (trial {int(done.loc[done.cost.idxmin(), 'trial'])}). The cost of "
             "a flight is its RMS distance to the reference plus 1 m times the RMS of the commanded wrench over its "
             "limits, summed over the axes; a flight that does not complete costs 1000 (docs/tuning.md).</p>",
             "<h2>Optimisation history</h2>",
             f"<figure style='width:60%'><img src='{image_uri(history_figure(table, path.with_name('history.png')))}'"
             " alt='history'><figcaption>Mean cost of each trial over the training seeds, and the best so far."
             "</figcaption></figure>"]
    importances = importances_of(study)
    if importances:
        png = importance_figure(importances, path.with_name("importances.png"))
        parts += ["<h2>Which gains matter</h2>", f"<figure style='width:60%'><img src='{image_uri(png)}' "
                  "alt='importances'><figcaption>Importance of each gain over the completed trials (Optuna's PED-ANOVA)."
                  "</figcaption></figure>"]
    parts += ["<h2>Gains</h2>", table_html(gains_rows, ["gain", "unit", "range", "scenario's", "tuned", "meaning"])]
    if validation:
        png = validation_figure(validation, path.with_name("validation.png"))
        share = summary["share_improved"]
        parts += ["<h2>On the validation seeds</h2>",
                  f"<p>{summary['seeds']} seeds the study never flew. Cost with the scenario's gains "
                  f"{_interval(summary['cost_scenario_gains'])} m, tuned {_interval(summary['cost_tuned'])} m; "
                  f"paired improvement {_interval(summary['improvement'])} m; the tuned gains do better in "
                  f"{share['share']:.0%} of the seeds (95 %: {share['low']:.0%} to {share['high']:.0%}). Intervals: "
                  "the reproduction's bootstrap and Clopper-Pearson (metrics/intervals.py).</p>",
                  f"<figure style='width:60%'><img src='{image_uri(png)}' alt='validation'><figcaption>Each "
                  "validation seed flown with both gains (lines join a seed's pair).</figcaption></figure>",
                  table_html(validation, list(validation[0]))]
    parts.append("</body></html>")
    with atomic_output(path) as tmp:
        tmp.write_text("\n".join(parts), encoding="utf-8")
    return path
