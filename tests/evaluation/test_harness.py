"""`hri eval` / `hri compare` end to end on the tiny test suite: store, resume, jobs, gates, keys."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from evaluation import runner
from evaluation.cli import app
from evaluation.store import read_results, read_runs
from tests.evaluation.conftest import TINY_REF
from hri.errors import InputError

REPO = Path(__file__).resolve().parents[2]


def strip_timing(obj):
    """summary.json without timing keys (*_ms*, time*)."""
    if isinstance(obj, dict):
        return {k: strip_timing(v) for k, v in obj.items() if "_ms" not in k and not k.startswith("time")}
    return obj


def run_tiny(tmp_path, name="run", jobs=1, quick=False, gates=None, **extra):
    cfg = runner.EvalConfig(suites=("tiny",), seed=3, quick=quick, extra=extra)
    return runner.run_eval(cfg, tmp_path / name, jobs=jobs, gates_path=gates, progress=False)


def test_summary_keys_store_and_report(tmp_path, tiny_registered):
    res = run_tiny(tmp_path)
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["tiny"]["count"] == 12
    assert s["run"]["seed"] == 3 and s["run"]["quick"] is False
    assert {"time_started_utc", "time_finished_utc", "time_wall_s", "config_hash"} <= set(s["run"])
    assert s["gates"]["passed"] is True and s["gates"]["failed"] == []
    assert "## tiny" in (tmp_path / "run" / "report.md").read_text()
    df = read_results(tmp_path / "run", "tiny")
    assert list(df["case_id"]) == [f"c{i:03d}" for i in range(12)]
    assert df["value"].mean() == pytest.approx(s["tiny"]["value_mean"])
    runs = read_runs(tmp_path / "run")
    assert len(runs) == 1 and runs.loc[0, "seed"] == 3
    assert {"numpy", "opencv-python-headless"} <= set(json.loads(runs.loc[0, "packages_json"]))
    assert res.summary == s


def test_same_seed_same_summary_and_jobs_do_not_change_numbers(tmp_path, tiny_registered):
    a = run_tiny(tmp_path, "a", jobs=1, sleep=0.05).summary
    b = run_tiny(tmp_path, "b", jobs=2, sleep=0.05).summary
    c = run_tiny(tmp_path, "c", jobs=1, sleep=0.05).summary
    assert strip_timing(a) == strip_timing(b) == strip_timing(c)
    ra = read_results(tmp_path / "a").drop(columns=["pid", "setup_pid", "work_ms"])
    rb = read_results(tmp_path / "b").drop(columns=["pid", "setup_pid", "work_ms"])
    assert ra.equals(rb)
    # The --jobs 2 rows really came from worker processes.
    assert os.getpid() not in set(read_results(tmp_path / "b")["pid"])


def test_other_seed_other_numbers(tmp_path, tiny_registered):
    a = run_tiny(tmp_path, "a").summary
    cfg = runner.EvalConfig(suites=("tiny",), seed=4)
    b = runner.run_eval(cfg, tmp_path / "b", progress=False).summary
    assert a["tiny"]["value_mean"] != b["tiny"]["value_mean"]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}/stat").exists() and Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"


@pytest.mark.parametrize("jobs", [1, 2])
def test_resume_after_kill_loses_and_duplicates_nothing(tmp_path, tiny_registered, jobs):
    out = tmp_path / "killed"
    script = (
        "import sys; from evaluation import suites; "
        "suites.SUITES = {'tiny': 'tests.evaluation.tiny_suite:SUITE'}; "
        "from evaluation import runner; "
        f"runner.run_eval(runner.EvalConfig(suites=('tiny',), seed=3, extra={{'sleep': 0.15}}), "
        f"__import__('pathlib').Path({str(out)!r}), jobs={jobs}, progress=False)"
    )
    proc = subprocess.Popen([sys.executable, "-c", script], cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})
    db = out / "results.sqlite"
    deadline = time.monotonic() + 30
    n = 0
    while time.monotonic() < deadline and proc.poll() is None:
        if db.exists():
            with sqlite3.connect(db) as con:
                try:
                    n = con.execute("SELECT COUNT(*) FROM results").fetchone()[0]
                except sqlite3.OperationalError:
                    n = 0
            if n >= 4:
                break
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = read_results(out)
    assert 4 <= len(before) < 12, "the run must be killed mid-suite"
    killed_pids = set(before["pid"])
    # Pool workers notice that their parent is gone and exit.
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in killed_pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not any(_alive(p) for p in killed_pids)

    # The stored configuration is reused; resuming with it completes the run.
    cfg = runner.EvalConfig(suites=("tiny",), seed=3, extra={"sleep": 0.15})
    with pytest.raises(InputError, match="--resume"):
        runner.run_eval(cfg, out, progress=False)  # not resuming: refuses to overwrite
    with pytest.raises(InputError, match="different configuration"):
        runner.run_eval(runner.EvalConfig(suites=("tiny",), seed=4, extra={"sleep": 0.15}), out,
                        resume=True, progress=False)
    cfg_fast = runner.EvalConfig(suites=("tiny",), seed=3, extra={"sleep": 0.15})
    resumed = runner.run_eval(cfg_fast, out, resume=True, progress=False).summary
    after = read_results(out)
    assert list(after["case_id"]) == [f"c{i:03d}" for i in range(12)]
    # Rows finished before the kill were kept, not recomputed.
    kept = after[after["case_id"].isin(before["case_id"])]
    assert kept["pid"].isin(killed_pids).all()
    assert (after[~after["case_id"].isin(before["case_id"])]["pid"] == os.getpid()).all()
    assert len(read_runs(out)) == 2
    fresh = run_tiny(tmp_path, "fresh", sleep=0.15).summary
    assert strip_timing(resumed) == strip_timing(fresh)


def test_resume_via_cli_reuses_stored_config(tmp_path, tiny_registered):
    run_tiny(tmp_path, "r")
    cli = CliRunner()
    res = cli.invoke(app, ["eval", "--resume", str(tmp_path / "r"), "--jobs", "1"])
    assert res.exit_code == 0, res.output
    assert len(read_results(tmp_path / "r")) == 12
    res = cli.invoke(app, ["eval", "--resume", str(tmp_path / "r"), "--seed", "9"])
    assert isinstance(res.exception, InputError) and "--seed" in str(res.exception)


GATES = """
[[gate]]
key = "tiny.count"
op = ">="
value = 1000
quick = true

