"""Relative position words (left, right, middle, front, back) resolved in the image frame."""

from __future__ import annotations

from collections.abc import Sequence

from hri.errors import InputError
from hri.fusion.objects import SceneObject

POSITION_WORDS = ("left", "right", "middle", "front", "back")


def resolve_position(objects: Sequence[SceneObject], word: str, margin_px: float = 20.0) -> list[SceneObject]:
    """The objects among ``objects`` that ``word`` can refer to, in the IMAGE frame of the camera.

    left / right: smallest / largest centre x; front / back: largest / smallest centre y (lower in
    the image is nearer the camera for objects on a table seen from above); middle: the median
    object by x of an odd count. A word picks one object only when it leads its runner-up by more
    than ``margin_px`` pixels; otherwise every object within the margin is returned (ambiguous).
    One object is returned as is: the word then only describes it. Left and right are the
    camera's (the image's), not the speaking person's.
    """
    if word not in POSITION_WORDS:
        raise InputError(f"position word {word!r} unknown; expected one of {', '.join(POSITION_WORDS)}")
    objects = list(objects)
    if len(objects) <= 1:
        return objects
    if word == "middle":
        ordered = sorted(objects, key=lambda o: o.center_px[0])
        n = len(ordered)
        if n % 2 == 0:
            return ordered[n // 2 - 1 : n // 2 + 1]
        x = ordered[n // 2].center_px[0]
        return [o for o in ordered if abs(o.center_px[0] - x) <= margin_px]
    axis, sign = {"left": (0, -1.0), "right": (0, 1.0), "front": (1, 1.0), "back": (1, -1.0)}[word]
    score = {o.id: sign * o.center_px[axis] for o in objects}
    best = max(score.values())
    return [o for o in objects if best - score[o.id] <= margin_px]
