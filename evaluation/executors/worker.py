"""The worker side of every executor: one suite context per worker, kept across groups."""

from __future__ import annotations

import atexit
import importlib
import os
import socket
import time
from dataclasses import dataclass

from hri.errors import InputError
from evaluation.suite import SuiteOptions


def load_suite(ref: str, name: str | None = None):
    """Import the suite object behind ``module:attribute``; InputError if its module does not exist."""
    module_name, _, attr = ref.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as err:
        if err.name == module_name:
            raise InputError(f"suite {name or ref!r}: its module {module_name} does not exist") from None
        raise InputError(f"suite {name or ref!r}: cannot import {module_name}: {err}") from None
    try:
        return getattr(module, attr)
    except AttributeError:
        raise InputError(f"suite {name or ref!r}: {module_name} has no attribute {attr!r}") from None


@dataclass
class GroupResult:
    """One finished group: ``rows`` (case_id, row) in case order; the worker's wall and CPU
    seconds for the group (CPU: this process's, so threads count); ``worker`` "host:pid";
    ``started`` the UNIX time (s) the worker started it (the runner's per-suite wall span)."""

    rows: list[tuple[str, dict]]
    wall_s: float
    cpu_s: float
    worker: str
    started: float = 0.0


def worker_name() -> str:
    """This process's name in the results store: "<host name>:<pid>"."""
    return f"{socket.gethostname()}:{os.getpid()}"


class WorkerState:
    """Holds the context of the suite this worker last ran (``suite.setup(options)``); a group of
    another suite or other options tears it down first (``suite.teardown``), and so does `close`."""

    def __init__(self):
        self._key = None
        self._suite = None
        self._ctx = None

    def run_group(self, ref: str, cases: list[dict], options: SuiteOptions) -> GroupResult:
        """Run one group of cases in order (setting the suite's context up first if needed)."""
        t0, c0, started = time.perf_counter(), time.process_time(), time.time()
        key = (ref, options)
        if key != self._key:
            self.close()
            self._suite = load_suite(ref)
            self._ctx = self._suite.setup(options)
            self._key = key
        rows = [(case["case_id"], self._suite.run_case(case, self._ctx)) for case in cases]
        return GroupResult(rows, time.perf_counter() - t0, time.process_time() - c0, worker_name(), started)

    def close(self) -> None:
        if self._suite is not None:
            suite, ctx = self._suite, self._ctx
            self._key = self._suite = self._ctx = None
            suite.teardown(ctx)


def init_worker_process(threads: int) -> WorkerState:
    """Set-up of a worker process: headless rendering, the threads of OpenCV, of numpy's BLAS and
    of the software rasteriser (Mesa llvmpipe, ``LP_NUM_THREADS``: same pixels at any count)
    bounded to ``threads`` so that workers do not oversubscribe the cores; returns its WorkerState
    (torn down at exit). Call it before the process creates any GL context."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    os.environ.setdefault("LP_NUM_THREADS", str(threads))
    import cv2
    import numpy  # noqa: F401  (loaded, so that its BLAS is limited below)
    from threadpoolctl import threadpool_limits

    cv2.setNumThreads(threads)
    threadpool_limits(threads)  # numpy's BLAS: two workers' spinning BLAS threads share the cores badly
    state = WorkerState()
    atexit.register(state.close)
    return state
