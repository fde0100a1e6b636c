"""The verdict rule of claims.csv (reproduce/statistics.py), on margins with known answers."""

import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from airshipsim.reproduce.claims import CLAIMS
from airshipsim.reproduce.statistics import (
    VERDICTS,
    Margin,
    claim_row,
    claim_verdict,
    deciding_part,
    joint_share,
    mean_interval,
    summarise_part,
)

PAPER = Path(__file__).resolve().parents[2] / "shared" / "paper" / "000_abcc58b98b353b69.txt"


def _letters(text):
    """LaTeX markup, spaces and punctuation out: ``$\\matr{z}_2=0$`` and ``z2 = 0`` agree."""
    return re.sub(r"[^a-z0-9]", "", re.sub(r"\\(matr|boldsymbol|text)", "", text.lower()))


def _margins(values, relevance=0.1, unit="m"):
    return [Margin(float(v), unit, relevance, "test") for v in values]


def test_the_t_alternative_is_the_student_t_interval_and_the_bootstrap_is_seeded(rng):
    x = rng.normal(0.4, 1.0, 40)
    low, high = stats.t.interval(0.95, len(x) - 1, loc=x.mean(), scale=stats.sem(x))
    assert np.allclose(mean_interval(x, "t"), (low, high))
    first, again = mean_interval(x), mean_interval(x)
    assert first == again  # the bootstrap's own seeded stream
    assert first[0] < x.mean() < first[1] and abs((first[1] - first[0]) / (high - low) - 1) < 0.2


def test_the_sign_interval_is_the_order_statistics_that_cover_the_median():
    """For 40 values the sign test's 95 % interval of the median is the 14th to 27th smallest
    (P(B <= 13) = 0.019 for B ~ Bin(40, 1/2)); failed runs as -inf stay in the lowest ranks."""
    x = np.arange(40.0)
    assert mean_interval(x, "sign") == (13.0, 26.0)
    assert stats.binom.cdf(13, 40, 0.5) <= 0.025 < stats.binom.cdf(14, 40, 0.5)


def test_verdicts_need_the_effect_to_clear_its_relevance(rng):
    clear = summarise_part("clear", _margins(rng.normal(1.0, 0.5, 40)))
    small = summarise_part("small", _margins(rng.normal(0.01, 0.01, 40)))  # real but below 0.1: no effect
    noisy = summarise_part("noisy", _margins(rng.normal(0.002, 0.5, 40)))
    wrong = summarise_part("wrong", _margins(rng.normal(-1.0, 0.5, 40)))
    assert (clear.verdict, small.verdict, noisy.verdict, wrong.verdict) == \
        ("holds", "no effect", "indeterminate", "contradicted")
    assert small.low > 0  # the old rule (interval above zero) called this 'holds'
    assert claim_verdict([clear, small], 1.0, False) == "no effect"
    assert claim_verdict([clear, wrong], 1.0, False) == "contradicted"
    assert claim_verdict([clear, noisy], 1.0, False) == "indeterminate"
    assert deciding_part([clear, small], "no effect").name == "small"


def test_a_mean_carried_by_a_few_seeds_does_not_hold():
    """Heavy tails: 12 seeds of 40 with a large margin, the rest slightly negative. The mean's
    interval lies above the relevance, but the typical seed does not hold: the share's 95 % interval
    (30 % of the seeds) is below one half, so the part is not 'holds'."""
    values = np.r_[np.full(12, 10.0), np.full(28, -0.05)] + np.linspace(0, 0.01, 40)
    part = summarise_part("tail", _margins(values))
    assert part.low > 0.1 and part.share_high < 0.5
    assert part.verdict == "indeterminate"


def test_one_draw_is_judged_against_its_relevance_within_a_numerical_tolerance():
    assert summarise_part("p", _margins([0.3])).verdict == "holds"
    assert summarise_part("p", _margins([0.05])).verdict == "no effect"  # below the 0.1 relevance
    assert summarise_part("p", _margins([-0.3])).verdict == "contradicted"
    assert summarise_part("p", _margins([0.1])).verdict == "indeterminate"  # on the bound, within tolerance
    band = summarise_part("band", _margins([0.02], relevance=0.0))
    assert band.verdict == "holds" and band.low > 0  # a band's margin: inside by 2 cm


def test_a_failed_seed_is_left_out_of_the_interval_and_the_share_alike():
    values = [1.0] * 10 + [np.nan] * 3
    part = summarise_part("p", _margins(values))
    assert (part.seeds, part.failed, part.share) == (10, 3, 1.0)
    assert part.low == part.high == 1.0


def test_the_share_counts_seeds_where_every_part_clears_its_relevance():
    by_part = {"a": _margins([1.0, 1.0, -1.0, 1.0]), "b": _margins([1.0, 0.05, 1.0, 1.0])}
    assert joint_share(by_part)[0] == 0.5


def test_a_claim_row_names_its_parts_the_alternatives_and_the_halves(rng):
    """claims.csv's row and the parts' rows: every part in its unit; the verdicts of the two halves
    of the seeds (the first 20 with an effect, the last 20 without: seed-dependent)."""
    claim = CLAIMS[11]
    draws = [{"bigger": Margin(v, "m", 0.3, "position"), "longer": Margin(w, "s", 0.5, "time")}
             for v, w in zip(np.r_[rng.normal(2.0, 0.2, 20), rng.normal(0.0, 0.05, 20)], rng.normal(3.0, 0.5, 40))]
    row, parts = claim_row(claim, draws, draws)
    assert [p["part"] for p in parts] == ["bigger", "longer"] and [p["unit"] for p in parts] == ["m", "s"]
    assert row["seed_dependent"] and row["verdict_halves"] == "holds / no effect"
    assert row["deciding_part"] == "bigger" and row["unit"] == "m"
    assert row["verdict"] in VERDICTS and set(row) >= {"share_low", "share_high", "depends_on_interval"}


def test_every_claim_quotes_the_sentence_of_the_paper_it_tests():
    """Each claim's docstring quotes results.tex; every quoted fragment (between the '...') is in it
    (checked where the paper's sources lie beside the clone, as in the project's workspace)."""
    assert len(CLAIMS) == 24 and all(c.function.__doc__.startswith('results.tex: "') for c in CLAIMS)
    if not PAPER.exists():
        pytest.skip("the paper's sources are not beside this clone")
    source = _letters(PAPER.read_text())
    for claim in CLAIMS:
        quote = claim.function.__doc__[len('results.tex: "'):claim.function.__doc__.rindex('"')]
        for fragment in quote.split("..."):
            assert _letters(fragment) in source, (claim.id, fragment)


def test_where_bca_is_undefined_the_interval_is_the_plain_bootstraps_of_the_mean(rng, monkeypatch):
    """An interval of the mean, not of the data: 40 normal margins' 2.5-97.5 % range is about
    four standard deviations wide, the mean's about 0.6."""
    from airshipsim.metrics import intervals

    x = rng.normal(0.0, 1.0, 40)
    real = intervals.stats.bootstrap

    def bca_undefined(*args, method, **kw):
        result = real(*args, method=method, **kw)
        if method == "BCa":
            result.confidence_interval = type(result.confidence_interval)(np.nan, np.nan)
        return result

    monkeypatch.setattr(intervals.stats, "bootstrap", bca_undefined)
    low, high = mean_interval(x)
    percentile = real((x,), np.mean, method="percentile", n_resamples=9999,
                      rng=np.random.default_rng(intervals.BOOTSTRAP_SEED)).confidence_interval
    assert (low, high) == (percentile.low, percentile.high)
    assert 0.3 < high - low < 1.0 and low < x.mean() < high
