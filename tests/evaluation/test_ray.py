"""`--executor ray` end to end on real Ray clusters: a local one started by the executor, and two
nodes on this machine started by `ray start` (without PYTHONPATH, in a temp dir, so their workers
get the code only through the runtime environment). Every process a test starts it stops, by pid
(not `ray stop --force`, which would stop other users' Ray clusters on this machine)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
import ray
from typer.testing import CliRunner

from evaluation import runner, suites
from evaluation.cli import app
from evaluation.executors import GroupFailed, Work
from evaluation.executors.ray import SOURCE_ROOT, RayExecutor, relocate
from evaluation.store import read_workers
from evaluation.suite import SuiteOptions
from hri.errors import InputError
from tests.evaluation.conftest import TINY_REF
from tests.evaluation.test_harness import strip_timing
from tests.evaluation.tiny_suite import SUITE as TINY

REPO = Path(__file__).resolve().parents[2]
RAY = Path(sys.executable).parent / "ray"
ROTATION = {"objects": 1, "angles": [0, 40], "limit_scenes": []}  # 8 frames x sift: a quick real suite
NO_AUTH = {"RAY_AUTH_MODE": "disabled"}  # test clusters and drivers agree on no token


@pytest.fixture(autouse=True)
def _ray_env(monkeypatch):
    monkeypatch.setenv("RAY_AUTH_MODE", "disabled")
    monkeypatch.setattr(suites, "SUITES", {"tiny": TINY_REF, "rotation": suites.SUITES["rotation"]})
    yield
    if ray.is_initialized():  # a failed test must not leave this process connected
        ray.shutdown()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _descendants(pid: int) -> list[int]:
    children: dict[int, list[int]] = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(stat.parent.name))
    out, todo = [], [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


class Node:
    """One `ray start --block` process and everything it spawned."""

    def __init__(self, args: list[str], cwd: str):
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "RAY_ADDRESS")} | NO_AUTH
        self.log = Path(cwd) / f"node-{len(list(Path(cwd).glob('node-*')))}.log"
        self.proc = subprocess.Popen([str(RAY), "start", "--block", "--disable-usage-stats", *args], cwd=cwd, env=env,
                                     stdout=self.log.open("w"), stderr=subprocess.STDOUT, start_new_session=True)
        deadline = time.monotonic() + 120
        while "Ray runtime started" not in self.log.read_text():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise RuntimeError(f"ray start failed: {self.log.read_text()[-2000:]}")
            time.sleep(0.5)

    def stop(self, kill: bool = False) -> None:
        """SIGTERM (ray start stops its processes) or, ``kill``, SIGKILL of the whole tree (a lost node)."""
        pids = _descendants(self.proc.pid)
        if kill:
            for pid in [self.proc.pid, *pids]:
                _signal(pid, signal.SIGKILL)
        else:
            self.proc.terminate()
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        for pid in pids:
            _signal(pid, signal.SIGKILL)


def _signal(pid: int, sig: int) -> None:
    try:
        os.kill(pid, sig)
    except ProcessLookupError:
        pass


@pytest.fixture(scope="module")
def two_nodes():
    """A head and a worker node of one CPU each; yields the head's HOST:PORT and the nodes."""
    tmp = tempfile.mkdtemp(prefix="rayt-", dir="/tmp")  # short: Ray's socket paths are length-limited
    port, client = _free_port(), _free_port()
    nodes = []
    try:
        nodes.append(Node(["--head", "--port", str(port), "--num-cpus", "1", "--temp-dir", tmp,
                           "--include-dashboard", "false", "--ray-client-server-port", str(client)], tmp))  # not 10001
        nodes.append(Node(["--address", f"127.0.0.1:{port}", "--num-cpus", "1",  # not the head's agent port
                           "--dashboard-agent-listen-port", str(_free_port())], tmp))
        yield f"127.0.0.1:{port}", nodes
    finally:
        for node in reversed(nodes):
            node.stop()
        shutil.rmtree(tmp, ignore_errors=True)


