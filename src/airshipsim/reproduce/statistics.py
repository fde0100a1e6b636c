"""The verdict rule of ``claims.csv``, fixed before any run and the same for every claim.

A claim is one or more *parts*, each a paired margin in its metric's unit, positive on the
claimed side (for instance ``overshoot_BS - overshoot_BSMC`` for "the overshoot is bigger with
BS"), computed per seed from runs that share the seed's turbulence and noise, with a *relevance*
``r >= 0`` stated before the runs in the same unit (``airshipsim.reproduce.claims.RELEVANCE``:
a sensor's noise, the actuators' time constant, a share of a limit): the smallest effect that
matters.  Over the seeds, each part gets

- a 95 % interval of its mean margin: a seeded bias-corrected and accelerated bootstrap
  (``mean_interval``), since margins are skewed or bimodal (an overshoot that is there or not);
- its *share*: the fraction of the seeds whose margin exceeds ``r``, with its 95 % Clopper-Pearson
  interval.

A part **holds** when its interval lies above ``r`` and its share's interval above one half (the
mean and the typical seed agree), is **contradicted** when its interval lies below ``-r`` and the
share of seeds below ``-r`` has its interval above one half, shows **no effect** when its interval
lies within ``[-r, r]``, and is **indeterminate** otherwise.  A claim is contradicted when a part
is; holds when every part holds and the share of the seeds in which every part exceeds its
relevance has its interval above one half; shows no effect when a part does; else is
indeterminate.  With one draw (the deterministic ideal cases) the interval is the margin plus or
minus a numerical tolerance (``NUMERICAL_TOLERANCE`` of the relevance) and no share is needed.

A seed whose margin is not finite (a flight that failed, or never reached what the metric reads)
is left out of the interval and of the share alike, and counted (``failed``).  Each claim also
reports what the verdict would be with a Student-t interval or a sign-test interval of the median
instead (``depends_on_interval``), and whether the two halves of the seeds give the same verdict
(``seed_dependent``).
"""

from dataclasses import dataclass

import numpy as np

from airshipsim.metrics.intervals import mean_interval, share_interval

VERDICTS = ("holds", "no effect", "indeterminate", "contradicted")
NUMERICAL_TOLERANCE = 1e-3  # of the relevance: a deterministic margin's interval (rounding and RK4 error far below)
INTERVALS = ("bootstrap", "t", "sign")  # the rule's interval, then the alternatives reported beside it


@dataclass(frozen=True)
class Margin:
    """One part's margin in one draw: positive on the claimed side, in ``unit``; ``relevance``
    (same unit) is the smallest effect that matters, its reason named by ``kind``."""

    value: float
    unit: str
    relevance: float
    kind: str


@dataclass(frozen=True)
class PartSummary:
    name: str
    unit: str
    relevance: float
    kind: str
    mean: float
    low: float
    high: float
    seeds: int  # finite margins
    failed: int  # seeds whose margin is not finite
    share: float  # of the finite seeds whose margin exceeds the relevance
    share_low: float
    share_high: float
    verdict: str


def part_verdict(low, high, relevance, above_low, below_low, one_draw) -> str:
    """The rule of the module docstring for one part (``above_low``, ``below_low``: the lower
    ends of the intervals of the shares above ``r`` and below ``-r``)."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return "indeterminate"
    if low > relevance and (one_draw or above_low > 0.5):
        return "holds"
    if high < -relevance and (one_draw or below_low > 0.5):
        return "contradicted"
    if relevance > 0 and low >= -relevance and high <= relevance:
        return "no effect"
    return "indeterminate"


def summarise_part(name: str, margins: list[Margin], method: str = "bootstrap") -> PartSummary:
    """A part's interval, share and verdict over the draws (one ``Margin`` each)."""
    first = margins[0]
    x = np.array([m.value for m in margins], dtype=float)
    finite = x[np.isfinite(x)]
    r = first.relevance
    one_draw = len(margins) == 1
    if len(finite) == 0:
        return PartSummary(name, first.unit, r, first.kind, np.nan, np.nan, np.nan, 0, len(x), np.nan, np.nan,
                           np.nan, "indeterminate")
    mean = float(np.mean(finite))
    if one_draw:
        tolerance = NUMERICAL_TOLERANCE * r if r > 0 else 1e-9 * max(1.0, abs(mean))
        low, high = mean - tolerance, mean + tolerance
    elif len(finite) == 1:
        low = high = mean
    else:
        low, high = mean_interval(finite, method)
    share, share_low, share_high = share_interval(int(np.sum(finite > r)), len(finite))
    below_low = share_interval(int(np.sum(finite < -r)), len(finite))[1]
    if one_draw:  # its share is 0 or 1, and no interval is needed
        share_low = share_high = share
    verdict = part_verdict(low, high, r, share_low, below_low, one_draw)
    return PartSummary(name, first.unit, r, first.kind, mean, low, high, len(finite), len(x) - len(finite), share,
                       share_low, share_high, verdict)


