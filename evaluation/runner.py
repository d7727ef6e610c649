"""`hri eval`: runs suites case by case (optionally in a process pool), stores every row, then
writes summary.json, report.md and plots into the run folder and checks gates.

Numbers do not depend on --jobs: every case carries its own seed, rows are read back sorted by
case_id before summarising, and nothing but timings (keys ``*_ms*`` / ``time*``) may differ.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import math
import multiprocessing
import os
import time
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import asdict, dataclass, field
from datetime import datetime, timezone
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

from hri.errors import InputError  # noqa: E402
from evaluation import suites as suite_registry  # noqa: E402
from evaluation.gates import GateOutcome, check_gates, load_gates  # noqa: E402
from evaluation.store import ResultStore, config_hash, git_state, utc_now  # noqa: E402
from evaluation.suite import SuiteOptions  # noqa: E402

REPO_ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class EvalConfig:
    """Everything that determines a run's numbers (stored in the runs table; reused by --resume)."""

    suites: tuple[str, ...]
    scenes: tuple[str, ...] = ()
    descriptors: tuple[str, ...] = ()
    seed: int = 0
    quick: bool = False
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        d = asdict(self)
        d["suites"], d["scenes"], d["descriptors"] = list(self.suites), list(self.scenes), list(self.descriptors)
        return d

    @classmethod
    def from_json(cls, d: dict) -> "EvalConfig":
        return cls(suites=tuple(d["suites"]), scenes=tuple(d["scenes"]), descriptors=tuple(d["descriptors"]),
                   seed=int(d["seed"]), quick=bool(d["quick"]), extra=dict(d.get("extra", {})))

    def options(self) -> SuiteOptions:
        return SuiteOptions(seed=self.seed, quick=self.quick, scenes=tuple(Path(s) for s in self.scenes),
                            descriptors=self.descriptors, extra=dict(self.extra))

    def hashed(self) -> dict:
        """The config plus the sha256 of each scene file's bytes (a changed scene changes the hash)."""
        d = self.to_json()
        d["scene_sha256"] = [hashlib.sha256(Path(s).read_bytes()).hexdigest() for s in self.scenes]
        return d


@dataclass
class EvalResult:
    """What a finished `hri eval` produced."""

    out_dir: Path
    summary: dict
    gate_outcomes: list[GateOutcome]

    @property
    def failed(self) -> list[GateOutcome]:
        return [o for o in self.gate_outcomes if o.status == "failed"]


def default_out_dir() -> Path:
    """runs/<UTC timestamp>/ under the current directory."""
    return Path("runs") / datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%SZ")


def suite_ref(name: str) -> str:
    """The `module:attribute` reference of a registered suite; InputError for an unknown name."""
    if name not in suite_registry.SUITES:
        raise InputError(f"--suite {name!r}: unknown suite; available: {', '.join(suite_registry.SUITES)}")
    return suite_registry.SUITES[name]


_LOADED: dict[str, object] = {}


def load_suite(ref: str, name: str | None = None):
    """Import the suite object behind `module:attribute`; InputError if its module does not exist."""
    if ref not in _LOADED:
        module_name, _, attr = ref.partition(":")
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as err:
            if err.name == module_name:
                raise InputError(f"suite {name or ref!r}: its module {module_name} does not exist (yet); "
                                 "pass --suite for the suites that do") from None
            raise InputError(f"suite {name or ref!r}: cannot import {module_name}: {err}") from None
        _LOADED[ref] = getattr(module, attr)
    return _LOADED[ref]


def _exit_with_parent(parent_pid: int) -> None:
    """Worker thread: end this worker when the `hri eval` process is gone (e.g. killed)."""
    while os.getppid() == parent_pid:
        time.sleep(0.5)
    os._exit(1)


def _worker_init(threads: int, parent_pid: int) -> None:
    """Pool worker set-up: exit with the parent; bound OpenCV's threads so that workers do not
    oversubscribe the cores."""
    import threading

    threading.Thread(target=_exit_with_parent, args=(parent_pid,), daemon=True).start()
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    try:
        import cv2

        cv2.setNumThreads(threads)
    except ImportError:
        pass


