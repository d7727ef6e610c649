"""What fusion produces: a task configuration a robot can act on, or feedback asking for more."""

from __future__ import annotations

from dataclasses import dataclass, field

NEED_OBJECT = "Need additional information to identify object"
NEED_ACTION = "Need additional information to identify action"


@dataclass(frozen=True)
class TaskConfiguration:
    """A fused task.

    ``object_id`` / ``object_name`` / ``object_attributes`` describe the identified object (all
    None / empty for navigation commands such as "go left"); ``color``, ``size``, ``position`` and
    ``destination`` are the command's spoken slots (``position`` is the direction of a navigation
    command). ``decided_by`` is the cue that identified the object ("pointing", "gaze" or
    "speech"); ``cues`` every cue consistent with the result; ``conflicts`` says which cue was
    overruled and why.
    """

    action: str
    object_id: str | None
    object_name: str | None
    object_attributes: dict[str, str] = field(default_factory=dict)
    color: str | None = None
    size: str | None = None
    position: str | None = None
    destination: str | None = None
    decided_by: str = "speech"
    cues: tuple[str, ...] = ("speech",)
    conflicts: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        """JSON-ready dict; ``"type": "task"``."""
        return {
            "type": "task",
            "action": self.action,
            "object_id": self.object_id,
            "object": self.object_name,
            "object_attributes": dict(self.object_attributes),
            "color": self.color,
            "size": self.size,
            "position": self.position,
            "destination": self.destination,
            "decided_by": self.decided_by,
            "cues": list(self.cues),
            "conflicts": list(self.conflicts),
        }


@dataclass(frozen=True)
class Feedback:
    """The system's answer when the cues do not identify a unique object (or no action).

    ``message`` is what the robot says (the paper's "Need additional information to identify
    object"); ``reason`` explains it; ``candidates`` are the ids still in question.
    """

    message: str
    reason: str
    candidates: tuple[str, ...] = ()

    def to_dict(self) -> dict:
        """JSON-ready dict; ``"type": "feedback"``."""
        return {"type": "feedback", "feedback": self.message, "reason": self.reason, "candidates": list(self.candidates)}
