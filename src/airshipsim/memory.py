"""A worker process's memory: freed arrays kept for the next run instead of given back.

A run allocates some 25 MB of fresh arrays that it frees at its end: the draw's noise tables
and wind table, the metrics' elements.  glibc's ``malloc`` gives such memory back to the kernel
when it is freed (``munmap`` of a block mapped of its own, or a trim of its heap's top once more
than twice the largest such block is free there), so the next run faults every page in again, at
about a microsecond a 4 KiB page on a virtual machine: 1300 to 1800 faults a 3-D-mission run.
:func:`keep_freed_memory` has ``malloc`` serve blocks below :data:`MMAPPED_FROM_BYTES` from its heap
and keep up to :data:`KEPT_BYTES` free at the heap's top (``mallopt``'s ``M_MMAP_THRESHOLD`` and
``M_TRIM_THRESHOLD``): hardly any faults, a run's draw and metrics 2 to 5 ms shorter
(``benchmarks/bench_sweep.py`` prints a run's faults and parts both ways).

The ``airshipsim`` command calls it in its own process, and the pools of ``airshipsim reproduce``
and ``airshipsim sweep`` in each worker process they start
(:func:`airshipsim.reproduce.runner.start_worker`).  Importing airshipsim does not: a Python
program's memory is its own to manage (a program that flies many runs can call it first: a 3-D
mission's ``airshipsim.simulate`` called again took 0.08 s against 0.11 s here,
``benchmarks/bench_closed_loop.py --keep-freed-memory``), and a Dask worker's nanny sets its own.
"""

import ctypes
import sys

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
