"""sim.benchmark's side-by-side measurement runs (its figures are timings, never asserted)."""

from __future__ import annotations

import pytest

from sim import benchmark


@pytest.mark.slow
def test_two_checkouts_take_turns_and_both_report():
    """The same checkout twice (``--against`` itself): two worker processes, every kind measured."""
    results = benchmark.measure("single_object", 2, [benchmark.ROOT, benchmark.ROOT])
    assert len(results) == 2
    for m in results:
        assert m["size"] == [640, 480] and m["profile"] == "kinect_v1"
        assert m["fps_noise"] > 0 and m["fps_clean"] > 0 and m["noise_ms"] > 0 and m["noise_cpu_ms"] > 0
        assert m["noise_process_cpu_ms"] > 0
        assert m["cpu_noise_ms"] > 0 and m["cpu_clean_ms"] > 0 and m["rgb_1080p_cpu_ms"] > 0
        assert "frames/s" in benchmark.describe(m)


def test_a_checkout_whose_code_fails_is_reported(tmp_path):
    (tmp_path / "sim").mkdir()
    (tmp_path / "sim" / "__init__.py").write_text("raise ImportError('a broken checkout')\n")
    with pytest.raises(RuntimeError, match=r"the worker process failed \(exit code 1\)"):
        benchmark.measure("single_object", 1, [tmp_path])
