"""The `verbal` evaluation suite's text cases: per-family exact match of the held-out families."""

import json

import pytest

from evaluation.speech_synth import espeak_available
from evaluation.suite import SuiteOptions
from evaluation.suites.verbal import SUITE
from hri.verbal.families import HELDOUT_FAMILIES


def test_quick_text_cases_report_every_held_out_family():
    options = SuiteOptions(seed=0, quick=True)
    cases = [c for c in SUITE.cases(options) if c["kind"] == "text"]
    ctx = SUITE.setup(options)
    try:
        rows = [SUITE.run_case(c, ctx) for c in cases]
    finally:
        SUITE.teardown(ctx)
    summary = SUITE.summarize(rows, options)
    assert set(summary["per_family"]) == set(HELDOUT_FAMILIES)
    assert all(0.0 <= v <= 1.0 for v in summary["per_family"].values())
    held = next(r for r in rows if r["split"] == "heldout_templates")
    assert summary["exact_match"]["heldout_templates"] == held["exact"] / held["n"]
    # the families' exact counts add up to the split's
    counts = json.loads(held["family_exact"]).values()
    assert sum(k for k, _ in counts) == held["exact"] and sum(n for _, n in counts) == held["n"]


def test_a_speech_case_gives_the_same_row_with_a_cold_and_a_warm_cache(tmp_path, monkeypatch):
    if not espeak_available():
        pytest.skip("espeak-ng is not installed (apt-get install espeak-ng)")
    options = SuiteOptions(seed=0, quick=True)
    case = next(c for c in SUITE.cases(options) if c["kind"] == "speech")
    rows = []
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path / "cache"))
    for _ in range(2):
        ctx = SUITE.setup(options)
        try:
            rows.append(SUITE.run_case(case, ctx))
        finally:
            SUITE.teardown(ctx)
    assert rows[0] == rows[1]
    assert len(list((tmp_path / "cache" / "verbal-transcripts").glob("*.json"))) == 1


def test_the_suite_reads_the_shipped_checkpoints_metadata():
    from evaluation.suites.verbal import CHECKPOINT_META
    from hri.verbal.parser import DEFAULT_CHECKPOINT

    assert CHECKPOINT_META == DEFAULT_CHECKPOINT.with_suffix(".json") and CHECKPOINT_META.is_file()