def _run_group(ref: str, cases: list[dict], options: SuiteOptions) -> list[tuple[str, dict]]:
    """Run one group of cases in order (in a worker or in-process); returns (case_id, row) pairs."""
    suite = load_suite(ref)
    return [(case["case_id"], suite.run_case(case, options)) for case in cases]


def _groups(cases: list[dict]) -> list[list[dict]]:
    """Cases grouped by their optional `group` key, groups and cases in first-seen order."""
    groups: dict[str, list[dict]] = {}
    for i, case in enumerate(cases):
        groups.setdefault(str(case.get("group", f"\0{i}")), []).append(case)
    return list(groups.values())


def _clean(obj):
    """Replace non-finite floats by None so summary.json is strict JSON."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def _make_progress():
    from rich.console import Console
    from rich.progress import (BarColumn, MofNCompleteColumn, Progress, SpinnerColumn, TextColumn,
                               TimeElapsedColumn, TimeRemainingColumn)

    return Progress(SpinnerColumn(), TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
                    TextColumn("elapsed"), TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                    console=Console(stderr=True))


def _execute(store: ResultStore, name: str, ref: str, todo: list[dict], options: SuiteOptions,
             jobs: int, pool: ProcessPoolExecutor | None, progress, task) -> None:
    """Run the cases still to do, committing each row to the store as its group finishes."""
    groups = _groups(todo)

    def commit(results: list[tuple[str, dict]]) -> None:
        for case_id, row in results:
            store.add(name, case_id, row)
        if progress is not None:
            progress.advance(task, len(results))

    if pool is None:
        for group in groups:
            try:
                results = _run_group(ref, group, options)
            except InputError:
                raise
            except Exception as err:
                raise RuntimeError(f"suite {name}: case {group[0]['case_id']} failed: {err}") from err
            commit(results)
        return
    pending = {}
    it = iter(groups)
    for group in it:  # keep at most 2 groups per worker in flight so a kill loses little
        pending[pool.submit(_run_group, ref, group, options)] = group
        if len(pending) >= 2 * jobs:
            break
    while pending:
        done, _ = wait(pending, return_when=FIRST_COMPLETED)
        for fut in done:
            group = pending.pop(fut)
            try:
                commit(fut.result())
            except InputError:
                raise
            except Exception as err:
                raise RuntimeError(f"suite {name}: case {group[0]['case_id']} failed: {err}") from err
            nxt = next(it, None)
            if nxt is not None:
                pending[pool.submit(_run_group, ref, nxt, options)] = nxt


def run_eval(config: EvalConfig, out_dir: Path, jobs: int = 1, gates_path: Path | None = None,
             resume: bool = False, progress: bool = True) -> EvalResult:
    """Run `config`'s suites into `out_dir`; see the module docstring. Raises InputError on bad input."""
    if jobs < 1:
        raise InputError(f"--jobs {jobs}: must be at least 1")
    refs = {name: suite_ref(name) for name in config.suites}
    for s in config.scenes:
        if not Path(s).is_file():
            raise InputError(f"--scene {s}: file not found")
    gates = load_gates(gates_path) if gates_path is not None else []
    suites = {name: load_suite(ref, name) for name, ref in refs.items()}
    options = config.options()
    # Enumerate every suite's cases before running anything, so bad options fail fast.
    cases = {name: suite.cases(options) for name, suite in suites.items()}
    for name, cs in cases.items():
        ids = [c["case_id"] for c in cs]
        if len(set(ids)) != len(ids):
            raise RuntimeError(f"suite {name}: case_ids are not unique")

    out_dir = Path(out_dir)
    t0, started = time.monotonic(), utc_now()
    with ResultStore(out_dir) as store:
        stored = store.first_config()
        if stored is not None and not resume:
            raise InputError(f"--out {out_dir}: already holds a run; pass --resume {out_dir} to continue it "
                             "or choose another --out")
        if stored is not None and stored != json.loads(json.dumps(config.hashed())):
            raise InputError(f"--resume {out_dir}: the stored run was started with a different configuration")
        store.start_run(config.hashed(), config.seed, config.quick, jobs, REPO_ROOT)
        done = {name: store.done_ids(name) for name in cases}
        todo = {name: [c for c in cs if c["case_id"] not in done[name]] for name, cs in cases.items()}
        pool = None
        if jobs > 1 and any(todo.values()):
            ctx = multiprocessing.get_context("spawn")  # MuJoCo EGL contexts are created inside workers
            threads = max(1, (os.cpu_count() or 1) // jobs)
            pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_worker_init,
                                       initargs=(threads, os.getpid()))
        bar = _make_progress() if progress else None
        try:
            if bar is not None:
                bar.start()
            for name in config.suites:
                task = bar.add_task(name, total=len(cases[name]), completed=len(cases[name]) - len(todo[name])) \
                    if bar is not None else None
                _execute(store, name, refs[name], todo[name], options, jobs, pool, bar, task)
        finally:
            if bar is not None:
                bar.stop()
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)
        # Only the rows of this configuration's cases (a suite's code may have changed since a
        # resumed run started; rows of cases it no longer has are kept in the store, not summarised).
        wanted = {name: {c["case_id"] for c in cs} for name, cs in cases.items()}
        rows = {name: [r for r in store.rows(name) if r["case_id"] in wanted[name]] for name in config.suites}
    commit, _ = git_state(REPO_ROOT)
    summary: dict = {"run": {
        "seed": config.seed, "quick": config.quick, "suites": list(config.suites),
        "scenes": list(config.scenes), "descriptors": list(config.descriptors),
        "config_hash": config_hash(config.hashed()), "git_commit": commit,
        "time_started_utc": started, "time_wall_s": None, "time_finished_utc": None,
    }}
    for name, suite in suites.items():
        summary[name] = suite.summarize(rows[name], options)
    outcomes = check_gates(gates, summary, config.quick)
    summary["gates"] = {
        "passed": not any(o.status == "failed" for o in outcomes),
        "failed": [o.gate.label for o in outcomes if o.status == "failed"],
        "skipped": [o.gate.label for o in outcomes if o.status == "skipped"],
        "checked": sum(o.status != "skipped" for o in outcomes),
        "file": None if gates_path is None else str(gates_path),
    }
    sections = [suite.report(rows[name], summary[name], out_dir) for name, suite in suites.items()]
    summary["run"]["time_wall_s"] = round(time.monotonic() - t0, 3)
    summary["run"]["time_finished_utc"] = utc_now()
    summary = _clean(summary)
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, allow_nan=False) + "\n")
    (out_dir / "report.md").write_text(_report_md(summary, outcomes, sections, jobs))
    return EvalResult(out_dir, summary, outcomes)


def _report_md(summary: dict, outcomes: list[GateOutcome], sections: list[str], jobs: int) -> str:
    run = summary["run"]
    lines = [
        "# Evaluation report", "",
        f"- suites: {', '.join(run['suites'])}; seed {run['seed']}; quick: {run['quick']}; jobs: {jobs}",
        f"- git commit: {run['git_commit'] or 'none'}; config hash: {run['config_hash']}",
        f"- started {run['time_started_utc']}, finished {run['time_finished_utc']}, wall time {run['time_wall_s']:.1f} s",
        "",
    ]
    if outcomes:
        lines += ["## Gates", "", "| gate | value | status |", "| --- | --- | --- |"]
        for o in outcomes:
            val = "" if o.actual is None else (f"{o.actual:.4g}" if isinstance(o.actual, (int, float)) else str(o.actual))
            lines.append(f"| `{o.gate.label}` | {val} | {o.status}{' (' + o.reason + ')' if o.reason else ''} |")
        lines.append("")
    return "\n".join(lines + [s.rstrip() + "\n" for s in sections])