[[gate]]
key = "tiny.value_mean"
op = "<"
value = 100
quick = true

[[gate]]
key = "tiny.count"
op = "=="
value = 12
quick = false
name = "full run has 12 cases"

[[gate]]
key = "absent_suite.metric"
op = ">"
value = 0
quick = true
"""


def test_gate_failure_exits_1_and_lists_value_and_threshold(tmp_path, tiny_registered):
    gates = tmp_path / "gates.toml"
    gates.write_text(GATES)
    res = CliRunner().invoke(app, ["eval", "--suite", "tiny", "--out", str(tmp_path / "g"), "--jobs", "1",
                                   "--gates", str(gates)])
    assert res.exit_code == 1
    assert "FAILED tiny.count >= 1000: tiny.count = 12, required >= 1000" in res.output
    assert "1 gate(s) failed" in res.output
    s = json.loads((tmp_path / "g" / "summary.json").read_text())
    assert s["gates"]["passed"] is False
    assert s["gates"]["failed"] == ["tiny.count >= 1000"]
    assert s["gates"]["skipped"] == ["absent_suite.metric > 0"]
    assert s["gates"]["checked"] == 3


def test_quick_run_checks_only_quick_gates(tmp_path, tiny_registered):
    gates = tmp_path / "gates.toml"
    gates.write_text(GATES.replace("value = 1000", "value = 1"))
    res = run_tiny(tmp_path, "q", quick=True, gates=gates)
    assert res.summary["tiny"]["count"] == 6
    assert res.summary["gates"]["passed"] is True  # "== 12" is a full-run gate: not checked
    assert "full run has 12 cases" in res.summary["gates"]["skipped"]


@pytest.mark.parametrize("text, message", [
    ("[[gate]]\nkey = 'a'\nop = '=>'\nvalue = 1\n", "'op' must be one of"),
    ("[[gate]]\nkey = 'a'\nop = '>='\nvalue = 'x'\n", "'value' must be a number"),
    ("[[gate]]\nkey = 'a'\nop = '>='\nvalue = 1\nthreshold = 2\n", "unknown key"),
    ("[[gate]\n", "malformed TOML"),
])
def test_bad_gates_file(tmp_path, tiny_registered, text, message):
    gates = tmp_path / "gates.toml"
    gates.write_text(text)
    with pytest.raises(InputError, match=message):
        run_tiny(tmp_path, gates=gates)


def test_bad_arguments_one_line_exit_2(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    for args, text in ((["--suite", "nope"], "unknown suite"), (["--suite", "rotation", "--jobs", "0"], "--jobs"),
                       (["--scene", str(tmp_path / "missing.toml")], "file not found")):
        p = subprocess.run([sys.executable, "-m", "evaluation.cli", "eval", *args, "--out", str(tmp_path / "x")],
                           cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
        assert p.returncode == 2, (args, p.stderr)
        assert len(p.stderr.strip().splitlines()) == 1 and text in p.stderr, p.stderr


def test_compare_flags_direction_aware_regressions(tmp_path):
    a = {"run": {"time_wall_s": 1.0}, "s": {"rot_err_deg_median": 1.0, "recall": 0.9, "time_ms": {"1": 10.0},
                                             "max_out_of_plane_deg": {"yaw": 50.0}}}
    b_ok = {"run": {"time_wall_s": 9.0}, "s": {"rot_err_deg_median": 0.5, "recall": 0.95, "time_ms": {"1": 10.3},
                                                "max_out_of_plane_deg": {"yaw": 55.0}}}
    b_bad = {"run": {}, "s": {"rot_err_deg_median": 1.2, "recall": 0.8, "time_ms": {"1": 10.0},
                              "max_out_of_plane_deg": {"yaw": 50.0}}}
    for name, s in (("a", a), ("ok", b_ok), ("bad", b_bad)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "summary.json").write_text(json.dumps(s))
    cli = CliRunner()
    res = cli.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "ok")])
    assert res.exit_code == 0, res.output
    assert "no regressions" in res.output and "time_wall_s" not in res.output
    res = cli.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "bad"), "--tolerance", "5"])
    assert res.exit_code == 1
    assert "2 regression(s)" in res.output
    from evaluation.compare import compare_summaries

    flagged = {c.key for c in compare_summaries(a, b_bad, 5.0) if c.regression}
    assert flagged == {"s.rot_err_deg_median", "s.recall"}
    # A 30 % slower time is a regression; a loose tolerance lets it pass.
    slow = json.loads(json.dumps(a))
    slow["s"]["time_ms"]["1"] = 13.0
    assert [c.key for c in compare_summaries(a, slow, 5.0) if c.regression] == ["s.time_ms.1"]
    assert not any(c.regression for c in compare_summaries(a, slow, 50.0))
    res = cli.invoke(app, ["compare", str(tmp_path / "a"), str(tmp_path / "nowhere")])
    assert isinstance(res.exception, InputError)


def test_compare_reads_every_ms_key_as_a_time():
    from evaluation.compare import compare_summaries, lower_is_better

    for key in ("uoi.facing.knn.ms_per_sample", "fusion.time_ms_median.render_ms", "verbal.parse_ms"):
        assert lower_is_better(key), key
    assert not lower_is_better("uoi.speaking.accuracy") and not lower_is_better("gaze.ooi_accuracy")
    assert lower_is_better("fusion.wrong_guess_rate") and lower_is_better("uoi.scenarios_failed")
    assert lower_is_better("pointing.mediapipe.1.22.retry_rate") and lower_is_better("pointing.ooi_ambiguous_rate")
    assert not lower_is_better("fusion.ambiguity_detected_rate")
    a = {"u": {"ms_per_sample": 0.1, "accuracy": 0.9}}
    b = {"u": {"ms_per_sample": 0.5, "accuracy": 0.9}}
    assert [c.key for c in compare_summaries(a, b, 5.0) if c.regression] == ["u.ms_per_sample"]
    assert [c.key for c in compare_summaries(a, b, 5.0, skip_timing=True)] == ["u.accuracy"]


def test_setup_runs_once_per_worker_process(tmp_path, tiny_registered):
    run_tiny(tmp_path, "pool", jobs=2)
    rows = read_results(tmp_path / "pool")
    assert (rows["setup_pid"] == rows["pid"]).all()  # the context was made in the worker that used it
    assert rows["setup_pid"].nunique() <= 2


def test_the_next_suite_starts_while_the_last_group_of_one_finishes(tmp_path, monkeypatch):
    """Five groups of 0.3 s of suite a on two workers: the worker without a fifth group starts on
    suite b instead of waiting; the rows are those of a one-worker run."""
    from evaluation import suites
    from evaluation.executors import Work
    from evaluation.executors.local import LocalExecutor
    from evaluation.suite import SuiteOptions
    from tests.evaluation.tiny_suite import SUITE as TINY

    options = SuiteOptions(seed=3, extra={"n": 15, "sleep": 0.1})
    work = [Work(name, TINY_REF, g) for name in ("a", "b") for g in runner._groups(TINY.cases(options))]
    pool = LocalExecutor(2)
    try:
        for _ in range(10):  # both workers spawned and ready first: one that starts late takes no group of a
            if len({r.worker for _, r in pool.run(work[:4], options)}) == 2:
                break
        results = list(pool.run(work, options))
    finally:
        pool.close()
    a_end = max(r.started + r.wall_s for w, r in results if w.suite == "a")
    b_start = min(r.started for w, r in results if w.suite == "b")
    assert b_start < a_end - 0.1
    monkeypatch.setattr(suites, "SUITES", {"a": TINY_REF, "b": TINY_REF})
    cfg = runner.EvalConfig(suites=("a", "b"), seed=3, extra={"n": 15})
    two = runner.run_eval(cfg, tmp_path / "two", jobs=2, progress=False).summary
    one = runner.run_eval(cfg, tmp_path / "one", jobs=1, progress=False).summary
    assert strip_timing(two) == strip_timing(one) and set(two["run"]["time_by_suite"]) == {"a", "b"}


def test_a_worker_that_dies_names_its_group_keeps_rows_and_resume_finishes(tmp_path):
    """A worker process killed mid-run (here it exits with 9 inside case c007): the CLI prints one
    line naming the group, exits 1, keeps every stored row; --resume runs only what is missing."""
    marker = tmp_path / "die"
    marker.touch()
    out = tmp_path / "run"
    code = ("import sys; from evaluation import suites; "
            f"suites.SUITES = {{'tiny': {TINY_REF!r}}}; from evaluation.cli import main; "
            "sys.argv = ['hri'] + sys.argv[1:]; main()")
    args = [sys.executable, "-c", code, "eval", "--suite", "tiny", "--jobs", "2", "--out", str(out),
            "--set", f'die_once_at=["c007", "{marker}"]']
    first = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert first.returncode == 1, first.stderr
    err = [line for line in first.stderr.splitlines() if line.startswith("error:")]
    assert len(err) == 1 and "c00" in err[0] and "--resume" in err[0]
    kept = read_results(out)
    assert 0 < len(kept) < 12 and kept["case_id"].is_unique
    resumed = subprocess.run([sys.executable, "-c", code, "eval", "--resume", str(out), "--jobs", "2"],
                             capture_output=True, text=True, timeout=120)
    assert resumed.returncode == 0, resumed.stderr
    rows = read_results(out)
    assert sorted(rows["case_id"]) == [f"c{i:03d}" for i in range(12)]
    assert json.loads((out / "summary.json").read_text())["tiny"]["count"] == 12
