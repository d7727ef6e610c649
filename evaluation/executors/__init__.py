"""Executors: where a suite's groups of cases run. The runner only talks to this protocol.

- `evaluation.executors.local.LocalExecutor` (the default): in this process for ``jobs=1``,
  otherwise a pool of spawned worker processes.
- `evaluation.executors.ray.RayExecutor` (``--executor ray``): Ray actors on a cluster.

The runner hands an executor the `Work` of every suite of the run in one list (suite after suite),
so a worker that runs out of one suite's groups starts on the next suite's while the others finish
theirs: no core idles at a suite's tail. Every executor runs groups through
`evaluation.executors.worker.WorkerState`, which holds one suite context (``suite.setup``) per
worker across the groups it runs (groups are handed out in list order, so a worker switches suite
once), and yields each finished group's `GroupResult` (rows, wall and CPU time, worker name) as it
comes back; the runner stays the single writer of results.sqlite.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Iterator, Protocol

from evaluation.suite import SuiteOptions

if TYPE_CHECKING:
    from evaluation.executors.worker import GroupResult


@dataclass(frozen=True)
class Work:
    """One group of one suite's cases, run in order in one worker: ``suite`` its name, ``ref`` its
    ``module:attribute``, ``cases`` the group's case dicts."""

    suite: str
    ref: str
    cases: list[dict]


class GroupFailed(RuntimeError):
    """A group of cases raised or its worker died; ``case_id`` names the group's first case."""

    def __init__(self, suite: str, case_id: str, cause: str):
        super().__init__(f"suite {suite}: group of case {case_id} failed: {cause}")
        self.suite, self.case_id, self.cause = suite, case_id, cause


class Executor(Protocol):
    def run(self, work: list[Work], options: SuiteOptions) -> Iterator[tuple[Work, "GroupResult"]]:
        """Run every group, starting them in list order; yield ``(work, GroupResult)`` as each
        finishes (any order). Raises `hri.errors.InputError` from a case as is, `GroupFailed` for
        anything else."""
        ...

    def close(self) -> None:
        """Tear down worker contexts and stop the workers."""
        ...


EXECUTORS = ("local", "ray")


def check_executor(name: str, address: str | None) -> None:
    """InputError for an unknown executor name or an --address without Ray (before any set-up)."""
    from hri.errors import InputError

    if name not in EXECUTORS:
        raise InputError(f"--executor {name!r}: unknown executor; choose {' or '.join(EXECUTORS)}")
    if name == "local" and address is not None:
        raise InputError("--address is only for --executor ray")


def make_executor(name: str, jobs: int, address: str | None = None, threads: int | None = None) -> Executor:
    """The executor called ``name`` ("local" or "ray") with ``jobs`` workers of ``threads``
    OpenCV threads each (None: the executor's default, its share of the CPUs)."""
    check_executor(name, address)
    if name == "local":
        from evaluation.executors.local import LocalExecutor

        return LocalExecutor(jobs, threads)
    from evaluation.executors.ray import RayExecutor

    return RayExecutor(jobs, address, threads)
