"""`--executor ray`: the suites' groups on Ray actors, from a local cluster to many machines.

Use `RayExecutor(jobs, address, threads)` through `evaluation.executors.make_executor`. ``jobs``
actors (``threads`` CPUs and OpenCV threads each, default 1) each hold a `WorkerState`, so a
suite's context (worlds, renderers, graphs) is set up once per actor and kept across the groups
it runs; each actor has at most two groups in flight. The code and its bundled data (scene textures, hri/*/data) reach every node through
Ray's runtime environment (``working_dir`` = this source tree), so no shared file system is
needed; paths under the driver's tree in cases and options are rewritten to the actor's copy
and back in its rows, so rows match the local pool's.

Faults: an actor that dies (process killed, out of memory, node lost) is replaced and its groups
run again on another actor, at most `ATTEMPTS` times each; seeds are per case, so a rerun gives
the same rows. A group that raises is not retried: `GroupFailed` (InputError passes as is).
"""

from __future__ import annotations

import os
import socket
import time
from pathlib import Path
from typing import Iterator

from hri.errors import InputError

try:
    import ray
    from ray.exceptions import OutOfMemoryError, RayActorError, RayTaskError
except ModuleNotFoundError:
    raise InputError("--executor ray: Ray is not installed; pip install -e '.[ray]'") from None
from evaluation.executors import GroupFailed, Work
from evaluation.executors.worker import GroupResult, init_worker_process
from evaluation.suite import SuiteOptions

SOURCE_ROOT = Path(__file__).resolve().parents[2]  # the tree shipped as working_dir
EXCLUDES = ["/.venv", "/.cache", "/runs", "/build", ".git", "__pycache__", "*.egg-info", ".pytest_cache"]
ATTEMPTS = 3  # runs of one group whose actor died before it is given up
IN_FLIGHT = 2  # groups submitted to one actor at a time
CONNECT_TIMEOUT_S = 5.0
READY_TIMEOUT_S = 300.0  # no actor started for this long (and none working): the cluster is too small


class _Actor:
    """One Ray worker: its WorkerState (one suite context) across groups; named in rows as
    "<node ip>:<node id[:8]>:<pid>" (two nodes on one host differ by node id)."""

    def __init__(self, threads: int):
        self._state = init_worker_process(threads)  # as many threads as the CPUs the actor holds
        node = ray.get_runtime_context().get_node_id()
        self._name = f"{ray.util.get_node_ip_address()}:{node[:8]}:{os.getpid()}"

    def ready(self) -> tuple[str, str]:
        """(worker name, this actor's copy of the source tree)."""
        return self._name, str(SOURCE_ROOT)

    def run_group(self, ref: str, cases: list[dict], options: SuiteOptions) -> GroupResult:
        result = self._state.run_group(ref, cases, options)
        result.worker = self._name
        return result

    def close(self) -> None:
        self._state.close()


