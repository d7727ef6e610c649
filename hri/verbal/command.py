"""The structured result of parsing one verbal command."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class ParsedCommand:
    """Task parameters of one command (paper Figure 18); None means "none" (absent).

    position: where the object is, or which way to go. destination: where to put or bring it.
    """

    action: str | None = None
    object: str | None = None
    color: str | None = None
    size: str | None = None
    position: str | None = None
    destination: str | None = None

    @property
    def attributes(self) -> list[str]:
        """The paper's "attributes": the colour and size present, colour first."""
        return [v for v in (self.color, self.size) if v is not None]

    def to_dict(self) -> dict:
        """JSON-ready dict: the six slots (None for absent) and ``attributes``."""
        return {**asdict(self), "attributes": self.attributes}
