"""Compilation policy of the simulation core.

``kernel`` compiles a function of the hot path with Numba, cached on disk, and without the
Numba runtime's reference counting (``_nrt=False``).  Such a function cannot allocate (Numba
refuses to compile one that would), which is how the core guarantees that a simulation step
allocates nothing, and it does not pay the atomic reference-count updates that Numba otherwise
emits for every array held in a NamedTuple such as :class:`~airshipsim.model.airship.PlantParams`
(measured: about 15 ns per array member and call).  ``entry`` compiles the loops called from
Python (they receive and return NumPy arrays, which needs the runtime).

Set ``NUMBA_DISABLE_JIT=1`` to run everything as plain Python for debugging and coverage.
"""

from numba import njit


def kernel(function):
    """Compile an allocation-free function of the simulation's inner loop."""
    return njit(cache=True, _nrt=False)(function)


def entry(function):
    """Compile a loop called from Python (may allocate; keep allocations outside its loop)."""
    return njit(cache=True)(function)
