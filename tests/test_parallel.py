"""The worker pool's processes: they end with their parent, however the parent dies."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="reads /proc (Linux)")

POOL_SCRIPT = textwrap.dedent("""
    import os, sys, time
    from airshipsim.parallel import WorkerPool

    if __name__ == "__main__":
        pool = WorkerPool(2)
        pids = {pool.submit(time.sleep, 0.5) for _ in range(2)}
        for future in pids:
            future.result()
        for _ in range(2):
            pool.submit(time.sleep, 600)  # a chunk that would fly for ten minutes
        print("ready", flush=True)
        time.sleep(600)
""")


def children(pid: int) -> set[int]:
    """The processes ``pid`` started (its workers and multiprocessing's resource tracker)."""
    found = set()
    for task in Path(f"/proc/{pid}/task").iterdir():
        found |= {int(c) for c in (task / "children").read_text().split()}
    return found


def running(pid: int) -> bool:
    """Whether ``pid`` is a live process (a zombie waiting to be reaped is not)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in status


def test_the_workers_and_the_resource_tracker_end_when_the_parent_is_killed(tmp_path):
    script = tmp_path / "pool_script.py"
    script.write_text(POOL_SCRIPT)
    parent = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, cwd=tmp_path)
    try:
        assert parent.stdout.readline().strip() == "ready"
        started = children(parent.pid)
        assert len(started) >= 2  # two workers (and the resource tracker)
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait(timeout=10)
        deadline = time.monotonic() + 10
        while any(running(pid) for pid in started) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [pid for pid in started if running(pid)]
    finally:
        parent.kill()
        for pid in children(parent.pid) if running(parent.pid) else ():
            os.kill(pid, signal.SIGKILL)
