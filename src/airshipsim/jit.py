"""Compilation policy of the simulation core.

``kernel`` compiles a function of the hot path with Numba, cached on disk, and without the
Numba runtime's reference counting (``_nrt=False``).  Such a function cannot allocate (Numba
refuses to compile one that would), which is how the core guarantees that a simulation step
allocates nothing, and it does not pay the atomic reference-count updates that Numba otherwise
emits for every array held in a NamedTuple such as ``PlantParams``
(per array member and call).  ``entry`` compiles the functions called
from Python that allocate or return NumPy arrays, which needs the runtime.  A kernel that returns
only numbers is called from Python as it is (the loop's, ``closed_loop.loop_kernel``),
with C-contiguous arrays: a wrapper would compile everything it calls once more (Numba compiles
a caller together with the code of its callees), seconds of the first compile each.  Division follows IEEE
(``error_model="numpy"``): a division by zero gives an infinity or a NaN, which the loop's
divergence check reports with the time and the state, instead of raising from inside the loop.

Every compiled function releases the GIL (``nogil=True``): a batch flies its members on threads,
one per core (``airshipsim.sim.batch.batch``), each with its own arrays.

Set ``NUMBA_DISABLE_JIT=1`` to run everything as plain Python for debugging and coverage.

The compiled code is cached in ``~/.cache/airshipsim/numba-<key>`` (``AIRSHIPSIM_CACHE_DIR`` moves
the root; an explicit ``NUMBA_CACHE_DIR`` wins), where the key hashes every source file of the
package and the Numba version.  Numba's own check looks only at the file of the function it
loads, so a kernel that calls a changed function of another module could load stale machine
code; a new key for any change rules that out.
"""

import hashlib
import os
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import numba
from numba import njit

PACKAGE = Path(__file__).resolve().parent


def cache_key() -> str:
    """Hash of every source file of the package and of the Numba version."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(PACKAGE.rglob("*.py")):
        digest.update(path.relative_to(PACKAGE).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _use_cache_dir() -> Path | None:
    """Point Numba's cache at this version's folder (before any kernel is decorated)."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return Path(os.environ["NUMBA_CACHE_DIR"])
    root = Path(os.environ.get("AIRSHIPSIM_CACHE_DIR", Path.home() / ".cache" / "airshipsim"))
    folder = root / f"numba-{cache_key()}"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None  # not writable: Numba's default (beside the sources)
    numba.config.CACHE_DIR = str(folder)
    return folder


CACHE_DIR = _use_cache_dir()


def is_compiled(name: str) -> bool:
    """Whether the compiled code of the function ``name`` is already in the cache (no minute of
    compiling)."""
    return CACHE_DIR is not None and any(CACHE_DIR.rglob(f"*.{name}-*.nbi"))


COMPILING = ("compiling the simulation loop of this kind of flight, once: about a minute on a quiet 2-core "
             "machine, several under load (later runs load it from the cache; progress every 20 s)")
PROGRESS_EVERY_S = 20.0


@contextmanager
def compile_progress(say, every_s: float = PROGRESS_EVERY_S, announce: str | None = COMPILING):
    """While the body runs, count the functions Numba compiles (its ``numba:compile`` events:
    a function loaded from the cache raises none): ``say`` ``announce`` when the first one starts,
    then every ``every_s`` seconds of compiling one line: the time so far, the functions done and
    the one compiling now, with the entry point it compiles for.  At the end, one line of the
    total if anything was compiled."""
    from numba.core import event

    compiling, done, started = [], [0], []

    class Counter(event.Listener):
        def on_start(self, ev):
            if not started:
                started.append(time.monotonic())
                if announce:
                    say(announce)
            compiling.append(ev.data["dispatcher"].py_func.__qualname__)

        def on_end(self, ev):
            compiling.pop()
            done[0] += 1

    stop = threading.Event()

    def tick():
        while not stop.wait(every_s):
            if compiling:
                within = f" (for {compiling[0]})" if len(compiling) > 1 else ""
                say(f"compiling: {time.monotonic() - started[0]:.0f} s, {done[0]} functions done, now "
                    f"{compiling[-1]}{within}")

    ticker = threading.Thread(target=tick, name="airshipsim-compile-progress", daemon=True)
    ticker.start()
    try:
        with event.install_listener("numba:compile", Counter()):
            yield
    finally:
        stop.set()
        ticker.join()
    if done[0]:
        say(f"compiled {done[0]} function{'s' if done[0] != 1 else ''} in {time.monotonic() - started[0]:.0f} s; "
            "later runs load them from the cache")


def kernel(function):
    """Compile an allocation-free function of the simulation's inner loop."""
    return njit(cache=True, _nrt=False, error_model="numpy", nogil=True)(function)


def block(function):
    """A block of the loop's step (observe, law, advance), or a function of the hot path that takes
    the loop's named tuples (the plant's parameters, the gains, a block's work): compiled like
    ``kernel`` and inlined into its caller at Numba's IR level.  A call passes named tuples by
    value, copying every array's descriptor, which as calls would cost a large share of a step.
    LLVM inlines most small kernels by itself; it leaves the 6x6 products of the plant and the law
    (``omega6_M_x`` and the products by ``M`` and ``M^-1``: five call sites each in a step) and the
    divergence check as calls, so they are blocks.  Their row product ``mat6_vec`` stays a kernel:
    LLVM inlines it, and as a block it only lengthens the first compile.  A big function taken
    only once per flight, or only in another mode
    (the continuous RK4 step, the allocation), stays a kernel: inlined into every loop it would
    double the minute of compiling."""
    return njit(cache=True, _nrt=False, inline="always", error_model="numpy", nogil=True)(function)


def entry(function):
    """Compile a loop called from Python (may allocate; keep allocations outside its loop)."""
    return njit(cache=True, nogil=True)(function)


def callback(signature):
    """Compile a C callback of ``signature`` that the loop calls at its address (a baseline's law,
    ``airshipsim.sim.blocks.own_law``), cached on disk and like a ``kernel``: no
    reference counting, IEEE division.  Each is a function of its module: one made by a factory
    is never found in the cache again (Numba keys a closure by the pickle of its variables, which
    differs from one process to the next).  In plain Python (``NUMBA_DISABLE_JIT=1``) the function
    itself: the loop there cannot call a C function, and a compiled law is stepped from Python."""
    if numba.config.DISABLE_JIT:
        return lambda function: function
    return numba.cfunc(signature, cache=True, _nrt=False, error_model="numpy")
