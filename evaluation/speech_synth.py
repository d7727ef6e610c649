"""Synthetic spoken commands: espeak-ng text-to-speech plus optional white noise."""

from __future__ import annotations

import io
import re
import shutil
import subprocess
import wave
from pathlib import Path

import numpy as np

from hri.errors import InputError


def espeak_available() -> bool:
    """True when the espeak-ng program is on PATH."""
    return shutil.which("espeak-ng") is not None


def engine_identity() -> dict:
    """What `synthesize`'s audio depends on besides its arguments: espeak-ng's version line, the
    sha256 of its program, library and voice data files, and of this module's code (for cache keys,
    `hri.verbal.cache`). RuntimeError when espeak-ng is not installed."""
    from hri.verbal import cache

    if not espeak_available():
        raise RuntimeError("espeak-ng is not installed (Debian/Ubuntu: apt-get install espeak-ng)")
    program = Path(shutil.which("espeak-ng")).resolve()
    version = subprocess.run(["espeak-ng", "--version"], capture_output=True, text=True, check=False).stdout.strip()
    data = re.search(r"Data at:\s*(\S+)", version)
    libs = subprocess.run(["ldd", str(program)], capture_output=True, text=True, check=False).stdout \
        if shutil.which("ldd") else ""
    lib = re.search(r"=>\s*(\S*libespeak\S*)", libs)
    paths = [program, Path(__file__)] + ([Path(data.group(1))] if data else []) + ([Path(lib.group(1))] if lib else [])
    return {"version": version, "files": cache.file_digest(*(p for p in paths if p.exists()))}


def synthesize(text: str, voice: str = "en", speed: int = 160, noise_db: float | None = None,
               seed: int = 0, pitch: int | None = None) -> tuple[np.ndarray, int]:
    """Speak ``text`` with espeak-ng.

    voice: an espeak-ng voice name (``espeak-ng --voices=en``), e.g. "en", "en-us", "en-us+f3".
    speed: words per minute. pitch: espeak-ng's pitch 0-99 (``-p``; 50 is every voice's own), None
    passes no ``-p`` (the same audio as 50). noise_db: signal-to-noise ratio in dB of added white Gaussian noise
    (relative to the RMS of the voiced samples); None adds none. Returns (samples float32 in
    [-1, 1], shape (N,), sample rate in Hz; espeak-ng writes 22050 Hz).
    """
    if not espeak_available():
        raise RuntimeError("espeak-ng is not installed (Debian/Ubuntu: apt-get install espeak-ng)")
    if pitch is not None and not 0 <= int(pitch) <= 99:
        raise InputError(f"synthesize: pitch must be 0-99 (espeak-ng -p), got {pitch}")
    args = ["-p", str(int(pitch))] if pitch is not None else []
    proc = subprocess.run(["espeak-ng", "-v", voice, "-s", str(int(speed)), *args, "--stdout", text],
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
