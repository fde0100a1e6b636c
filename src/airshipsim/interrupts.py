"""Ctrl-C and SIGTERM stop a command at a safe point, every time, with one line.

A signal's handler runs between two bytecodes of the main thread, wherever it is.  An exception
raised there can land in a finalizer (Python prints it as "Exception ignored" and goes on: the
command finishes and exits 0), or in the middle of a file's write.  So the handler installed by
``on_signals`` (the command line's) always records the signal first, and:

* raises ``Interrupted`` at once, unless a section that must finish is running (``finish_first``:
  a writer writing and renaming its file), which raises it as it ends;
* an ``Interrupted`` swallowed by a finalizer is silenced (``sys.unraisablehook``, with what
  finalizers raise once the command is stopping), and stops the command at its next safe point
  (``check``: after a flight, after a file is written) or, at the latest, when the command
  returns (``received``, read by ``airshipsim.cli.main``).

Outside ``on_signals`` (a user's Python program) nothing is installed and nothing changes.
"""

import signal
import sys
from contextlib import contextmanager

STOPPED_BY = {signal.SIGINT: ("Ctrl-C", 130), signal.SIGTERM: ("SIGTERM", 143)}  # name, exit status


class Interrupted(BaseException):
    """A Ctrl-C or SIGTERM, raised where the command can stop (a ``BaseException``, as
    ``KeyboardInterrupt``: no ``except Exception`` of a run catches it)."""

    def __init__(self, signum: int):
        super().__init__(STOPPED_BY[signum][0])
        self.signum = signum


class _State:
    received: int | None = None  # the first signal of the command
    armed = False  # a command runs under on_signals: a signal stops it
    finishing = 0  # depth of the finish_first sections running


def _handle(signum, frame):
    if _State.received is None:
        _State.received = signum
    if _State.armed and not _State.finishing:
        raise Interrupted(signum)


def _quiet_interrupts(unraisable, default=sys.unraisablehook):
    """``sys.unraisablehook``: an ``Interrupted`` raised in a finalizer is recorded already
    (``_State.received``) and printed by the command once, and so is what a finalizer raises once
    the command is stopping (an object the interrupt left half-built, such as llvmlite's, fails
    in its ``__del__``); anything else as Python prints it."""
    if not isinstance(unraisable.exc_value, Interrupted) and _State.received is None:
        default(unraisable)


def check() -> None:
    """A safe point: raise ``Interrupted`` if a signal came (and was swallowed where it landed)."""
    if _State.armed and _State.received is not None and not _State.finishing:
        raise Interrupted(_State.received)


@contextmanager
def finish_first():
    """A section that an interrupt does not cut (a writer's write and rename): a signal that
    comes meanwhile is raised as it ends, when its file is whole and in place."""
    _State.finishing += 1
    try:
        yield
    finally:
        _State.finishing -= 1
    check()


def install() -> dict:
    """Install the handler for Ctrl-C and SIGTERM (and the hook that silences an interrupt in a
    finalizer); returns the handlers it replaced.  Until ``on_signals`` arms it, it only records
    the signal: the command's process installs it before its imports, so that a Ctrl-C while they
    run stops the command as it starts, with its one line.  A SIGINT ignored when the process
    started (``nohup``, a background job) stays ignored."""
    signums = [s for s in STOPPED_BY if signal.getsignal(s) is not signal.SIG_IGN]
    previous = {s: signal.signal(s, _handle) for s in signums}
    previous[None] = sys.unraisablehook
    sys.unraisablehook = _quiet_interrupts
    return previous


@contextmanager
def on_signals(restore: bool = True):
    """Run a command under these rules (``airshipsim.cli.main``), from a signal ``install``
    recorded already if it was installed first.  ``restore``: put the previous handlers back on
    leaving; the command's own process keeps them, so that a signal after the command returned (in
    the interpreter's shutdown) is recorded, not a traceback."""
    if signal.getsignal(signal.SIGTERM) is not _handle:
        _State.received = None
    previous = install()
    _State.armed, _State.finishing = True, 0
    try:
        check()
        yield
    finally:
        _State.armed = False
        if restore:
            sys.unraisablehook = previous.pop(None)
            for signum, handler in previous.items():
                signal.signal(signum, handler)


def received() -> tuple[str, int] | None:
    """``(name, exit status)`` of the signal that came during the command, or None."""
    return STOPPED_BY[_State.received] if _State.received is not None else None
