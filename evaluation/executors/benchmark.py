"""Benchmark (not a test): the rotation suite on a reduced grid through the local executor and
Ray at 1 and 2 workers; cases per second, Ray's overhead per case against the local executor,
scaling efficiency, and the projected wall time of the full headline sweep on N nodes.

    python -m evaluation.executors.benchmark [--angles 0,20,40,60] [--objects 2] [--threads 1]
                                             [--descriptor sift ...] [--address auto]

Every worker of every run has the same number of OpenCV threads (``--threads``, default 1: one
core per worker), so the runs differ only in executor and worker count; a last line runs the
local executor with one worker running OpenCV on all the cores for reference. Wall time counts
from the executor's creation (Ray: ray.init, which is not per case, is shown apart) to its last
group, so worker start-up and suite set-up are included; "start-up" is the time before the first
group began. Run on an idle machine for figures to quote; the load average is printed beside them.
"""

from __future__ import annotations

import argparse
import os
import time

from evaluation import runner
from evaluation.executors import Work, make_executor
from evaluation.executors.worker import load_suite
from evaluation.suite import SuiteOptions
from evaluation.suites.rotation import DESCRIPTORS

# The full headline sweep (README): every descriptor x distance 0.5-3.5 m step 0.25 (13) x yaw 0-85
# step 5 (18) x 3 seeds.
HEADLINE_CASES = len(DESCRIPTORS) * 13 * 18 * 3


def measure(executor: str, jobs: int, threads: int | None, options: SuiteOptions, address: str | None) -> dict:
    """Run every rotation case once on ``executor`` (``jobs`` workers of ``threads`` OpenCV threads);
    its timings and the rows (for the answers check)."""
    ref = runner.suite_ref("rotation")
    work = [Work("rotation", ref, g) for g in runner._groups(load_suite(ref).cases(options))]
    t0 = time.perf_counter()
    ex = make_executor(executor, jobs, address, threads)
    t1 = time.perf_counter()
    rows, busy, startup = {}, 0.0, None
    try:
        for _, result in ex.run(work, options):
            if startup is None:
                startup = time.perf_counter() - t1 - result.wall_s
            rows.update(result.rows)
            busy += result.wall_s
    finally:
        ex.close()
    wall = time.perf_counter() - t1
    return {"executor": executor, "jobs": jobs, "threads": threads or os.cpu_count(), "init_s": t1 - t0,
            "wall_s": wall, "startup_s": startup, "cases": len(rows), "cps": len(rows) / wall,
            "steady_cps": len(rows) / (wall - startup),
            "busy_per_case_s": busy / len(rows), "rows": rows}


def _python_loop(_) -> float:
    t = time.perf_counter()
    s = 0
    for i in range(6_000_000):
        s += i * i
    return time.perf_counter() - t


def _image_arithmetic(_) -> float:
    import numpy as np

    a = np.random.default_rng(0).random((1200, 1600, 3)).astype(np.float32)
    t = time.perf_counter()
    for _ in range(40):
        a = np.sqrt(a * 1.5 + 0.3)
    return time.perf_counter() - t


def machine_ceiling() -> dict[str, float]:
    """This machine's own scaling efficiency at 2 processes, with no executor: the time of one job
    alone over that of two run at once, for a pure-Python loop and for memory-bound image arithmetic."""
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    out = {}
    for fn in (_python_loop, _image_arithmetic):
        with ctx.Pool(1) as pool:
            one = pool.map(fn, [0])[0]
        with ctx.Pool(2) as pool:
            two = max(pool.map(fn, [0, 1]))
        out[fn.__name__.strip("_")] = one / two
    return out


def _differences(a: dict, b: dict) -> list[str]:
    """"case_id:key" of every row value (timings aside) that differs between two runs' rows."""
    return [f"{c}:{k}" for c in a for k in a[c] if "_ms" not in k and repr(a[c][k]) != repr(b.get(c, {}).get(k))]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--angles", default="0,20,40,60", help="yaw/pitch angles (deg) of the reduced grid")
    p.add_argument("--descriptor", action="append", help="descriptor (repeatable); default: all six")
    p.add_argument("--objects", type=int, default=2)
    p.add_argument("--threads", type=int, default=1, help="OpenCV threads of every worker")
    p.add_argument("--address", default=None, help="Ray cluster for the Ray runs; default: a local one")
    args = p.parse_args()
    os.environ.setdefault("LP_NUM_THREADS", str(args.threads))  # the in-process runs render like the workers
    options = SuiteOptions(seed=0, descriptors=tuple(args.descriptor or DESCRIPTORS),
                           extra={"objects": args.objects, "angles": [int(a) for a in args.angles.split(",")]})
    load0 = os.getloadavg()
    runs = [measure(e, j, args.threads, options, args.address if e == "ray" else None)
            for e, j in (("local", 1), ("ray", 1), ("local", 2), ("ray", 2))]
    runs.append(measure("local", 1, None, options, None))  # reference: one worker on all the cores
    load1 = os.getloadavg()
    print(f"rotation, {runs[0]['cases']} cases ({', '.join(options.descriptors)}; angles {args.angles}; "
          f"{args.objects} object(s)); {os.cpu_count()} CPUs; load average (1 min) {load0[0]:.1f} before, "
          f"{load1[0]:.1f} after\n")
    print("| executor | workers | threads each | cases/s | after start-up | wall (s) | start-up (s) | "
          "worker busy per case (s) | ray.init (s) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in runs:
        print(f"| {r['executor']} | {r['jobs']} | {r['threads']} | {r['cps']:.3f} | {r['steady_cps']:.3f} | "
              f"{r['wall_s']:.1f} | {r['startup_s']:.1f} | {r['busy_per_case_s']:.3f} | {r['init_s']:.1f} |")
    by = {(r["executor"], r["jobs"]): r for r in runs[:4]}
    print()
    for j in (1, 2):
        loc, ray = by["local", j], by["ray", j]
        for key, what in (("cps", "start-up included"), ("steady_cps", "after start-up")):
            over = 1 / ray[key] - 1 / loc[key]
            print(f"- Ray overhead per case at {j} worker(s), {what}: {over:+.3f} s "
                  f"({100 * over * loc[key]:+.1f} % of the local executor's time per case)")
    for e in ("local", "ray"):
        print(f"- scaling efficiency at 2 workers, {e}: {by[e, 2]['cps'] / (2 * by[e, 1]['cps']):.2f} start-up "
              f"included, {by[e, 2]['steady_cps'] / (2 * by[e, 1]['steady_cps']):.2f} after start-up")
    ceiling = machine_ceiling()
    print(f"- this machine's own ceiling at 2 processes (no executor): {ceiling['python_loop']:.2f} for a Python loop, "
          f"{ceiling['image_arithmetic']:.2f} for memory-bound image arithmetic")
    for r in runs[1:]:
        diff = _differences(runs[0]["rows"], r["rows"])
        print(f"- rows (timings aside) of {r['executor']} x {r['jobs']} ({r['threads']} threads) against local x 1: {len(diff)} values differ "
              f"{diff[:4]}")
    cps = by["ray", 2]["steady_cps"]
    print(f"- full headline sweep: {HEADLINE_CASES} cases; projected at {cps:.3f} cases/s per node of this size "
          "(Ray, 2 workers, after start-up), assuming nodes add linearly:")
    for n in (1, 8, 64):
        print(f"  - {n} node(s): {HEADLINE_CASES / (cps * n) / 3600:.2f} h")


if __name__ == "__main__":
    main()
