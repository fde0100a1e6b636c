"""The verdict rule of claims.csv (reproduce/statistics.py), on margins with known answers."""

import numpy as np
from scipy import stats

from airshipsim.reproduce.statistics import (deciding_part, share_holding, summarise_part, verdict_of)


def test_interval_is_the_student_t_interval_of_the_mean(rng):
    x = rng.normal(0.4, 1.0, 40)
    part = summarise_part("p", x)
    low, high = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
    assert np.isclose(part.low, low) and np.isclose(part.high, high) and np.isclose(part.mean, x.mean())


def test_verdicts_from_the_side_of_the_interval(rng):
    clear = summarise_part("clear", rng.normal(1.0, 0.5, 40))
    noisy = summarise_part("noisy", rng.normal(0.002, 0.5, 40))  # claim 14's case: noise dwarfs the effect
    wrong = summarise_part("wrong", rng.normal(-1.0, 0.5, 40))
    tie = summarise_part("tie", np.zeros(40))  # both controllers held at a saturation limit
    assert verdict_of([clear]) == "holds"
    assert verdict_of([noisy]) == "indeterminate"
    assert verdict_of([clear, wrong]) == "contradicted"
    assert verdict_of([tie]) == "indeterminate"
    assert verdict_of([summarise_part("one draw", [0.3])]) == "holds"
    assert verdict_of([summarise_part("one draw", [-0.3])]) == "contradicted"
    assert deciding_part([clear, noisy]).name == "noisy"


def test_share_counts_seeds_where_every_part_holds():
    margins = {"a": [1.0, 1.0, -1.0, 1.0], "b": [1.0, -1.0, 1.0, 1.0]}
    assert share_holding(margins) == 0.5
