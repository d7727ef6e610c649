"""Fused tasks stored in order of arrival (paper Figure 19)."""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator

from hri.errors import InputError
from hri.fusion.task import Feedback, TaskConfiguration


class TaskQueue:
    """First in, first out queue of :class:`TaskConfiguration`; each task gets the next number.

    Feedback is never queued: the robot asks and waits for a refined command instead. (The parsed
    commands themselves queue in ``hri.verbal.queue.CommandQueue``; this queue holds fused tasks,
    which carry the identified object.)
    """

    def __init__(self) -> None:
        self._tasks: deque[tuple[int, TaskConfiguration]] = deque()
        self._next = 1

    def push(self, task: TaskConfiguration) -> int:
        """Append ``task``; returns its number (1, 2, ... in order of arrival)."""
        if isinstance(task, Feedback) or not isinstance(task, TaskConfiguration):
            raise InputError(f"TaskQueue.push: only TaskConfiguration can be queued, got {type(task).__name__}")
        number = self._next
        self._tasks.append((number, task))
        self._next += 1
        return number

    def pop(self) -> TaskConfiguration | None:
        """Remove and return the oldest task (None when empty, as ``hri.verbal.CommandQueue``)."""
        return self._tasks.popleft()[1] if self._tasks else None

    def __len__(self) -> int:
        return len(self._tasks)

    def __iter__(self) -> Iterator[tuple[int, TaskConfiguration]]:
        return iter(self._tasks)

    def table(self) -> str:
        """The queue as Figure 19's table (plus object id and destination), one task per line."""
        header = ("NO", "Object", "Object id", "Action", "Attributes", "Position", "Destination")
        rows = [header]
        for number, t in self._tasks:
            attrs = [v for v in (t.color, t.size) if v]
            rows.append((str(number), t.object_name or "None", t.object_id or "None", t.action,
                         f"[{', '.join(attrs)}]" if attrs else "None", t.position or "None", t.destination or "None"))
        widths = [max(len(r[i]) for r in rows) for i in range(len(header))]
        return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows)
