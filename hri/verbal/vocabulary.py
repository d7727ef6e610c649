"""The slot vocabulary of the verbal command parser, read from ``data/vocabulary.toml``."""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

from hri.errors import InputError

SLOTS: tuple[str, ...] = ("action", "object", "color", "size", "position", "destination")
NONE = "none"
DATA_DIR = Path(__file__).resolve().parent / "data"
DEFAULT_VOCABULARY = DATA_DIR / "vocabulary.toml"


@dataclass(frozen=True)
class Vocabulary:
    """Labels and synonyms of every slot.

    labels: slot -> label values (without "none").
    synonyms: slot -> {surface word: label}.
    object_fillers: words that refer to an object without naming it.
    recipients: words naming who receives an object (never a destination).
    """

    labels: dict[str, tuple[str, ...]]
    synonyms: dict[str, dict[str, str]]
    object_fillers: tuple[str, ...]
    recipients: tuple[str, ...]

    @classmethod
    def load(cls, path: str | Path | None = None) -> "Vocabulary":
        """Read a vocabulary TOML file (the shipped one by default)."""
        path = Path(path) if path is not None else DEFAULT_VOCABULARY
        try:
            data = tomllib.loads(path.read_text())
        except (OSError, tomllib.TOMLDecodeError) as err:
            raise InputError(f"{path}: cannot read vocabulary: {err}") from None
        slots = data.get("slots", {})
        labels, synonyms = {}, {}
        for slot in SLOTS:
            if slot not in slots or not slots[slot].get("labels"):
                raise InputError(f"{path}: [slots.{slot}] labels missing")
            values = tuple(str(v) for v in slots[slot]["labels"])
            if NONE in values or len(set(values)) != len(values):
                raise InputError(f"{path}: [slots.{slot}] labels must be unique and must not contain 'none'")
            syn = {str(k): str(v) for k, v in slots[slot].get("synonyms", {}).items()}
            for word, label in syn.items():
                if label not in values:
                    raise InputError(f"{path}: [slots.{slot}.synonyms] {word} = {label!r} is not a label of {slot}")
            labels[slot], synonyms[slot] = values, syn
        return cls(labels, synonyms, tuple(data.get("object_fillers", ())), tuple(data.get("recipients", ())))

    def classes(self, slot: str) -> tuple[str, ...]:
        """Class names of a slot's head: "none" first, then the labels."""
        return (NONE, *self.labels[slot])

    def surface_forms(self, slot: str, label: str) -> tuple[str, ...]:
        """Words that express ``label``: the label itself and its synonyms."""
        return (label, *sorted(w for w, lab in self.synonyms[slot].items() if lab == label))

    def normalize(self, slot: str, word: str) -> str | None:
        """The label a word expresses in ``slot`` (itself or via a synonym), None if none."""
        if word in self.labels[slot]:
            return word
        return self.synonyms[slot].get(word)
