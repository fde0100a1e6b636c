"""The fast standard normal draw gives NumPy's numbers, bit for bit, and leaves the generator
where NumPy's draw leaves it."""

import numpy as np
import pytest

from airshipsim.normals import standard_normals


def test_millions_of_normals_are_numpys_bit_for_bit():
    """Over 4 million numbers the ziggurat's tail and wedges come up thousands of times."""
    fast, numpy_rng = np.random.default_rng(2026), np.random.default_rng(2026)
    drawn = standard_normals(fast, (2_000_000, 2))
    expected = numpy_rng.standard_normal((2_000_000, 2))
    assert drawn.shape == (2_000_000, 2)
    np.testing.assert_array_equal(drawn.view(np.uint64), expected.view(np.uint64))
    # beyond the base strip, drawn from its tail: about 1000 expected (P = 2.6e-4)
    assert np.count_nonzero(np.abs(drawn) > 3.6541528853610088) > 500
    assert fast.bit_generator.state == numpy_rng.bit_generator.state


def test_any_cut_into_calls_gives_the_same_stream():
    """Calls of one to a few numbers end inside the ziggurat's rejections (a normal that needs more
    outputs than were drawn for it): the stream goes on as NumPy's, call after call."""
    sizes = np.random.default_rng(0).integers(1, 6, size=40_000)
    fast, numpy_rng = np.random.default_rng(9), np.random.default_rng(9)
    drawn = np.concatenate([standard_normals(fast, int(k)) for k in sizes])
    np.testing.assert_array_equal(drawn, numpy_rng.standard_normal(int(sizes.sum())))
    assert fast.standard_normal() == numpy_rng.standard_normal()


def test_other_draws_between_calls_follow_on():
    fast, numpy_rng = np.random.default_rng(3).spawn(1)[0], np.random.default_rng(3).spawn(1)[0]
    for rng in (fast, numpy_rng):
        rng.random(3)
    np.testing.assert_array_equal(standard_normals(fast, (5, 3)), numpy_rng.standard_normal((5, 3)))
    assert fast.random() == numpy_rng.random()
    assert standard_normals(fast, (0, 3)).shape == (0, 3)


def test_drawn_into_views_of_one_block_as_into_arrays_of_their_own():
    """``out`` (a sensor noise table, a view of one allocation) is filled in place, table after
    table as NumPy's ``standard_normal(out=...)`` would; an array the draw could not fill in place
    is refused."""
    from airshipsim.memory import arrays_in_one_block

    fast, numpy_rng = np.random.default_rng(5), np.random.default_rng(5)
    tables = arrays_in_one_block([(1001, 6), (1001, 3), (7, 3)], fill=np.nan)
    for table in tables:
        assert standard_normals(fast, out=table) is table
        np.testing.assert_array_equal(table, numpy_rng.standard_normal(table.shape))
    assert fast.bit_generator.state == numpy_rng.bit_generator.state
    assert tables[0].base is tables[2].base  # one allocation
    with pytest.raises(ValueError, match="C-contiguous float64"):
        standard_normals(fast, out=np.empty((4, 6))[:, ::2])


def test_another_bit_generator_is_refused_by_name():
    with pytest.raises(TypeError, match="PCG64 generator.*not MT19937"):
        standard_normals(np.random.Generator(np.random.MT19937(1)), 4)
