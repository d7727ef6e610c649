"""The object of interest from a pointing line (Section 3.5.2): the object with the smallest delta."""

from __future__ import annotations

import numpy as np

from hri.errors import InputError
from hri.pointing.geometry import minimum_object_distance


def object_distances(line, quads: dict[str, np.ndarray], forward_only: bool = False) -> dict[str, float | None]:
    """Algorithm 3's delta (pixels) for every object; None where the line misses the object.

    line: (point (2,), direction (2,)) in pixels (Eq. 12); quads: name -> (4, 2) bounding
    quadrilateral in pixels, vertices in order around it (e.g. TL, TR, BR, BL).
    """
    if line is None:
        raise InputError("object_distances: line is None (no pointing gesture)")
    out = {}
    for name, q in quads.items():
        arr = np.asarray(q, float)
        if arr.shape != (4, 2) or not np.all(np.isfinite(arr)):
            raise InputError(f"object_distances: quad {name!r} must be a finite (4, 2) array, got shape {arr.shape}")
        out[name] = minimum_object_distance(line, arr, forward_only=forward_only)
    return out


def object_of_interest(line, quads: dict[str, np.ndarray], forward_only: bool = False) -> str | None:
    """The pointed object: smallest delta over `quads`; None (ambiguous) when the line meets none
    or when `line` is None (no pointing)."""
    if line is None:
        return None
    hits = {n: d for n, d in object_distances(line, quads, forward_only).items() if d is not None}
    return min(hits, key=hits.get) if hits else None
