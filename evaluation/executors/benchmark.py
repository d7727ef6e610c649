"""Benchmark (not a test): the rotation suite on a reduced grid through the local executor and
Ray at 1 and 2 workers; cases per second, Ray's overhead per case against the local executor,
scaling efficiency, and the projected wall time of the full headline sweep on N nodes.

    python -m evaluation.executors.benchmark [--angles 0,40] [--descriptor sift ...] [--address auto]

Wall time counts from the executor's creation (Ray: ray.init, which is not per case, is shown
apart) to its last group, so worker start-up and suite set-up are included. Run on an idle machine
for figures to quote; the load average is printed beside them.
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


def measure(executor: str, jobs: int, options: SuiteOptions, address: str | None) -> dict:
    """Run every rotation case once on ``executor``; its timings and the rows (for the answers check)."""
    ref = runner.suite_ref("rotation")
    work = [Work("rotation", ref, g) for g in runner._groups(load_suite(ref).cases(options))]
    t0 = time.perf_counter()
    ex = make_executor(executor, jobs, address)
    t1 = time.perf_counter()
    rows, busy = {}, 0.0
    try:
        for _, result in ex.run(work, options):
            rows.update(result.rows)
            busy += result.wall_s
    finally:
        ex.close()
    wall = time.perf_counter() - t1
    return {"executor": executor, "jobs": jobs, "init_s": t1 - t0, "wall_s": wall, "cases": len(rows),
            "cps": len(rows) / wall, "busy_per_case_s": busy / len(rows), "rows": rows}


def _differences(a: dict, b: dict) -> list[str]:
    """"case_id:key" of every row value (timings aside) that differs between two runs' rows."""
    return [f"{c}:{k}" for c in a for k in a[c] if "_ms" not in k and repr(a[c][k]) != repr(b.get(c, {}).get(k))]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--angles", default="0,40", help="yaw/pitch angles (deg) of the reduced grid")
    p.add_argument("--descriptor", action="append", help="descriptor (repeatable); default: all six")
    p.add_argument("--objects", type=int, default=1)
    p.add_argument("--address", default=None, help="Ray cluster for the Ray runs; default: a local one")
    args = p.parse_args()
    options = SuiteOptions(seed=0, descriptors=tuple(args.descriptor or DESCRIPTORS),
                           extra={"objects": args.objects, "angles": [int(a) for a in args.angles.split(",")]})
    load0 = os.getloadavg()
    runs = [measure(e, j, options, args.address if e == "ray" else None)
            for e, j in (("local", 1), ("ray", 1), ("local", 2), ("ray", 2))]
    load1 = os.getloadavg()
    print(f"rotation, {runs[0]['cases']} cases ({', '.join(options.descriptors)}; angles {args.angles}; "
          f"{args.objects} object(s)); {os.cpu_count()} CPUs; load average (1 min) {load0[0]:.1f} before, "
          f"{load1[0]:.1f} after\n")
    print("| executor | workers | cases/s | wall (s) | worker busy per case (s) | ray.init (s) |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in runs:
        print(f"| {r['executor']} | {r['jobs']} | {r['cps']:.3f} | {r['wall_s']:.1f} | {r['busy_per_case_s']:.3f} | "
              f"{r['init_s']:.1f} |")
    by = {(r["executor"], r["jobs"]): r for r in runs}
    print()
    for j in (1, 2):
        loc, ray = by["local", j], by["ray", j]
        over = ray["wall_s"] / ray["cases"] - loc["wall_s"] / loc["cases"]
        print(f"- Ray overhead per case at {j} worker(s): {over:+.3f} s "
              f"({100 * over / (loc['wall_s'] / loc['cases']):+.1f} % of the local executor's time per case)")
    for e in ("local", "ray"):
        print(f"- scaling efficiency at 2 workers, {e}: {by[e, 2]['cps'] / (2 * by[e, 1]['cps']):.2f}")
    for r in runs[1:]:
        diff = _differences(runs[0]["rows"], r["rows"])
        print(f"- rows (timings aside) of {r['executor']} x {r['jobs']} against local x 1: {len(diff)} values differ "
              f"{diff[:4]}")
    cps = by["ray", 2]["cps"]
    print(f"- full headline sweep: {HEADLINE_CASES} cases; projected at {cps:.3f} cases/s per node of this size "
          "(Ray, 2 workers), assuming nodes add linearly:")
    for n in (1, 8, 64):
        print(f"  - {n} node(s): {HEADLINE_CASES / (cps * n) / 3600:.2f} h")


if __name__ == "__main__":
    main()