def joint_share(by_part: dict) -> tuple[float, float, float]:
    """Share (and interval) of the draws in which every part's margin exceeds its relevance, over
    the draws where every margin is finite."""
    table = np.array([[m.value for m in margins] for margins in by_part.values()], dtype=float)
    relevance = np.array([[margins[0].relevance] for margins in by_part.values()])
    finite = np.all(np.isfinite(table), axis=0)
    holding = np.all(table[:, finite] > relevance, axis=0)
    return share_interval(int(np.sum(holding)), int(np.sum(finite)))


def claim_verdict(parts: list[PartSummary], share_low: float, one_draw: bool) -> str:
    """The claim's verdict from its parts' (the rule of the module docstring)."""
    verdicts = [p.verdict for p in parts]
    if "contradicted" in verdicts:
        return "contradicted"
    if all(v == "holds" for v in verdicts) and (one_draw or share_low > 0.5):
        return "holds"
    if "no effect" in verdicts:
        return "no effect"
    return "indeterminate"


def deciding_part(parts: list[PartSummary], verdict: str) -> PartSummary:
    """The part that decides the verdict: a contradicted or no-effect part, else the weakest (the
    lowest end of its interval above its relevance, in units of the interval's width)."""
    for p in parts:
        if p.verdict == verdict and verdict in ("contradicted", "no effect"):
            return p

    def weakness(p):
        if not np.isfinite(p.low):
            return -np.inf
        return (p.low - p.relevance) / max(p.high - p.low, 1e-12 * max(1.0, abs(p.mean)))

    return min(parts, key=weakness)


def judge(margins_by_draw: list[dict], method: str = "bootstrap") -> tuple[str, list[PartSummary], tuple]:
    """``(verdict, parts, joint share)`` of a claim's margins over the draws (one dict of
    ``Margin`` by part name per draw)."""
    by_part = {name: [draw[name] for draw in margins_by_draw] for name in margins_by_draw[0]}
    parts = [summarise_part(name, margins, method) for name, margins in by_part.items()]
    share = joint_share(by_part)
    return claim_verdict(parts, share[1], len(margins_by_draw) == 1), parts, share


def claim_row(claim, margins_by_seed: list[dict], calm_by_seed: list[dict] | None) -> tuple[dict, list[dict]]:
    """The row of ``claims.csv`` and the rows of ``claim_parts.csv`` of a claim, from its margins
    over the seeds (one dict per draw) and over the same seeds without turbulence (None for a
    deterministic claim)."""
    verdict, parts, (share, share_low, share_high) = judge(margins_by_seed)
    if calm_by_seed is None:  # one draw: its share is 0 or 1, and no interval is needed
        share_low = share_high = share
    decided = deciding_part(parts, verdict)
    seeds = len(margins_by_seed)
    alternatives = {m: judge(margins_by_seed, m)[0] for m in INTERVALS[1:]} if seeds > 1 else {}
    differing = "; ".join(f"{m}: {v}" for m, v in alternatives.items() if v != verdict)
    half = seeds // 2
    halves = (judge(margins_by_seed[:half])[0], judge(margins_by_seed[half:])[0]) if seeds >= 4 else (verdict,) * 2
    failed = sum(p.failed for p in parts)
    if calm_by_seed is None:
        verdict_calm, calm_parts, share_calm = verdict, parts, share
        note = f"deterministic; deciding part '{decided.name}' = {decided.mean:.3g} {decided.unit}"
    else:
        verdict_calm, calm_parts, (share_calm, _, _) = judge(calm_by_seed)
        note = (f"holds in {share:.0%} of {seeds} seeds (95 %: {share_low:.0%} to {share_high:.0%}), {verdict_calm} "
                f"without turbulence; deciding part '{decided.name}'")
    if differing:
        note += f"; with another interval: {differing}"
    if failed:
        note += f"; {failed} part-seeds not finite, left out"
    row = {"id": claim.id, "section": claim.section, "claim": claim.claim, "metric": claim.metric, "seeds": seeds,
           "verdict": verdict, "deciding_part": decided.name, "unit": decided.unit, "effect": decided.mean,
           "ci_low": decided.low, "ci_high": decided.high, "relevance": decided.relevance,
           "share_holds": share, "share_low": share_low, "share_high": share_high,
           "verdict_calm": verdict_calm, "share_holds_calm": share_calm,
           "seed_dependent": halves[0] != halves[1], "verdict_halves": f"{halves[0]} / {halves[1]}",
           "depends_on_interval": differing, "note": note}
    part_rows = [{"id": claim.id, "part": p.name, "unit": p.unit, "relevance": p.relevance, "relevance_kind": p.kind,
                  "effect": p.mean, "ci_low": p.low, "ci_high": p.high, "seeds": p.seeds, "failed": p.failed,
                  "share": p.share, "share_low": p.share_low, "share_high": p.share_high, "verdict": p.verdict,
                  "effect_calm": c.mean, "ci_low_calm": c.low, "ci_high_calm": c.high, "verdict_calm": c.verdict}
                 for p, c in zip(parts, calm_parts)]
    return row, part_rows
