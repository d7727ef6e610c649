"""Objects in the robot's view, as the fusion module sees them."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from hri.errors import InputError


@dataclass
class SceneObject:
    """One object in view.

    ``id`` is unique in the view (e.g. "book-1"); ``name`` is the noun a command uses for it
    (e.g. "book", "box"); ``attributes`` hold words a command may use, e.g. ``{"color": "red",
    "size": "large"}``. ``center_px`` (x, y) and ``corners_px`` (4, 2) TL, TR, BR, BL are in the
    image frame (pixels, x right, y down); the centre defaults to the mean of the corners.
    """

    id: str
    name: str
    attributes: dict[str, str] = field(default_factory=dict)
    center_px: tuple[float, float] | None = None
    corners_px: np.ndarray | None = None

    def __post_init__(self) -> None:
        if not self.id:
            raise InputError("SceneObject: empty id")
        if self.corners_px is not None:
            corners = np.asarray(self.corners_px, dtype=float)
            if corners.shape != (4, 2) or not np.all(np.isfinite(corners)):
                raise InputError(f"SceneObject {self.id!r}: corners_px must be 4 finite (x, y) points, got shape {corners.shape}")
            self.corners_px = corners
            if self.center_px is None:
                self.center_px = tuple(float(v) for v in corners.mean(axis=0))
        if self.center_px is None:
            raise InputError(f"SceneObject {self.id!r}: needs center_px or corners_px")
        center = tuple(float(v) for v in self.center_px)
        if len(center) != 2 or not all(np.isfinite(center)):
            raise InputError(f"SceneObject {self.id!r}: center_px must be a finite (x, y), got {self.center_px!r}")
        self.center_px = center
        self.name = self.name.lower()
        self.attributes = {str(k).lower(): str(v).lower() for k, v in self.attributes.items()}


def objects_from_detections(detections: Iterable, catalog: Mapping[str, Mapping[str, str]]) -> list[SceneObject]:
    """Scene objects from detector output (anything with ``name`` and ``corners_px`` (4, 2)).

    ``catalog`` maps a detection (template) name to its attributes; its ``"category"`` entry is the
    noun commands use (default: the detection name), every other entry is an attribute. A name
    detected more than once gets ids ``name-1``, ``name-2``, ... from left to right in the image.
    """
    detections = list(detections)
    counts: dict[str, int] = {}
    for det in detections:
        counts[det.name] = counts.get(det.name, 0) + 1
    seen: dict[str, int] = {}
    objects = []
    for det in sorted(detections, key=lambda d: float(np.asarray(d.corners_px, dtype=float)[:, 0].mean())):
        info = dict(catalog.get(det.name, {}))
        category = info.pop("category", det.name)
        if counts[det.name] > 1:
            seen[det.name] = seen.get(det.name, 0) + 1
            object_id = f"{det.name}-{seen[det.name]}"
        else:
            object_id = det.name
        objects.append(SceneObject(object_id, category, info, corners_px=np.asarray(det.corners_px, dtype=float)))
    return objects