def relocate(obj, old: str, new: str):
    """``obj`` with every str/Path under directory ``old`` moved under ``new`` (dicts, lists,
    tuples and SuiteOptions walked); everything else as is."""
    if old == new:
        return obj
    if isinstance(obj, (str, Path)):
        s = str(obj)
        if s == old or s.startswith(old + os.sep):
            moved = new + s[len(old):]
            return Path(moved) if isinstance(obj, Path) else moved
        return obj
    if isinstance(obj, dict):
        return {k: relocate(v, old, new) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return type(obj)(relocate(v, old, new) for v in obj)
    if isinstance(obj, SuiteOptions):
        return SuiteOptions(obj.seed, obj.quick, relocate(obj.scenes, old, new), obj.descriptors,
                            relocate(obj.extra, old, new))
    return obj


def _check_reachable(address: str) -> None:
    """InputError unless something listens at a HOST:PORT or ray://HOST:PORT address (Ray's own
    connect retries for minutes)."""
    if address == "auto":
        return
    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not host or not port.isdigit():
        raise InputError(f"--address {address}: expected auto, HOST:PORT or ray://HOST:PORT")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as err:
        raise InputError(f"--address {address}: no Ray cluster there ({err.strerror or err})") from None


class RayExecutor:
    """``jobs`` Ray actors on the cluster at ``address`` ("auto", HOST:PORT, ray://HOST:PORT), or on
    a local cluster of ``jobs`` x ``threads`` CPUs started here (and shut down by `close`) when it
    is None. Each actor reserves ``threads`` CPUs (default 1) and runs OpenCV on that many threads.
    A process already connected (``ray.init`` by its caller) keeps that connection and its runtime
    environment, and `close` leaves it connected."""

    def __init__(self, jobs: int, address: str | None = None, threads: int | None = None):
        if jobs < 1:
            raise InputError(f"--jobs {jobs}: must be at least 1")
        if threads is not None and threads < 1:
            raise InputError(f"threads per worker {threads}: must be at least 1")
        self.jobs = jobs
        self.threads = threads or 1
        self._started = False
        if not ray.is_initialized():
            runtime_env = {"working_dir": str(SOURCE_ROOT), "excludes": EXCLUDES,
                           "env_vars": {k: os.environ.get(k, "egl") for k in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}}
            if address is not None:
                _check_reachable(address)
            try:
                ray.init(address=address or "local", num_cpus=jobs * self.threads if address is None else None, runtime_env=runtime_env,
                         include_dashboard=False, logging_level="warning", log_to_driver=False)
            except ConnectionError as err:
                raise InputError(f"--address {address}: {err}") from None
            self._started = True
        self._remote = ray.remote(num_cpus=self.threads, max_restarts=0, max_task_retries=0)(_Actor)
        self._actors: list = [self._remote.remote(self.threads) for _ in range(jobs)]
        self._ready: dict[int, tuple[str, str]] = {}  # actor index -> (name, source root)
        self._pings = {a.ready.remote(): i for i, a in enumerate(self._actors)}
        self.worker_roots: list[str] = []  # source roots the actors reported (tests check the runtime env)

    def _replace(self, i: int) -> None:
        """Kill actor ``i`` (it died or is unreachable) and start a new one in its place."""
        try:
            ray.kill(self._actors[i], no_restart=True)
        except Exception:  # already gone
            pass
        self._ready.pop(i, None)
        self._actors[i] = self._remote.remote(self.threads)
        self._pings[self._actors[i].ready.remote()] = i

    def run(self, work: list[Work], options: SuiteOptions) -> Iterator[tuple[Work, GroupResult]]:
        here = str(SOURCE_ROOT)
        queue = [(w, 0) for w in reversed(work)]  # (work, runs so far); pop() takes the next
        pending: dict = {}  # ObjectRef -> (work, runs, actor index, actor, its source root)
        idle_since = time.monotonic()
        while queue or pending:
            load = {i: 0 for i in self._ready}
            for _, _, i, actor, _ in pending.values():
                if i in load and actor is self._actors[i]:
                    load[i] += 1
            for i in sorted(load, key=load.get):
                root = self._ready[i][1]
                while queue and load[i] < IN_FLIGHT:
                    item, runs = queue.pop()
                    actor = self._actors[i]
                    fut = actor.run_group.remote(item.ref, relocate(item.cases, here, root), relocate(options, here, root))
                    pending[fut] = (item, runs, i, actor, root)
                    load[i] += 1
            done, _ = ray.wait(list(pending) + list(self._pings), num_returns=1, timeout=10.0)
            if not done:
                if not pending and time.monotonic() - idle_since > READY_TIMEOUT_S:
                    item = queue[-1][0]
                    raise GroupFailed(item.suite, item.cases[0]["case_id"], f"no Ray worker started in "
                                      f"{READY_TIMEOUT_S:.0f} s (cluster: {ray.cluster_resources()})")
                continue
            if done[0] in self._pings:
                i = self._pings.pop(done[0])
                try:
                    self._ready[i] = ray.get(done[0])
                    self.worker_roots.append(self._ready[i][1])
                except (RayActorError, OutOfMemoryError):
                    self._replace(i)
                continue
            item, runs, i, actor, root = pending.pop(done[0])
            idle_since = time.monotonic()
            try:
                result = ray.get(done[0])
            except RayTaskError as err:
                cause = err.cause
                if isinstance(cause, InputError):
                    raise cause from None
                raise GroupFailed(item.suite, item.cases[0]["case_id"], f"{type(cause).__name__}: {cause}") from None
            except (RayActorError, OutOfMemoryError) as err:
                if runs + 1 >= ATTEMPTS:
                    raise GroupFailed(item.suite, item.cases[0]["case_id"], f"its Ray worker died {ATTEMPTS} times: "
                                      f"{str(err).splitlines()[0]}") from None
                if actor is self._actors[i]:
                    self._replace(i)
                queue.append((item, runs + 1))  # next in line, on another actor
                continue
            result.rows = relocate(result.rows, root, here)
            yield item, result

    def close(self) -> None:
        """Tear down the actors' suite contexts, kill the actors; shut Ray down if started here."""
        try:
            ray.get([self._actors[i].close.remote() for i in self._ready], timeout=60)
        except Exception:  # a dead actor has nothing to tear down
            pass
        for actor in self._actors:
            ray.kill(actor, no_restart=True)
        self._actors, self._ready, self._pings = [], {}, {}
        if self._started:
            ray.shutdown()
