"""``python -m airshipsim`` and the ``airshipsim`` command: the command line (``airshipsim.cli``),
with Ctrl-C and SIGTERM handled from before its imports (``airshipsim.interrupts``)."""

import atexit
import os
import sys

import airshipsim.interrupts as interrupts


def command():
    """Run the command line and end the process with its exit status (``airshipsim.cli.main``)."""
    interrupts.install()
    from airshipsim.cli import main

    leave(main())


def leave(status):
    """End the process with ``status``: the exit handlers run (multiprocessing's, Dask's) and the
    output is flushed, and the interpreter's teardown of every module is skipped: it frees
    nothing the system does not, and Numba's alone takes 0.9 s, during which a Ctrl-C would find
    the default handlers back."""
    atexit._run_exitfuncs()  # what sys.exit runs first; os._exit would skip it
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):  # a reader that closed the pipe (| head), a closed stream
            pass
    os._exit(status if isinstance(status, int) else 1)


if __name__ == "__main__":
    command()
