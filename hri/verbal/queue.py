"""Commands stored in order of arrival as structured tasks (paper Figure 19)."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

from hri.verbal.command import ParsedCommand

COLUMNS = ("NO", "Object", "Action", "Attributes", "Position", "Destination")


@dataclass(frozen=True)
class QueuedTask:
    """One stored task: its arrival number (1-based), the parsed command and its text."""

    number: int
    command: ParsedCommand
    text: str = ""


class CommandQueue:
    """First-in first-out store of parsed commands, printable as the table of Figure 19."""

    def __init__(self):
        self._tasks: list[QueuedTask] = []
        self._count = 0

    def push(self, command: ParsedCommand, text: str = "") -> QueuedTask:
        """Store a command at the end of the queue; returns it with its arrival number."""
        self._count += 1
        task = QueuedTask(self._count, command, text)
        self._tasks.append(task)
        return task

    def pop(self) -> QueuedTask | None:
        """Remove and return the oldest task (None when empty)."""
        return self._tasks.pop(0) if self._tasks else None

    def __len__(self) -> int:
        return len(self._tasks)

    def __iter__(self) -> Iterator[QueuedTask]:
        return iter(list(self._tasks))

    def rows(self) -> list[tuple[str, ...]]:
        """One row of strings per stored task, columns as ``COLUMNS`` ("None" when absent)."""
        def cell(v):
            return "None" if v is None else str(v)
        return [(str(t.number), cell(t.command.object), cell(t.command.action),
                 f"[{', '.join(t.command.attributes)}]" if t.command.attributes else "None",
                 cell(t.command.position), cell(t.command.destination)) for t in self._tasks]

    def table(self) -> str:
        """The stored tasks as a plain-text table (Figure 19 plus a Destination column)."""
        rows = [COLUMNS, *self.rows()]
        widths = [max(len(r[i]) for r in rows) for i in range(len(COLUMNS))]
        return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows)
