"""A deterministic generator of labelled robot commands (the paper's command dataset, Section 3.3).

Call `CommandGenerator(seed=0).generate(n)` for `CommandSample`s and `split(samples, ...)` for the
train / test / validation `Splits`; `tokenize` is the word tokenizer every parser shares.
Every sample comes from one *template family* (`hri.verbal.families`: a sentence frame such as
"put NP on the DEST" or "there is NP LOC, bring it to me"). Prefixes ("hey robot", "could you
please"), suffixes ("please", "for me"), noun phrases (pronouns, several attributes, relative
clauses) and the surface words of every label (synonyms from the vocabulary file) are drawn
independently (`hri.verbal.phrases`), so the same building blocks appear in many families.
`split` holds out whole families (`HELDOUT_FAMILIES`: about every fifth family) to measure
generalisation to phrasings never trained on, and sets aside other whole families
(`VALIDATION_FAMILIES`) and a random slice on which training choices are made.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hri.errors import InputError
from hri.verbal.families import FAMILIES, FAMILY_FUNCTIONS, HELDOUT_FAMILIES
from hri.verbal.phrases import Draw
from hri.verbal.vocabulary import NONE, SLOTS, Vocabulary

PAPER_DATASET_SIZE = 154_065
# The code that makes the samples: cached values derived from them digest these files
# (`hri.verbal.cache.file_digest`), so an edited generator is a new cache key.
GENERATOR_FILES = tuple(Path(__file__).resolve().parent / f for f in ("dataset.py", "families.py", "phrases.py"))

_TOKEN = re.compile(r"[a-z]+(?:'[a-z]+)?")


def tokenize(text: str) -> list[str]:
    """Lowercased word tokens; punctuation, digits and other symbols are dropped."""
    return _TOKEN.findall(text.lower())


@dataclass(frozen=True)
class CommandSample:
    """One generated command: its text, one label per slot ("none" when absent), its family."""

    text: str
    labels: dict[str, str]
    family: str


@dataclass(frozen=True)
class Splits:
    """train / random test / held-out families test, and the validation sets that choices are made on.

    validation_random: a random slice of the training families; validation_families: every sample of
    the validation families. Neither is in ``train``; ``test_random`` is a random slice of all
    non-held-out families (validation families included).
    """

    train: list[CommandSample]
    test_random: list[CommandSample]
    test_heldout: list[CommandSample]
    heldout_families: tuple[str, ...] = field(default=())
    validation_random: list[CommandSample] = field(default_factory=list)
    validation_families: list[CommandSample] = field(default_factory=list)


class CommandGenerator:
    """Draws labelled commands; same seed, same samples.

    Samples are unique by text. Every family is drawn with equal probability until it runs out of
    new sentences (a family that gives ``max_repeats`` duplicates in a row is retired).
    """

    def __init__(self, vocabulary: Vocabulary | None = None, seed: int = 0, max_repeats: int = 200):
        self.vocabulary = vocabulary or Vocabulary.load()
        self.seed = seed
        self.max_repeats = max_repeats

    def generate(self, n: int = PAPER_DATASET_SIZE, families: tuple[str, ...] = FAMILIES) -> list[CommandSample]:
        """``n`` unique samples drawn from ``families``."""
        rng = np.random.default_rng(self.seed)
        draw = Draw(rng, self.vocabulary)
        seen: set[str] = set()
        out: list[CommandSample] = []
        active = list(families)
        misses = dict.fromkeys(active, 0)
        while len(out) < n and active:
            family = active[int(rng.integers(len(active)))]
            text, labels = FAMILY_FUNCTIONS[family](draw)
            text = re.sub(r"\s+", " ", text).strip()
            if text in seen:
                misses[family] += 1
                if misses[family] >= self.max_repeats:
                    active.remove(family)
                continue
            misses[family] = 0
            seen.add(text)
            out.append(CommandSample(text, {s: labels.get(s, NONE) for s in SLOTS}, family))
        return out


def split(samples: list[CommandSample], test_fraction: float = 0.1, seed: int = 0,
          heldout_families: tuple[str, ...] = HELDOUT_FAMILIES, validation_fraction: float = 0.0,
          validation_families: tuple[str, ...] = ()) -> Splits:
    """Random test split over the non-held-out families, every sample of the held-out families, and
    out of the rest the validation families' samples and a random ``validation_fraction`` slice.

    The two test sets do not depend on the validation arguments.
    """
    held = set(heldout_families)
    if held & set(validation_families):
        raise InputError(f"validation families {sorted(held & set(validation_families))} are held-out test families")
    rest = [s for s in samples if s.family not in held]
    heldout = [s for s in samples if s.family in held]
    order = np.random.default_rng(seed).permutation(len(rest))
    n_test = int(round(test_fraction * len(rest)))
    test = [rest[i] for i in order[:n_test]]
    remaining = [rest[i] for i in order[n_test:]]
    val_fams = set(validation_families)
    val_families = [s for s in remaining if s.family in val_fams]
    remaining = [s for s in remaining if s.family not in val_fams]
    n_val = int(round(validation_fraction * len(remaining)))
    return Splits(remaining[n_val:], test, heldout, tuple(heldout_families), remaining[:n_val], val_families)
