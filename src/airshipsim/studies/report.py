"""``report.html`` of a sweep: success rates, each metric's distribution per controller (box
plots), a summary table, and the worst runs, each with the command that reruns it alone."""

import html
import json
import math
import shlex
from pathlib import Path

import numpy as np
import pandas as pd

from airshipsim.io.outputs import atomic_output, save_figure
from airshipsim.metrics.run import metric_unit
from airshipsim.plots.html import STYLE, image_uri, table_html
from airshipsim.plots.interactive import trajectory_3d
from airshipsim.plots.style import controller_colour, controller_label, plt
from airshipsim.sim.result import ExitStatus
from airshipsim.studies.spec import SEED_KEY, SweepSpec

RANKED_BY = "rms_distance_m"  # the worst runs are those farthest from the reference (RMS)
WORST_SHOWN = 3  # per controller
FLOWN = tuple(s.value for s in ExitStatus if s.flown)  # a run flown as planned: its duration, or to a touchdown


def metric_columns(table: pd.DataFrame, spec: SweepSpec) -> list[str]:
    """The metrics with at least one finite value (not the run's id, values or status)."""
    skip = {"run_id", "sample", "controller", "status", "message", SEED_KEY, *spec.varied}
    return [c for c in table.columns if c not in skip and pd.api.types.is_numeric_dtype(table[c])
            and np.isfinite(table[c].to_numpy(dtype=float)).any()]


def success_rows(table: pd.DataFrame, spec: SweepSpec) -> list[dict]:
    rows = []
    for controller in spec.controllers:
        runs = table[table.controller == controller]
        counts = runs.status.value_counts()
        rows.append({"controller": controller, "runs": len(runs),
                     "flown": f"{sum(counts.get(s, 0) for s in FLOWN) / max(len(runs), 1):.0%}",
                     **{s: int(counts.get(s, 0)) for s in ("crashed", "diverged", "error", "worker died")}})
    return rows


def summary_rows(table: pd.DataFrame, spec: SweepSpec, metrics: list[str]) -> list[dict]:
    """Median, 90th percentile and worst (largest) of each metric per controller, over the runs flown."""
    rows = []
    for metric in metrics:
        row = {"metric": metric}
        for controller in spec.controllers:
            values = table[(table.controller == controller) & (table.status.isin(FLOWN))][metric].dropna()
            row[controller] = ("-" if values.empty else
                               f"{values.median():.3g} / {values.quantile(0.9):.3g} / {values.max():.3g}")
        rows.append(row)
    return rows


def _literal(value) -> str:
    """``value`` as Python source; a string in double quotes (JSON's escapes are Python's), so
    that the shell's single quotes around the call need no escaping of their own."""
    return json.dumps(value) if isinstance(value, str) else repr(value)


def rerun_command(spec: SweepSpec, row) -> str:
    """The command that flies this run alone (a user's law: the Python call)."""
    sets = {**spec.set, **{k: row[k] for k in [*spec.varied, SEED_KEY] if k in row.index}}
    if ":" in row.controller:  # a user's law: the Python call, quoted for the shell as a whole
        keywords = "".join(f", {k.replace('.', '__')}={_literal(v)}" for k, v in sets.items())
        call = (f"import airshipsim; airshipsim.simulate({_literal(spec.scenario)}, "
                f"controller={_literal(row.controller)}, config={_literal(spec.config)}{keywords})")
        return shlex.join(["python", "-c", call])
    words = ["airshipsim", "simulate", spec.scenario, "--controller", row.controller]
    if spec.config:
        words += ["--config", spec.config]
    for key, value in sets.items():
        text = (str(value).lower() if isinstance(value, bool) else
                repr(value) if isinstance(value, float) else str(value))
        words += ["--set", f"{key}={text}"]
    return shlex.join(words)


def worst_rows(table: pd.DataFrame, spec: SweepSpec) -> list[dict]:
    """Per controller: the runs that did not complete, then the largest ``RANKED_BY``."""
    rows = []
    for controller in spec.controllers:
        runs = table[table.controller == controller].copy()
        if runs.empty:
            continue
        failed = ~runs.status.isin(FLOWN)
        score = runs[RANKED_BY] if RANKED_BY in runs else pd.Series(np.nan, index=runs.index)
        runs = runs.assign(_failed=failed, _score=score.fillna(math.inf))
        for _, row in runs.sort_values(["_failed", "_score"], ascending=False).head(WORST_SHOWN).iterrows():
            rows.append({"run_id": int(row.run_id), "controller": controller, "status": row.status,
                         RANKED_BY: row.get(RANKED_BY, math.nan), "command": rerun_command(spec, row)})
    return rows


