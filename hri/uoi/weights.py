"""The recency weights of Eq. 9 (speaking) and Eq. 17 (gaze): a normalised exponential growth."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError


def recency_weights(n: int, alpha: float = 0.1, base: float = 2.0) -> np.ndarray:
    """(n,) weights W = A / sum(A), A_j = base ** (alpha + j * (1 - alpha) / n), j = 0..n-1.

    Ordered oldest to newest: W[-1], the largest, weighs the most recent frame, as the paper's
    text says ("the decision for the most recent frame was weighted more heavily").
    """
    if n < 1:
        raise InputError(f"the sequence length n must be >= 1, got {n}")
    if base <= 1.0:
        raise InputError(f"the weight base must be > 1 so that recent frames weigh more, got {base}")
    k = alpha + np.arange(n) * (1.0 - alpha) / n
    a = base**k
    return a / a.sum()
