"""Synthetic spoken commands: espeak-ng text-to-speech plus optional white noise."""

from __future__ import annotations

import io
import shutil
import subprocess
import wave

import numpy as np


def espeak_available() -> bool:
    """True when the espeak-ng program is on PATH."""
    return shutil.which("espeak-ng") is not None


def synthesize(text: str, voice: str = "en", speed: int = 160, noise_db: float | None = None,
               seed: int = 0) -> tuple[np.ndarray, int]:
    """Speak ``text`` with espeak-ng.

    voice: an espeak-ng voice name (``espeak-ng --voices=en``), e.g. "en", "en-us", "en-us+f3".
    speed: words per minute. noise_db: signal-to-noise ratio in dB of added white Gaussian noise
    (relative to the RMS of the voiced samples); None adds none. Returns (samples float32 in
    [-1, 1], shape (N,), sample rate in Hz; espeak-ng writes 22050 Hz).
    """
    if not espeak_available():
        raise RuntimeError("espeak-ng is not installed (Debian/Ubuntu: apt-get install espeak-ng)")
    proc = subprocess.run(["espeak-ng", "-v", voice, "-s", str(int(speed)), "--stdout", text],
                          capture_output=True, check=False)
    if proc.returncode != 0 or not proc.stdout:
        raise RuntimeError(f"espeak-ng failed for voice {voice!r}: {proc.stderr.decode(errors='replace').strip()}")
    with wave.open(io.BytesIO(proc.stdout)) as w:
        rate, n = w.getframerate(), w.getnframes()
        samples = np.frombuffer(w.readframes(n), dtype=np.int16).astype(np.float32) / 32768.0
    if noise_db is not None:
        voiced = samples[np.abs(samples) > 1e-3]
        rms = float(np.sqrt(np.mean(voiced**2))) if voiced.size else 0.0
        sigma = rms / (10.0 ** (noise_db / 20.0))
        samples = samples + np.random.default_rng(seed).normal(0.0, sigma, samples.shape).astype(np.float32)
    return np.clip(samples, -1.0, 1.0).astype(np.float32), rate
