"""Workers run OpenCV on the threads the executor gives them, so runs differ only in worker count."""

from __future__ import annotations

import cv2
import pytest

from evaluation.executors import Work, make_executor
from evaluation.suite import SuiteOptions
from hri.errors import InputError
from tests.evaluation.conftest import TINY_REF
from tests.evaluation.tiny_suite import SUITE as TINY

OPTIONS = SuiteOptions(seed=0, extra={"n": 6, "report_threads": True})


def _threads_seen(executor) -> set[int]:
    work = [Work("tiny", TINY_REF, [c]) for c in TINY.cases(OPTIONS)]
    try:
        return {row["cv_threads"] for _, result in executor.run(work, OPTIONS)
                for _, row in result.rows}
    finally:
        executor.close()


def test_pool_workers_take_the_threads_given():
    assert _threads_seen(make_executor("local", 2, threads=3)) == {3}


def test_in_process_run_sets_the_threads_and_gives_them_back():
    before = cv2.getNumThreads()
    cv2.setNumThreads(2)
    try:
        assert _threads_seen(make_executor("local", 1, threads=1)) == {1}
        assert cv2.getNumThreads() == 2
    finally:
        cv2.setNumThreads(before)


def test_threads_below_one_is_refused():
    with pytest.raises(InputError, match="threads per worker 0"):
        make_executor("local", 2, threads=0)
