"""Fixtures of the harness tests: the tiny suite registered in the suite registry."""

from __future__ import annotations

import pytest

from evaluation import suites

TINY_REF = "tests.evaluation.tiny_suite:SUITE"


@pytest.fixture
def tiny_registered(monkeypatch):
    """SUITES holding only the tiny test suite (a real suite module, not a mock)."""
    monkeypatch.setattr(suites, "SUITES", {"tiny": TINY_REF})
    return "tiny"
