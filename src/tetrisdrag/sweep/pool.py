"""The local process pool a sweep runs on by default, and stopping it on Ctrl-C."""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import threading
import time


def local_pool(workers: int) -> cf.ProcessPoolExecutor:
    """The process pool :meth:`Sweep.run` uses by default ("spawn": numba and fork mix badly)."""
    return cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=_init_worker, initargs=(os.getpid(),))


def _init_worker(parent: int):
    # Ctrl-C reaches the whole process group; the parent alone decides what it means.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()


def _exit_with_parent(parent: int):
    # A parent killed by SIGKILL cannot stop its workers: without this they
    # would finish their run and then wait for work forever.
    while os.getppid() == parent:
        time.sleep(0.5)
    os._exit(1)


def cancel(futures):
    """Cancel the futures not started (an executor that is not ours keeps running)."""
    for future in futures:
        future.cancel()


def stop_workers(pool: cf.ProcessPoolExecutor):
    """Terminate the local pool's workers at once."""
    # Runs in flight are lost anyway (the next run redoes them); without this
    # the pool's shutdown would wait for them.  The pool then fails the
    # pending futures itself (cancelling them first makes Python 3.11's pool
    # raise InvalidStateError).  Python 3.14 has a public method for this.
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list(pool._processes.values()):
        process.terminate()
