"""Consistency of the Kalman wind filter: its normalised innovations against their distribution.

A filter whose noise levels are those of the process and the sensors has innovations ``nu`` with
the variance ``s = H P H' + R`` it predicts, independent from one update to the next: the
normalised innovation squared ``nu^2 / s`` is chi-square with one degree of freedom (mean 1) and
``nu / sqrt(s)`` is white (Bar-Shalom, Li & Kirubarajan, *Estimation with Applications to
Tracking and Navigation*, 2001, section 5.4).  docs/control.md, "The wind filter's noise levels".
"""

import math

import numpy as np
from scipy import stats

SKIP_SECONDS = 5.0  # the start's transient, left out


def normalised_innovations(result, skip_seconds: float = SKIP_SECONDS, exclude=None) -> np.ndarray:
    """``nu / sqrt(s)`` of the first update at each of a result's wind-filter updates after
    ``skip_seconds`` and outside the window ``exclude = (start, end)`` (s) if given (the
    ``innovation`` variable is NaN between updates)."""
    nu, s, t = result["innovation"].values, result["innovation_var"].values, result["time"].values
    at = np.isfinite(nu) & np.isfinite(s) & (t > skip_seconds)
    if exclude is not None:
        at &= ~((t >= exclude[0]) & (t < exclude[1]))
    return nu[at] / np.sqrt(s[at])


def innovation_consistency(runs: list[np.ndarray], lags=(1, 2, 3), level: float = 0.99) -> dict:
    """The normalised innovations of several runs (each a sequence of ``normalised_innovations``)
    pooled: ``count``, the mean NIS and its two-sided ``level`` interval under consistency
    (``chi2_N / N``), the autocorrelation at each lag (pooled within runs) and the bound a white
    sequence stays inside at ``level``."""
    count = sum(len(z) for z in runs)
    if count < 2:
        raise ValueError(f"{count} normalised innovations: the consistency needs at least 2")
    energy = sum(float(z @ z) for z in runs)
    tail = (1.0 - level) / 2.0
    autocorrelation = {lag: sum(float(z[:-lag] @ z[lag:]) for z in runs if len(z) > lag) / energy for lag in lags}
    return dict(count=count, mean_nis=energy / count,
                nis_interval=(stats.chi2.ppf(tail, count) / count, stats.chi2.ppf(1.0 - tail, count) / count),
                autocorrelation=autocorrelation, white_bound=stats.norm.ppf(1.0 - tail) / math.sqrt(count))
