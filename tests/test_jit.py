"""The compilation policy's tools (``airshipsim.jit``)."""

import numba

from airshipsim.jit import compile_progress


def test_compile_progress_counts_what_numba_compiles_and_says_so():
    lines = []

    @numba.njit
    def twice(x):
        total = 0.0
        for _ in range(3):
            total += x
        return total - x

    with compile_progress(lines.append, every_s=0.001):
        assert twice(3.0) == 6.0
    assert lines[-1].startswith("compiled 1 function in ") and lines[-1].endswith("later runs load them from the cache")
    assert all("now " in line and "twice" in line for line in lines[:-1])  # the ticks name what compiles
    lines.clear()
    with compile_progress(lines.append, every_s=0.001):
        assert twice(4.0) == 8.0  # compiled already: nothing compiles, nothing is said
    assert lines == []
