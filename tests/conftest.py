"""Fixtures shared across the test packages."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="module")
def espeak():
    """Skips a speech test where espeak-ng is not installed; fails it in CI, which installs it."""
    from evaluation.speech_synth import espeak_available

    if not espeak_available():
        if os.environ.get("CI"):
            pytest.fail("espeak-ng is required in CI (apt-get install espeak-ng)")
        pytest.skip("espeak-ng is not installed (apt-get install espeak-ng)")
