"""A pool worker keeps the memory its runs free for its next ones (airshipsim.memory)."""

import subprocess
import sys

import pytest

FAULTS = """
import resource
import numpy as np
from airshipsim.reproduce.runner import start_worker

def faults_of_a_run():  # a run's arrays: ten of 2 MiB (512 pages of 4 KiB each), freed at its end
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    arrays = [np.ones(2**18) for _ in range(10)]
    del arrays
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

default = [faults_of_a_run() for _ in range(3)][-1]
start_worker()
print(default, [faults_of_a_run() for _ in range(3)][-1])
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_a_started_worker_reuses_the_pages_its_last_run_freed():
    # In a process of its own: the setting is process-wide and the test process keeps its own.
    out = subprocess.run([sys.executable, "-c", FAULTS], capture_output=True, text=True, check=True).stdout
    default, kept = map(int, out.split())
    assert default > 4000  # given back to the kernel at each run's end, as glibc does by default
    assert kept < 100
