"""95 % intervals over seeds: of a mean (a seeded bootstrap, or Student's t, or the sign test of
the median) and of a share (Clopper-Pearson), the reproduction's verdicts' and the tuning
studies' alike."""

import numpy as np
from scipy import stats

CONFIDENCE = 0.95
BOOTSTRAP_RESAMPLES = 9999
BOOTSTRAP_SEED = 20261221  # the bootstrap's own stream: the same margins give the same intervals


def mean_interval(x: np.ndarray, method: str = "bootstrap") -> tuple[float, float]:
    """95 % interval of the mean of ``x`` (finite, two or more values): the seeded BCa bootstrap,
    a Student-t interval, or (``sign``) the sign-test interval of the median (order statistics)."""
    if np.ptp(x) == 0:
        return float(x[0]), float(x[0])
    if method == "t":
        half = float(stats.t.ppf(0.5 + CONFIDENCE / 2, len(x) - 1) * np.std(x, ddof=1) / np.sqrt(len(x)))
        return float(np.mean(x) - half), float(np.mean(x) + half)
    if method == "sign":  # the order statistics j and n-1-j (from 0) cover the median with >= 95 %
        ordered, tail = np.sort(x), (1 - CONFIDENCE) / 2
        j = int(stats.binom.ppf(tail, len(x), 0.5))
        j = max(j - 1 if stats.binom.cdf(j, len(x), 0.5) > tail else j, 0)
        return float(ordered[j]), float(ordered[len(x) - 1 - j])
    for kind in ("BCa", "percentile"):  # BCa is undefined with too few distinct values: the plain bootstrap
        result = stats.bootstrap((x,), np.mean, confidence_level=CONFIDENCE, n_resamples=BOOTSTRAP_RESAMPLES,
                                 method=kind, rng=np.random.default_rng(BOOTSTRAP_SEED))
        low, high = result.confidence_interval
        if np.isfinite(low) and np.isfinite(high):
            break
    return float(low), float(high)


def share_interval(count: int, n: int) -> tuple[float, float, float]:
    """``(share, low, high)``: ``count / n`` and its 95 % Clopper-Pearson interval."""
    if n == 0:
        return np.nan, np.nan, np.nan
    ci = stats.binomtest(count, n).proportion_ci(confidence_level=CONFIDENCE, method="exact")
    return count / n, float(ci.low), float(ci.high)
