"""A pool worker and the command keep the memory their runs free for the next ones; importing
airshipsim leaves a program's memory as it was (airshipsim.memory)."""

import subprocess
import sys

import pytest

FAULTS = """
import resource
import numpy as np

def faults_of_a_run():  # a run's arrays: ten of 2 MiB (512 pages of 4 KiB each), freed at its end
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    arrays = [np.ones(2**18) for _ in range(10)]
    del arrays
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

SETUP
print([faults_of_a_run() for _ in range(3)][-1])
"""
GIVEN_BACK = 4000  # faults of the third run at least, when glibc gives each run's memory back


def faults_of_the_third_run(setup: str) -> int:
    """In a process of its own: the setting is process-wide, and the test process keeps its own."""
    out = subprocess.run([sys.executable, "-c", FAULTS.replace("SETUP", setup)], capture_output=True, text=True,
                         check=True).stdout
    return int(out)


linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")


@linux
def test_by_default_each_run_faults_its_memory_in_again():
    assert faults_of_the_third_run("") > GIVEN_BACK


@linux
def test_a_started_worker_reuses_the_pages_its_last_run_freed():
    assert faults_of_the_third_run("from airshipsim.parallel import start_worker; start_worker()") < 100


@linux
def test_importing_airshipsim_leaves_the_memory_as_it_was():
    imports = "import airshipsim.cli, airshipsim.sim.simulate, airshipsim.studies.engine"
    assert faults_of_the_third_run(imports) > GIVEN_BACK


def test_the_command_keeps_freed_memory_in_its_own_process(monkeypatch):
    from airshipsim import cli

    calls = []
    monkeypatch.setattr(cli, "keep_freed_memory", lambda: calls.append(True) or True)
    assert cli.main(["scenarios"]) == 0
    assert calls == [True]
