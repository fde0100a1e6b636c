"""Standard normal numbers: NumPy's own, bit for bit, drawn in about half the time.

A turbulent run with sensor noise draws most of a million standard normal numbers (the gusts'
white noise, the sensors' noise tables).  ``Generator.standard_normal``, and Numba's compiled copy
of it, call the bit generator through a function pointer between the ziggurat's steps for each
number and branch on its random sign, which the processor mispredicts half the time.
``standard_normals`` draws the generator's 64-bit outputs a block at a time (through the same
pointer) and then runs NumPy's ziggurat over the block, the sign taken from a table: the same
numbers bit for bit, the generator left where NumPy's draw would leave it, in about half the
time (``benchmarks/bench_batch.py`` prints both for a 3-D mission member's 0.70 M numbers).

The ziggurat is NumPy's ``random_standard_normal`` (``numpy/random/src/distributions``), with its
tables as Numba copies them (``numba.np.random._constants``); ``next_double`` of a PCG64
generator is ``(next_uint64 >> 11) * 2**-53``.  ``tests/test_normals.py`` holds the draw to
NumPy's, number for number, over millions of numbers and every cut of them into calls.
"""

import numpy as np
from numba.np.random._constants import fi_double, ki_double, wi_double, ziggurat_nor_inv_r, ziggurat_nor_r
from numba.np.random.generator_core import next_uint64

from airshipsim.jit import entry, kernel

RAW_BLOCK = 4096  # outputs drawn before the ziggurat runs over them (32 KiB; 256 to 16384 alike)
SIGNS = np.array([1.0, -1.0])  # the sign bit's factor: x * -1.0 is -x exactly
TO_DOUBLE = 1.0 / 9007199254740992.0  # 2**-53: a PCG64 double from the top 53 bits of an output


def standard_normals(rng: np.random.Generator, shape=(), out: np.ndarray | None = None) -> np.ndarray:
    """``rng.standard_normal(shape, out=out)``, bit for bit, leaving ``rng`` where that call leaves
    it (``rng`` a PCG64 generator, as ``np.random.default_rng`` and its ``spawn`` make); ``out``, if
    given, a C-contiguous float64 array, is filled and returned (``shape`` is then its own)."""
    if not isinstance(rng.bit_generator, np.random.PCG64):
        raise TypeError(f"standard_normals: needs a PCG64 generator (np.random.default_rng), "
                        f"not {type(rng.bit_generator).__name__}")
    if out is None:
        out = np.empty(shape)
    elif out.dtype != np.float64 or not out.flags.c_contiguous:
        raise ValueError("standard_normals: out must be a C-contiguous float64 array")
    _fill(rng, out.reshape(-1), np.empty(RAW_BLOCK, dtype=np.uint64))
    return out


@entry
def _fill(rng, out, raw):
    """Fill ``out`` with the ziggurat's normals of ``rng``'s outputs, drawn a block ``raw`` at a
    time.  Each normal still to draw takes at least one output, and the one cut off by the end of
    a block more than that block had left of it: drawing at most as many as remain never takes an
    output NumPy would not.  The cut-off normal's outputs are carried to the next block (a few: a
    tail try needs two, and more than nine of ten succeed)."""
    bitgen = rng.bit_generator
    filled, carried = 0, 0
    while filled < out.shape[0]:
        fresh = min(raw.shape[0] - carried, out.shape[0] - filled)
        for i in range(carried, carried + fresh):
            raw[i] = next_uint64(bitgen)
        filled, used = ziggurat(raw[: carried + fresh], out, filled)
        carried += fresh - used
        for i in range(carried):
            raw[i] = raw[used + i]


@kernel
def ziggurat(raw, out, filled):
    """Fill ``out[filled:]`` with the ziggurat's normals of the 64-bit outputs ``raw``, in order;
    returns ``(filled, used)``: the entries of ``out`` filled and the outputs of ``raw`` their
    normals took.  A normal that needs more outputs than ``raw`` has left is not drawn.

    One pass over the outputs, each an attempt at the next normal: 98.5 % are taken at once; the
    others try the base strip's tail or a wedge, and a rejected try leaves the next output to try
    again (``start`` is where the normal being drawn began): one predictable branch a number in
    the common case, rather than a loop of tries inside a loop of normals."""
    pos, start = 0, 0
    while filled < out.shape[0]:
        if pos >= raw.shape[0]:
            return filled, start
        r = raw[pos]
        pos += 1
        idx = r & 0xFF
        r >>= 8
        rabs = (r >> 1) & 0x000FFFFFFFFFFFFF
        x = np.int64(rabs) * wi_double[idx] * SIGNS[r & 0x1]
        if rabs < ki_double[idx]:  # 98.5 % of the tries
            out[filled] = x
            filled += 1
            start = pos
            continue
        if idx == 0:  # the base strip's tail, from two doubles a try
            while True:
                if pos + 2 > raw.shape[0]:
                    return filled, start
                xx = -ziggurat_nor_inv_r * np.log1p(-((raw[pos] >> 11) * TO_DOUBLE))
                yy = -np.log1p(-((raw[pos + 1] >> 11) * TO_DOUBLE))
                pos += 2
                if yy + yy > xx * xx:
                    break
            out[filled] = -(ziggurat_nor_r + xx) if (rabs >> 8) & 0x1 else ziggurat_nor_r + xx
            filled += 1
            start = pos
            continue
        if pos >= raw.shape[0]:  # a wedge: one double
            return filled, start
        u = (raw[pos] >> 11) * TO_DOUBLE
        pos += 1
        if (fi_double[idx - 1] - fi_double[idx]) * u + fi_double[idx] < np.exp(-0.5 * x * x):
            out[filled] = x
            filled += 1
            start = pos
        # else rejected: the next output tries again
    return filled, pos
