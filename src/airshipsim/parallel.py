"""The worker pool of the reproduction, the sweeps and the tuning studies: spawned processes that
count themselves when they start, leave Ctrl-C to their parent, end when their parent dies, and
keep the memory their runs free for the next ones."""

import os
import signal
import threading
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import current_process, get_context, parent_process
from multiprocessing.connection import wait

from airshipsim.io.errors import InputError
from airshipsim.memory import keep_freed_memory

MAIN_GUARD = ("a Python script that runs a sweep (or the reproduction) in worker processes (more than one "
              "worker, or a LocalCluster) must make that call under 'if __name__ == \"__main__\":', because each "
              "worker process imports the script first (multiprocessing's spawn start method)")
NOT_STARTED = f"no worker process could start (the errors they printed are above); {MAIN_GUARD}"


class WorkerPool(ProcessPoolExecutor):
    """A pool of ``workers`` spawned processes started by ``start_worker``, which count
    themselves in ``started``: a pool that breaks before any worker started is not a run that
    killed its worker, and ``result`` says why rather than flying its tasks again."""

    def __init__(self, workers: int):
        context = get_context("spawn")
        self.started = context.Value("i", 0)
        super().__init__(max_workers=workers, mp_context=context, initializer=start_worker, initargs=(self.started,))

    def result(self, future):
        """``future.result()``; ``InputError`` (``NOT_STARTED``) if the pool broke
        before a single worker started, else its ``BrokenProcessPool``."""
        try:
            return future.result()
        except BrokenProcessPool:
            if self.started.value == 0:
                raise InputError(NOT_STARTED) from None
            raise


def start_worker(started=None):
    """In a worker: Ctrl-C is the parent's to handle; SIGTERM (the parent stopping the pool) ends
    the worker at once and silently, wherever it is (an exception raised there could land inside
    Numba's compiler callbacks and print a traceback); the parent removes any temporary file it
    left (``airshipsim.reproduce.runner.fly_draws``), and a sweep's readers ignore them.  It ends
    when its parent dies (``end_with_parent``).  The memory its runs free is
    kept for the next ones (``airshipsim.memory.keep_freed_memory``).  Counts itself in
    ``started`` (a shared integer, ``WorkerPool``) once started."""
    keep_freed_memory()
    end_with_parent()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if started is not None:
        with started.get_lock():
            started.value += 1


PARENT_DIED_STATUS = 1  # a worker's exit status when it ends because its parent died


def end_with_parent():
    """In a spawned process: a thread that waits on the parent's sentinel (the pipe
    multiprocessing holds open to the parent, which closes when the parent dies, however it dies:
    SIGKILL included) and then ends this process at once.  A worker whose parent was killed would
    else fly its chunk to the end (minutes, hundreds of MB) and wait for tasks forever, and keep
    multiprocessing's resource tracker alive with it."""
    parent = parent_process()
    if parent is None:
        return

    def watch():
        wait([parent.sentinel])
        os._exit(PARENT_DIED_STATUS)

    threading.Thread(target=watch, name="airshipsim-parent-watch", daemon=True).start()


def check_not_in_worker_start(call: str):
    """Refuse ``call`` in a process that multiprocessing is starting: a spawned worker importing
    a script that calls it without the ``__main__`` guard would start the work again (and its
    own pool) there.  ``_inheriting`` is the flag multiprocessing itself checks for this."""
    if getattr(current_process(), "_inheriting", False):
        raise InputError(f"{call} was called while a worker process imported the main script: {MAIN_GUARD}")


def stop_pool(pool: ProcessPoolExecutor):
    """Cancel the pending tasks and terminate the worker processes, and wait for them (the
    executor has no public call for the running ones; ``_processes`` is its table of them)."""
    processes = list((pool._processes or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join(timeout=10)
