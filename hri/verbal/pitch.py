"""The pitch of an utterance: `median_pitch_hz` (autocorrelation on its loudest frames)."""

from __future__ import annotations

import numpy as np

FRAME_S, HOP_S = 0.04, 0.01
# Frames with at least this fraction of the loudest frame's RMS are scored, and count as voiced when
# their normalised autocorrelation peak reaches VOICED_PEAK (not tuned: on espeak-ng's voices the
# medians are 103-115 Hz for en and en-us, 213-245 Hz for en-us+f3 at 140-180 words per minute).
LOUD_FRACTION, VOICED_PEAK = 0.3, 0.4


def median_pitch_hz(samples: np.ndarray, rate_hz: int, fmin_hz: float = 70.0, fmax_hz: float = 400.0) -> float | None:
    """Median fundamental frequency (Hz) of the voiced frames of ``samples`` (N,) float at
    ``rate_hz``, searched in [fmin_hz, fmax_hz]; None when no frame is voiced (or the audio is
    shorter than one 40 ms frame)."""
    x = np.asarray(samples, np.float64)
    n, hop = int(FRAME_S * rate_hz), max(1, int(HOP_S * rate_hz))
    lo, hi = max(1, int(rate_hz / fmax_hz)), int(rate_hz / fmin_hz)
    if x.ndim != 1 or len(x) < n or hi >= n:
        return None
    frames = np.lib.stride_tricks.sliding_window_view(x, n)[::hop]
    rms = np.sqrt((frames**2).mean(axis=1))
    frames = frames[rms >= LOUD_FRACTION * rms.max()] if rms.max() > 0 else frames[:0]
    frames = frames - frames.mean(axis=1, keepdims=True)
    ac = np.fft.irfft(np.abs(np.fft.rfft(frames, 2 * n, axis=1)) ** 2, axis=1)[:, :n]
    lags = lo + np.argmax(ac[:, lo:hi], axis=1)
    peak = ac[np.arange(len(ac)), lags] / np.maximum(ac[:, 0], 1e-12)
    voiced = (peak >= VOICED_PEAK) & (ac[:, 0] > 0)
    return float(np.median(rate_hz / lags[voiced])) if voiced.any() else None
