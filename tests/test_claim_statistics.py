"""The verdict rule of claims.csv (reproduce/statistics.py), on margins with known answers."""

import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from airshipsim.reproduce.claims import CLAIMS
from airshipsim.reproduce.statistics import deciding_part, share_holding, summarise_part, verdict_of

PAPER = Path(__file__).resolve().parents[2] / "shared" / "paper" / "000_abcc58b98b353b69.txt"


def _letters(text):
    """LaTeX markup, spaces and punctuation out: ``$\\matr{z}_2=0$`` and ``z2 = 0`` agree."""
    return re.sub(r"[^a-z0-9]", "", re.sub(r"\\(matr|boldsymbol|text)", "", text.lower()))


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
