"""A tiny, fast suite for the harness's own tests (registered only by their fixture)."""

from __future__ import annotations

import os
import time

import numpy as np

from evaluation.suite import SuiteOptions


class TinySuite:
    name = "tiny"

    def cases(self, options: SuiteOptions) -> list[dict]:
        n = int(options.extra.get("n", 12)) // (2 if options.quick else 1)
        return [{"case_id": f"c{i:03d}", "seed": options.seed * 1000 + i, "group": f"g{i // 3}"} for i in range(n)]

    def run_case(self, case: dict, options: SuiteOptions) -> dict:
        t0 = time.perf_counter()
        time.sleep(float(options.extra.get("sleep", 0.0)))
        value = float(np.random.default_rng(case["seed"]).normal())
        return {"case_id": case["case_id"], "value": value, "pid": os.getpid(),
                "work_ms": (time.perf_counter() - t0) * 1000}

    def summarize(self, rows: list[dict], options: SuiteOptions) -> dict:
        values = [r["value"] for r in rows]
        return {"count": len(rows), "value_mean": float(np.mean(values)), "value_max": float(np.max(values)),
                "work_ms_median": float(np.median([r["work_ms"] for r in rows]))}

    def report(self, rows: list[dict], summary: dict, out_dir) -> str:
        return f"## tiny\n\n{summary['count']} cases, mean value {summary['value_mean']:.3f}\n"


SUITE = TinySuite()
