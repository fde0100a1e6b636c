"""The verdict rule of ``claims.csv``, fixed before any run and the same for every claim.

A claim is one or more *parts*, each a paired margin in the metric's unit, positive on the
claimed side (for instance ``overshoot_BS - overshoot_BSMC`` for "the overshoot is bigger with
BS"), computed per seed from runs that share the seed's turbulence and noise.  Over the seeds:

- each part's mean margin gets a 95 % Student-t interval;
- **holds** when every part's interval lies above 0 (strictly);
- **contradicted** when some part's interval lies below 0 (strictly);
- **indeterminate** otherwise: an interval that contains 0, which includes exact ties, such as two
  controllers both held at a saturation limit.

With one draw (the deterministic ideal cases) the interval is the value itself.  The calm verdict
is the same rule over the same seeds flown without turbulence (their sensor noise still drawn).
The part that decides (the reported ``effect``, ``ci_low``, ``ci_high``) is the one with the
smallest t statistic (the smallest margin with one draw): the weakest link of the claim.
"""

from dataclasses import dataclass

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
VERDICTS = ("holds", "contradicted", "indeterminate")


@dataclass(frozen=True)
class PartSummary:
    name: str
    mean: float
    low: float
    high: float

    @property
    def t(self) -> float:
        half = 0.5 * (self.high - self.low)
        if half > 0:
            return self.mean / half
        return np.inf * np.sign(self.mean) if self.mean != 0 else 0.0


def summarise_part(name: str, margins) -> PartSummary:
    """Mean and 95 % t interval of one part's margins over the seeds (the value itself for one)."""
    x = np.asarray(margins, dtype=float)
    x = x[np.isfinite(x)]
    if len(x) == 0:
        return PartSummary(name, np.nan, np.nan, np.nan)
    mean = float(np.mean(x))
    if len(x) == 1:
        return PartSummary(name, mean, mean, mean)
    half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, len(x) - 1) * np.std(x, ddof=1) / np.sqrt(len(x)))
    return PartSummary(name, mean, mean - half, mean + half)


def verdict_of(parts: list[PartSummary]) -> str:
    """The rule of the module docstring."""
    if any(not np.isfinite(p.mean) for p in parts):
        return "indeterminate"
    if all(p.low > 0 for p in parts):
        return "holds"
    if any(p.high < 0 for p in parts):
        return "contradicted"
    return "indeterminate"


def deciding_part(parts: list[PartSummary]) -> PartSummary:
    """The weakest part: the smallest t statistic (the smallest margin with one draw)."""
    return min(parts, key=lambda p: (p.t if p.low != p.high else p.mean) if np.isfinite(p.mean) else -np.inf)


def share_holding(margins_by_part: dict) -> float:
    """Fraction of the seeds in which every part's margin is positive."""
    table = np.array([np.asarray(m, dtype=float) for m in margins_by_part.values()])
    return float(np.mean(np.all(table > 0, axis=0)))


def claim_row(claim, margins_by_seed: list[dict], calm_by_seed: list[dict] | None) -> dict:
    """One row of ``claims.csv`` from a claim's margins over the seeds (one dict per draw) and
    over the same seeds without turbulence (None for a deterministic claim)."""
    names = list(margins_by_seed[0])
    by_part = {name: [draw[name] for draw in margins_by_seed] for name in names}
    parts = [summarise_part(name, values) for name, values in by_part.items()]
    decided = deciding_part(parts)
    verdict = verdict_of(parts)
    seeds = len(margins_by_seed)
    share = share_holding(by_part)
    if calm_by_seed is None:
        verdict_calm, share_calm = verdict, share
        note = f"deterministic; weakest part '{decided.name}' = {decided.mean:.3g}"
    else:
        calm = {name: [draw[name] for draw in calm_by_seed] for name in names}
        verdict_calm = verdict_of([summarise_part(name, values) for name, values in calm.items()])
        share_calm = share_holding(calm)
        note = (f"holds in {share:.0%} of {seeds} seeds, {verdict_calm} without turbulence (holds in "
                f"{share_calm:.0%}); weakest part '{decided.name}'")
    return {"id": claim.id, "section": claim.section, "claim": claim.claim, "metric": claim.metric, "seeds": seeds,
            "share_holds": share, "effect": decided.mean, "ci_low": decided.low, "ci_high": decided.high,
            "verdict": verdict, "share_holds_calm": share_calm, "verdict_calm": verdict_calm, "note": note}