@pytest.fixture(scope="module")
def pool_summary(tmp_path_factory):
    """The local executor's summary of tiny + the reduced rotation grid (the reference; in this
    process, as --jobs does not change numbers: tests/evaluation/test_harness.py)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(suites, "SUITES", {"tiny": TINY_REF, "rotation": suites.SUITES["rotation"]})
        out = tmp_path_factory.mktemp("pool") / "run"
        runner.run_eval(_config(), out, jobs=1, progress=False)
    return out


def _config(**extra) -> runner.EvalConfig:
    return runner.EvalConfig(suites=("tiny", "rotation"), descriptors=("sift",), seed=3, extra=ROTATION | extra)


def _same_as_pool(pool: Path, out: Path) -> None:
    a, b = (json.loads((d / "summary.json").read_text()) for d in (pool, out))
    assert strip_timing(a) == strip_timing(b)
    res = CliRunner().invoke(app, ["compare", str(pool), str(out), "--skip-timing", "--tolerance", "0"])
    assert res.exit_code == 0 and "no regressions" in res.output, res.output


def test_mediapipe_works_beside_ray():
    """Ray 2.60 and MediaPipe share protobuf 4.25: a face mesh graph loads and runs with ray imported."""
    import google.protobuf

    from hri.landmarks.face import FaceMeshLandmarker

    assert "ray" in sys.modules and google.protobuf.__version__.startswith("4.")
    with FaceMeshLandmarker(max_faces=1) as mesh:
        assert mesh.detect(np.zeros((120, 160, 3), np.uint8)) == []


def test_relocate_moves_only_paths_under_the_tree():
    opts = SuiteOptions(scenes=(Path("/a/src/scenes/x.toml"), Path("/elsewhere/y.toml")), extra={"f": ["/a/src/m"]})
    moved = relocate(opts, "/a/src", "/ray/pkg")
    assert moved.scenes == (Path("/ray/pkg/scenes/x.toml"), Path("/elsewhere/y.toml"))
    assert moved.extra == {"f": ["/ray/pkg/m"]}
    assert relocate({"p": "/a/srcx/q", "n": 3}, "/a/src", "/b") == {"p": "/a/srcx/q", "n": 3}
    assert relocate(moved, "/ray/pkg", "/a/src") == opts


def test_bad_address_one_line_exit_2(tmp_path):
    address = f"127.0.0.1:{_free_port()}"  # nothing listens there
    t0 = time.monotonic()
    p = subprocess.run([sys.executable, "-m", "evaluation.cli", "eval", "--suite", "rotation", "--quick",
                        "--executor", "ray", "--address", address, "--out", str(tmp_path / "x")],
                       cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)}, capture_output=True, text=True, timeout=60)
    assert time.monotonic() - t0 < 30
    assert p.returncode == 2, p.stderr
    assert len(p.stderr.strip().splitlines()) == 1 and f"--address {address}: no Ray cluster" in p.stderr, p.stderr


@pytest.mark.parametrize("address", ["ray://127.0.0.1:{port}", "no-such-host.invalid:6379", "6379"])
def test_bad_address_is_an_input_error(address):
    address = address.format(port=_free_port())
    t0 = time.monotonic()
    with pytest.raises(InputError, match=f"--address {address}"):
        RayExecutor(1, address)
    assert time.monotonic() - t0 < 30 and not ray.is_initialized()


@pytest.mark.slow
def test_local_cluster_gives_the_pools_summary(tmp_path, pool_summary):
    out = tmp_path / "ray"
    runner.run_eval(_config(), out, jobs=2, progress=False, executor="ray")
    _same_as_pool(pool_summary, out)
    assert not ray.is_initialized()  # the executor shut down the cluster it started
    workers = read_workers(out)["worker"]
    assert workers.str.count(":").eq(2).all()  # "<ip>:<node id>:<pid>"


@pytest.mark.slow
def test_two_nodes_rerun_a_killed_workers_group_with_code_from_the_runtime_env(tmp_path, two_nodes):
    """Both nodes' actors run groups; one dies inside c004 and its group runs again elsewhere.
    A case that raises is not rerun: GroupFailed, or its InputError as is."""
    address, _ = two_nodes
    marker = tmp_path / "die"
    marker.touch()
    options = SuiteOptions(seed=3, extra={"die_once_at": ["c004", str(marker)], "sleep": 0.3})
    cases = TINY.cases(options)
    groups = runner._groups(cases)
    executor = RayExecutor(2, address)
    try:
        results = list(executor.run([Work("tiny", TINY_REF, g) for g in groups], options))
        for kind, error in (("value", GroupFailed), ("input", InputError)):  # a case that raises: no rerun
            bad = SuiteOptions(seed=3, extra={"raise_at": ["c001", kind]})
            with pytest.raises(error, match="case c001 raised on purpose"):
                list(executor.run([Work("tiny", TINY_REF, g) for g in runner._groups(TINY.cases(bad))], bad))
    finally:
        executor.close()
    assert not marker.exists()  # the worker did die in c004
    ids = [case_id for _, r in results for case_id, _ in r.rows]
    assert sorted(ids) == [c["case_id"] for c in cases]  # every case once
    assert len({r.worker.split(":")[1] for _, r in results}) == 2  # rows from both nodes
    assert len(executor.worker_roots) >= 2
    assert all("working_dir_files" in root and root != str(SOURCE_ROOT) for root in executor.worker_roots)


def _count(db: Path) -> int:
    try:
        with sqlite3.connect(db) as con:
            return con.execute("SELECT COUNT(*) FROM results").fetchone()[0]
    except sqlite3.OperationalError:
        return 0


def _driver(out: Path, address: str, sleep: float) -> subprocess.Popen:
    script = (f"from evaluation import suites; suites.SUITES = {{'tiny': {TINY_REF!r}}}; from evaluation import runner; "
              f"runner.run_eval(runner.EvalConfig(suites=('tiny',), seed=3, extra={{'sleep': {sleep}}}), "
              f"__import__('pathlib').Path({str(out)!r}), jobs=2, progress=False, executor='ray', address={address!r})")
    return subprocess.Popen([sys.executable, "-c", script], cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)},
                            stderr=subprocess.DEVNULL)


def _wait_rows(proc: subprocess.Popen, db: Path, n: int, ok=lambda: True) -> None:
    deadline = time.monotonic() + 120
    while not (_count(db) >= n and ok()):
        assert proc.poll() is None and time.monotonic() < deadline, "the run ended or stalled before the kill"
        time.sleep(0.1)


@pytest.mark.slow
def test_driver_killed_then_resume_on_ray_loses_and_duplicates_nothing(tmp_path, two_nodes):
    address, _ = two_nodes
    out = tmp_path / "killed"
    proc = _driver(out, address, 0.5)
    _wait_rows(proc, out / "results.sqlite", 3)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = read_workers(out)
    assert 3 <= len(before) < 12
    cfg = runner.EvalConfig(suites=("tiny",), seed=3, extra={"sleep": 0.5})
    runner.run_eval(cfg, out, jobs=2, resume=True, progress=False, executor="ray", address=address)
    after = read_workers(out)
    assert sorted(after["case_id"]) == [f"c{i:03d}" for i in range(12)]
    assert after.set_index("case_id").loc[before["case_id"], "worker"].tolist() == before["worker"].tolist()
    assert json.loads((out / "summary.json").read_text())["tiny"]["count"] == 12


@pytest.mark.slow
def test_lost_node_has_its_groups_rerun(tmp_path, two_nodes):
    """Last test of the module: it kills the worker node (SIGKILL of its whole process tree)."""
    address, nodes = two_nodes
    out = tmp_path / "lost"
    proc = _driver(out, address, 0.5)
    both = lambda: read_workers(out)["worker"].str.split(":").str[1].nunique() == 2  # noqa: E731
    _wait_rows(proc, out / "results.sqlite", 2, both)
    nodes[1].stop(kill=True)
    nodes.pop()
    assert proc.wait(timeout=150) == 0
    workers = read_workers(out)
    assert sorted(workers["case_id"]) == [f"c{i:03d}" for i in range(12)]  # every case once
    assert workers["worker"].str.split(":").str[1].nunique() == 2  # rows from both nodes' workers