def worst_flights(table: pd.DataFrame, spec: SweepSpec, base, worst: list[dict]) -> dict:
    """``{label: dataset}``: the worst run of each controller (the first of its rows in ``worst``)
    flown again; a run that raises is left out."""
    from airshipsim.studies.flights import fly
    from airshipsim.studies.spec import expand, run_scenario

    runs = {r.run_id: r for r in expand(spec)}
    flown, seen = {}, set()
    for row in worst:
        if row["controller"] in seen:
            continue
        seen.add(row["controller"])
        run = runs[row["run_id"]]
        try:
            flown[f"run {run.run_id} ({run.controller})"] = fly(run_scenario(base, run), run.controller)[3]
        except Exception:  # noqa: BLE001 - the table already says why it failed
            continue
    return flown


def distributions_figure(table: pd.DataFrame, spec: SweepSpec, metrics: list[str], path: Path) -> Path:
    """Box plots of each metric per controller (the runs flown), small multiples, each axis in the
    metric's unit (``metric_unit``); ``write_report`` gives it
    only the metrics that vary, so that no panel is empty."""
    cols = 4
    rows = math.ceil(len(metrics) / cols) or 1
    fig, axes = plt.subplots(rows, cols, figsize=(7.2, 1.5 * rows), constrained_layout=True, squeeze=False)
    for ax, metric in zip(axes.flat, metrics):
        data, names = [], []
        for controller in spec.controllers:
            values = table[(table.controller == controller) & (table.status.isin(FLOWN))][metric].dropna()
            data.append(values.to_numpy(dtype=float))
            names.append(controller_label(controller))
        boxes = ax.boxplot(data, patch_artist=True, widths=0.6, showfliers=True, flierprops={"markersize": 2})
        for patch, controller in zip(boxes["boxes"], spec.controllers):
            patch.set_facecolor(controller_colour(controller))
            patch.set_alpha(0.6)
        ax.set_xticks(range(1, len(names) + 1), names)
        ax.set_title(metric, fontsize=8)
        ax.set_ylabel(metric_unit(metric), fontsize=7)
    for ax in list(axes.flat)[len(metrics):]:
        ax.set_visible(False)
    save_figure(fig, path)
    plt.close(fig)
    return path


def write_report(path: Path, spec: SweepSpec, table: pd.DataFrame, base) -> Path:
    """The page, self-contained (its figure embedded), beside ``distributions.png``."""
    metrics = metric_columns(table, spec)
    varying = [m for m in metrics if np.nanmax(table[m].to_numpy(dtype=float)) > np.nanmin(table[m].to_numpy(dtype=float))]
    figure = distributions_figure(table, spec, varying, path.with_name("distributions.png")) if varying else None
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>airshipsim sweep: {html.escape(spec.name)}"
             f"</title><style>{STYLE}</style></head><body>",
             f"<h1>Sweep {html.escape(spec.name)}</h1>",
             f"<p>{html.escape(spec.description)}</p>",
             f"<p>{len(table)} runs of <b>{html.escape(base.name)}</b> ({html.escape(base.config)}): "
             f"{', '.join(map(html.escape, spec.controllers))}; varied: "
             f"{html.escape(', '.join(spec.varied) or 'the seeds only')}; sweep seed {spec.seed}.</p>",
             "<h2>Success</h2>", table_html(success_rows(table, spec), ["controller", "runs", "flown", "crashed",
                                                                      "diverged", "error", "worker died"])]
    if figure is not None:
        parts += ["<h2>Distributions</h2>",
                  f"<figure style='width:100%'><img src='{image_uri(figure)}' alt='distributions'><figcaption>Each "
                  "metric that varies, over the runs of each controller flown to their end or a touchdown (box: "
                  "quartiles; whiskers: 1.5 "
                  "IQR; points: beyond); the summary below lists every metric.</figcaption></figure>"]
    if metrics:
        parts += ["<h2>Summary</h2><p>median / 90th percentile / largest, runs flown (completed or touched down).</p>",
                  table_html(summary_rows(table, spec, metrics), ["metric", *spec.controllers])]
    worst = worst_rows(table, spec)
    parts += ["<h2>Worst runs</h2><p>Per controller, the runs that did not complete, then the largest "
              f"{RANKED_BY}; each command flies the run alone.</p>",
              table_html(worst, ["run_id", "controller", "status", RANKED_BY, "command"])]
    flown = worst_flights(table, spec, base, worst)
    if flown:
        parts += ["<h2>The worst run of each controller, interactive</h2><p>Flown again from its row; drag to turn, "
                  "scroll to zoom; the cones point the airship's nose.</p>",
                  trajectory_3d(flown, f"{spec.name}: the worst run of each controller")]
    parts.append("</body></html>")
    with atomic_output(path) as tmp:
        tmp.write_text("\n".join(parts), encoding="utf-8")
    return path
