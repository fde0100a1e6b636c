"""``report.html``: one self-contained page (figures embedded) with the paper's captions, the
claims and their parts, linking the metrics' CSV beside it."""

import html
from pathlib import Path

from airshipsim.io.outputs import atomic_output
from airshipsim.plots.html import STYLE, image_uri, table_html
from airshipsim.reproduce.figures import FIGURES
from airshipsim.reproduce.statistics import VERDICTS

CLAIM_COLUMNS = ["id", "section", "claim", "seeds", "verdict", "seed_dependent", "share_holds", "share_low",
                 "share_high", "deciding_part", "effect", "ci_low", "ci_high", "relevance", "unit", "verdict_calm",
                 "note"]
PART_COLUMNS = ["id", "part", "unit", "relevance", "relevance_kind", "effect", "ci_low", "ci_high", "share", "share_low",
                "share_high", "seeds", "failed", "verdict", "verdict_calm"]
RULE = ("A claim is one or more paired margins, positive on the claimed side, each with the smallest effect that "
        "matters (its relevance, stated before the runs with its reason, docs/claims.md). A part holds when the 95 % "
        "bootstrap interval of its mean over the seeds lies above its relevance and the share of seeds above it has "
        "its 95 % interval above one half; it is contradicted in the mirror case, shows no effect when its interval "
        "lies within plus or minus the relevance, and is indeterminate otherwise; a claim holds when all its parts do "
        "(and, together, in more than half the seeds), and is contradicted when one part is.")


def _sensitivity_table(rows: list[dict]) -> list[dict]:
    """One row per claim, one column per variant: ``share (verdict)``."""
    table = {}
    for r in rows:
        table.setdefault(r["id"], {"id": r["id"]})[r["variant"]] = f"{r['share_holds']:.0%} ({r['verdict']})"
    return list(table.values())


def write_report(path: Path, figures: dict, claim_rows: list[dict], part_rows: list[dict], summary: str,
                 figure_notes: dict | None = None, sensitivity_rows: list[dict] | None = None,
                 interactive: str | None = None):
    """The page; ``figure_notes`` adds a sentence to a figure's caption (which seed it draws);
    ``sensitivity_rows`` (sensitivity.csv) adds the table of one change at a time; ``interactive``
    (an HTML div, ``airshipsim.plots.interactive.trajectory_3d``) the 3-D mission to turn around.
    The metrics are the CSV beside the page (``metrics.csv``, linked)."""
    counts = {v: sum(r["verdict"] == v for r in claim_rows) for v in VERDICTS}
    dependent = sum(bool(r["seed_dependent"]) for r in claim_rows)
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>airshipsim: reproduction</title>"
             f"<style>{STYLE}</style></head><body>",
             "<h1>Unified Backstepping Sliding Mode Framework for Airship Control Design: reproduction</h1>",
             f"<p>{html.escape(summary)}</p>",
             f"<p><b>{counts['holds']} of {len(claim_rows)} claims hold</b> in this model, "
             f"{counts['no effect']} show no effect that matters, {counts['indeterminate']} are indeterminate and "
             f"{counts['contradicted']} contradicted; {dependent} give different verdicts on the two halves of the "
             "seeds (seed-dependent). The tables are below; every metric of every run is in "
             "<a href='metrics.csv'>metrics.csv</a>, the claims in <a href='claims.csv'>claims.csv</a> and "
             "<a href='claim_parts.csv'>claim_parts.csv</a>.</p>",
             f"<p>{html.escape(RULE)}</p>",
             "<h2>Figures</h2>"]
    for name, png in figures.items():
        _, label, caption = FIGURES[name]
        caption = f"{caption} {(figure_notes or {}).get(name, '')}".strip()
        parts.append(f"<figure><img src='{image_uri(png)}' alt='{name}'><figcaption><b>{name}</b> "
                     f"({html.escape(label)}): {html.escape(caption)}</figcaption></figure>")
    if interactive:
        parts.append("<h2>The 3-D mission, interactive</h2><p>Drag to turn, scroll to zoom; the cones point the "
                     "airship's nose along each path (the mission figure's seed).</p>" + interactive)
    parts.append("<h2>Claims</h2>")
    parts.append(table_html(claim_rows, CLAIM_COLUMNS))
    parts.append("<h2>Every part of every claim</h2>")
    parts.append(table_html(part_rows, PART_COLUMNS))
    if sensitivity_rows:
        changes = {r["variant"]: r["change"] for r in sensitivity_rows}
        parts.append("<h2>Sensitivity: one change at a time</h2><p>Share of seeds in which each claim holds, and its "
                     f"verdict, over {sensitivity_rows[0]['seeds']} seeds. "
                     + "; ".join(f"<b>{html.escape(k)}</b>: {html.escape(v)}" for k, v in changes.items()) + ".</p>")
        parts.append(table_html(_sensitivity_table(sensitivity_rows), ["id", *changes]))
    parts.append("</body></html>")
    with atomic_output(path) as tmp:
        tmp.write_text("\n".join(parts), encoding="utf-8")
    return path
