"""A tiny, fast suite for the harness's own tests (registered only by their fixture).

With ``--population FILE`` (``extra["population"]``) its cases are spread over the population's
groups like a person suite's (`evaluation.group_figures`), and each case's "module" is a stand-in
that is right only for a light-skinned person (mean skin RGB > 0.5), so a dark-skinned group fails on
purpose: summary keys `by_group.<g>.ok_rate`, `worst_group.ok_rate`, `worst_group_name.ok_rate`.
"""

from __future__ import annotations

import os
import time

import numpy as np

from evaluation.context import Context
from evaluation.group_figures import GroupMetric, group_section, group_summary_keys, population_cases, rate_figure
from evaluation.scenes_shared import case_appearance
from hri.errors import InputError
from evaluation.suite import SuiteOptions

GROUP_METRICS = (GroupMetric("ok_rate", "right", "higher", lambda rows: rate_figure(r["ok"] for r in rows)),)


class TinySuite:
    """Cases draw one normal number each from their seed; ``setup`` and ``teardown`` count
    themselves in the context so tests can see the per-worker life cycle."""

    name = "tiny"

    def setup(self, options: SuiteOptions) -> Context:
        ctx = Context(options)
        ctx.setup_pid = os.getpid()
        return ctx

    def teardown(self, ctx: Context) -> None:
        ctx.close()

    def cases(self, options: SuiteOptions) -> list[dict]:
        n = int(options.extra.get("n", 12)) // (2 if options.quick else 1)
        if options.extra.get("population"):
            cases = [{"case_id": f"c{i:03d}", "seed": options.seed * 1000 + i, "parity": i % 2} for i in range(n)]
            return population_cases(cases, options, lambda c: c["parity"], "tiny")
        return [{"case_id": f"c{i:03d}", "seed": options.seed * 1000 + i, "group": f"g{i // 3}"} for i in range(n)]

    def run_case(self, case: dict, ctx: Context) -> dict:
        t0 = time.perf_counter()
        die_once = ctx.options.extra.get("die_once_at")  # [case_id, marker file]: the worker dies once there
        if die_once and case["case_id"] == die_once[0] and os.path.exists(die_once[1]):
            os.remove(die_once[1])
            os._exit(9)
        fail = ctx.options.extra.get("raise_at")  # [case_id, "value" | "input"]: that case raises
        if fail and case["case_id"] == fail[0]:
            raise (InputError if fail[1] == "input" else ValueError)(f"case {fail[0]} raised on purpose")
        time.sleep(float(ctx.options.extra.get("sleep", 0.0)))
        value = float(np.random.default_rng(case["seed"]).normal())
        row = {"case_id": case["case_id"], "value": value, "pid": os.getpid(), "setup_pid": ctx.setup_pid,
               "work_ms": (time.perf_counter() - t0) * 1000}
        if ctx.options.extra.get("report_threads"):  # the worker's OpenCV threads (executor tests)
            import cv2

            row["cv_threads"] = cv2.getNumThreads()
        if "population_group" in case:
            row.update(population_group=case["population_group"], ok=bool(np.mean(case_appearance(case).skin_rgba[:3]) > 0.5))
        return row

    def summarize(self, rows: list[dict], options: SuiteOptions) -> dict:
        values = [r["value"] for r in rows]
        out = {"count": len(rows), "value_mean": float(np.mean(values)), "value_max": float(np.max(values)),
               "work_ms_median": float(np.median([r["work_ms"] for r in rows]))}
        if options.extra.get("population"):
            out.update(group_summary_keys(rows, options, GROUP_METRICS))
        return out

    def report(self, rows: list[dict], summary: dict, out_dir) -> str:
        lines = [f"## tiny\n\n{summary['count']} cases, mean value {summary['value_mean']:.3f}\n"]
        return "\n".join(lines + group_section(summary, GROUP_METRICS, out_dir, "tiny"))


SUITE = TinySuite()
