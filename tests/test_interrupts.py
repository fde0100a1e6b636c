"""Ctrl-C and SIGTERM stop a command at a safe point (``airshipsim.interrupts``)."""

import gc
import os
import signal
import time

import pytest

from airshipsim.interrupts import Interrupted, check, finish_first, on_signals, received


def _signal_self(signum):
    os.kill(os.getpid(), signum)
    time.sleep(0.05)  # the handler runs here, in this frame


class _Finalized:
    def __init__(self, signum):
        self.signum = signum

    def __del__(self):
        _signal_self(self.signum)


def test_an_interrupt_raised_in_a_finalizer_stops_the_command_at_the_next_safe_point(capsys):
    steps = []
    with pytest.raises(Interrupted) as stopped, on_signals():
        finalized = _Finalized(signal.SIGTERM)
        del finalized  # the handler raises inside __del__, where Python would swallow it
        gc.collect()
        steps.append("went on")  # the interrupt was swallowed where it landed...
        check()  # ...and stops the command here
        steps.append("past the safe point")
    assert steps == ["went on"] and stopped.value.signum == signal.SIGTERM
    assert received() == ("SIGTERM", 143)
    assert "Exception ignored" not in capsys.readouterr().err


def test_a_section_that_must_finish_finishes_and_then_stops():
    steps = []
    with pytest.raises(Interrupted), on_signals(), finish_first():
        _signal_self(signal.SIGINT)
        steps.append("wrote the file")
    assert steps == ["wrote the file"] and received() == ("Ctrl-C", 130)


def test_outside_a_command_nothing_is_installed():
    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    with on_signals():
        assert signal.getsignal(signal.SIGTERM) is not before[0]
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)) == before
    check()  # not armed: no signal came, and none would stop a user's program here
