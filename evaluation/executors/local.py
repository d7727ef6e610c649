"""The default executor: groups in this process (``jobs=1``) or in a pool of spawned workers."""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Iterator

from hri.errors import InputError
from evaluation.executors import GroupFailed, Work
from evaluation.executors.worker import GroupResult, WorkerState, init_worker_process
from evaluation.suite import SuiteOptions

_STATE: WorkerState | None = None  # the one WorkerState of a pool worker process


def _exit_with_parent(parent_pid: int) -> None:
    """Worker thread: end this worker when the `hri eval` process is gone (e.g. killed)."""
    while os.getppid() == parent_pid:
        time.sleep(0.5)
    os._exit(1)


def _pool_init(threads: int, parent_pid: int) -> None:
    global _STATE
    threading.Thread(target=_exit_with_parent, args=(parent_pid,), daemon=True).start()
    _STATE = init_worker_process(threads)


def _pool_run(ref: str, cases: list[dict], options: SuiteOptions) -> GroupResult:
    return _STATE.run_group(ref, cases, options)


class LocalExecutor:
    """``jobs`` = 1: every group in this process, in order. ``jobs`` > 1: a spawn process pool
    (MuJoCo EGL contexts are created inside workers) with at most two groups per worker in
    flight, so a kill loses little; a finished group's successor is submitted before its rows
    are handed to the runner. ``threads``: OpenCV and BLAS threads per worker; None: each pool worker gets
    its share of the CPUs (cpu_count // jobs), and ``jobs`` = 1 keeps this process's setting
    (set again at `close`)."""

    def __init__(self, jobs: int, threads: int | None = None):
        if jobs < 1:
            raise InputError(f"--jobs {jobs}: must be at least 1")
        if threads is not None and threads < 1:
            raise InputError(f"threads per worker {threads}: must be at least 1")
        self.jobs = jobs
        self.threads = threads
        self._state = WorkerState() if jobs == 1 else None
        self._pool: ProcessPoolExecutor | None = None
        self._own_threads = None  # this process's OpenCV threads and BLAS limits before a jobs=1 run changed them
        if jobs == 1 and threads is not None:
            import cv2
            from threadpoolctl import threadpool_limits

            self._own_threads = (cv2.getNumThreads(), threadpool_limits(threads))
            cv2.setNumThreads(threads)

    def _get_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            threads = self.threads or max(1, (os.cpu_count() or 1) // self.jobs)
            self._pool = ProcessPoolExecutor(max_workers=self.jobs, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_pool_init, initargs=(threads, os.getpid()))
        return self._pool

    def run(self, work: list[Work], options: SuiteOptions) -> Iterator[tuple[Work, GroupResult]]:
        if self._state is not None:
            for item in work:
                try:
                    result = self._state.run_group(item.ref, item.cases, options)
                except InputError:
                    raise
                except Exception as err:
                    raise GroupFailed(item.suite, item.cases[0]["case_id"], f"{type(err).__name__}: {err}") from err
                yield item, result
            return
        if not work:
            return
        pool = self._get_pool()
        pending = {}
        it = iter(work)
        for item in it:
            pending[pool.submit(_pool_run, item.ref, item.cases, options)] = item
            if len(pending) >= 2 * self.jobs:
                break
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                item = pending.pop(fut)
                try:
                    result = fut.result()
                except InputError:
                    raise
                except BrokenProcessPool as err:
                    raise GroupFailed(item.suite, item.cases[0]["case_id"], "a worker process died (killed, out of "
                                      f"memory or crashed in native code): {err}") from err
                except Exception as err:
                    raise GroupFailed(item.suite, item.cases[0]["case_id"], f"{type(err).__name__}: {err}") from err
                nxt = next(it, None)
                if nxt is not None:  # before handing the result on: the worker never waits for the store
                    pending[pool.submit(_pool_run, nxt.ref, nxt.cases, options)] = nxt
                yield item, result

    def close(self) -> None:
        if self._state is not None:
            self._state.close()
        if self._own_threads is not None:
            import cv2

            cv2.setNumThreads(self._own_threads[0])
            self._own_threads[1].restore_original_limits()
            self._own_threads = None
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
