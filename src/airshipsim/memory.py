"""A run's memory: arrays written together allocated as one, and a worker process's freed arrays
kept for the next run instead of given back.

NumPy asks the kernel for transparent huge pages on an allocation of 4 MiB or more. A flight's
record (31 MB in 18 fields for the 3-D mission), its sensors' noise tables (6 MB in four), its
gusts' white noise and axes (4.4 MB in five) and its result's derived quantities (5 MB in two) are
each one allocation (``arrays_in_one_block``), so they fault in 2 MiB pages instead of 4 KiB
ones: a fresh ``airshipsim.simulate`` of the 3-D mission then faulted 3.8 to 4.3 thousand pages
instead of 10.1 to 11.2 thousand, and took 0.119 to 0.127 s instead of 0.138 to 0.193 s on the
README's machine (``benchmarks/bench_closed_loop.py`` prints both).  So are the 3-D mission's
path and reference and the gusts' forming filters, which compiled passes fill without
temporary arrays (``airshipsim.guidance.mission``, ``airshipsim.wind.dryden``).

glibc's ``malloc`` gives freed memory back to the kernel (``munmap`` of a block mapped of its own,
or a trim of its heap's top once more than twice the largest such block freed is free there), and
the next run faults it in again.  Its thresholds rise with the largest block freed, so a program
whose runs free blocks that large soon keeps them: a sweep worker's runs faulted 1100 to 1700 pages
each while every noise table was an array of its own, and now none after the first few.
``keep_freed_memory`` sets the thresholds from the start: ``malloc`` serves blocks below
``MMAPPED_FROM_BYTES`` from its heap and keeps up to ``KEPT_BYTES`` free at the heap's top
(``mallopt``'s ``M_MMAP_THRESHOLD`` and ``M_TRIM_THRESHOLD``; ``benchmarks/bench_sweep.py`` prints a
run's faults and parts both ways).

The ``airshipsim`` command calls it in its own process, and the pools of ``airshipsim reproduce``
and ``airshipsim sweep`` in each worker process they start
(``airshipsim.parallel.start_worker``).  Importing airshipsim does not: a Python
program's memory is its own to manage, and a Dask worker's nanny sets its own.
"""

import ctypes
import itertools
import math
import sys

import numpy as np

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's <malloc.h>
MMAPPED_FROM_BYTES = 32 * 2**20  # allocations this large or larger still get an mmap of their own (glibc's maximum)
KEPT_BYTES = 64 * 2**20  # freed memory at the heap's top kept before it is given back


def keep_freed_memory() -> bool:
    """Have glibc's ``malloc`` keep freed memory for this process's next allocations; False where
    there is no glibc ``mallopt`` (macOS, Windows, musl), which leaves the process as it was."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):
        return False
    return bool(mallopt(M_MMAP_THRESHOLD, MMAPPED_FROM_BYTES)) and bool(mallopt(M_TRIM_THRESHOLD, KEPT_BYTES))


def arrays_in_one_block(shapes, fill: float | None = None) -> list[np.ndarray]:
    """Float64 arrays of ``shapes``, each a C-contiguous view of its part of one allocation,
    filled with ``fill`` (None: not written).  One array kept alone keeps the whole block."""
    sizes = [math.prod(shape) for shape in shapes]
    memory = np.empty(sum(sizes)) if fill is None else np.full(sum(sizes), fill)
    ends = itertools.accumulate(sizes)
    return [memory[end - size: end].reshape(shape) for shape, size, end in zip(shapes, sizes, ends)]
