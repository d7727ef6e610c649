"""The building blocks of the generated commands: phrase lists and their seeded drawing.

`Draw(rng, vocabulary)` draws labels, their surface words (synonyms from the vocabulary file) and
phrases: noun phrases (pronouns, attributes, position adjectives), where an object is, which way
to go, destinations and sources. `polite` wraps a command in a prefix ("hey robot", "could you
please") and a suffix ("please", "for me"), `maybe_location` adds where the object is, `join`
joins the non-empty parts. The template families of `hri.verbal.families` are built from these.
"""

from __future__ import annotations

import numpy as np

from hri.verbal.vocabulary import Vocabulary

PREFIXES = (
    "please", "hey robot", "robot", "hey robot please", "could you", "can you", "could you please",
    "can you please", "would you", "would you please", "i need you to", "i want you to",
    "okay robot", "now", "ok", "please could you", "robot please", "hey", "alright", "go ahead and",
    "i would like you to", "hello robot", "excuse me robot", "quick", "robot could you",
)
SUFFIXES = (
    "please", "for me", "now", "thanks", "thank you", "right now", "quickly", "please robot",
    "if you can", "when you can", "okay", "for me please", "carefully", "as soon as possible",
    "before you go", "so i can look at it", "when you come back", "if you can find it", "before we go",
)
DETERMINERS = ("the", "the", "the", "that", "this", "a", "my", "your", "the other")
PRONOUNS = ("it", "that", "this", "this one", "that one", "that thing", "the thing", "it",
            "something", "them")
RECIPIENTS = ("me", "me", "me", "us")

# Where an object is (position label -> phrases). "{place}" is filled with a random place word:
# the object lies there, which is not a destination.
LOCATIONS = {
    "left": ("on the left", "on your left", "to the left", "to your left", "on the left side",
             "on the far left", "at the left", "on my left", "over on the left", "on the left of the {place}"),
    "right": ("on the right", "on your right", "to the right", "to your right", "on the right side",
              "on the far right", "at the right", "on my right", "over on the right", "on the right of the {place}"),
    "middle": ("in the middle", "in the center", "in the centre", "at the center", "in the middle of the {place}",
               "in the center of the {place}", "right in the middle", "at the centre"),
    "front": ("in front", "at the front", "in the front", "in front of you", "in front of me", "up front",
              "at the front of the {place}"),
    "back": ("at the back", "in the back", "behind", "at the very back", "behind you", "at the back of the {place}",
             "in the back of the {place}"),
}
# Position words used as adjectives inside the noun phrase ("the leftmost cup").
POSITION_ADJECTIVES = {
    "left": ("left", "leftmost"), "right": ("right", "rightmost"), "middle": ("middle", "center", "centre"),
    "front": ("front",), "back": ("back",),
}
# Which way to go (navigation).
DIRECTIONS = {
    "left": ("left", "to the left", "to your left", "left side", "towards the left", "a bit left"),
    "right": ("right", "to the right", "to your right", "right side", "towards the right", "a bit right"),
    "front": ("forward", "forwards", "ahead", "straight ahead", "to the front", "a bit forward", "straight forward"),
    "back": ("back", "backward", "backwards", "to the back", "behind you", "a bit back", "behind"),
    "middle": ("to the middle", "to the center", "to the centre", "towards the middle"),
}
# Prepositions that make a place a destination, per place.
_ON = ("on", "onto", "on top of", "up on")
_IN = ("in", "into", "inside")
DEST_PREPOSITIONS = {
    "table": _ON, "shelf": _ON, "tray": _ON + _IN, "basket": _IN, "floor": ("on", "onto", "down on"),
    "counter": _ON, "drawer": _IN, "bin": _IN, "sink": _IN, "desk": _ON,
}
# Phrases that name where the object is taken from ("{place}" filled in): never a destination.
SOURCES = ("from the {place}", "off the {place}", "from the {place}", "out of the {place}",
           "that is on the {place}", "lying on the {place}", "sitting on the {place}", "from on the {place}",
           "on the {place}", "from inside the {place}", "in the {place}", "from the top of the {place}")


class Draw:
    """Seeded drawing of labels, surface words and phrases for one sample."""

    def __init__(self, rng: np.random.Generator, vocab: Vocabulary):
        self.rng, self.vocab = rng, vocab

    def pick(self, seq):
        return seq[int(self.rng.integers(len(seq)))]

    def chance(self, p: float) -> bool:
        return bool(self.rng.random() < p)

    def label(self, slot: str) -> str:
        return self.pick(self.vocab.labels[slot])

    def word(self, slot: str, label: str) -> str:
        """A surface word for a label: the label itself half of the time, else any synonym."""
        forms = self.vocab.surface_forms(slot, label)
        return label if len(forms) == 1 or self.chance(0.5) else self.pick(forms[1:])

    def place(self) -> str:
        return self.label("destination")

    def fill(self, phrase: str) -> str:
        return phrase.replace("{place}", self.place()) if "{place}" in phrase else phrase

    def location(self) -> tuple[str, str]:
        """(phrase, position label) for where an object is."""
        pos = self.label("position")
        return self.fill(self.pick(LOCATIONS[pos])), pos

    def direction(self) -> tuple[str, str]:
        pos = self.label("position")
        return self.pick(DIRECTIONS[pos]), pos

    def destination(self, dest: str | None = None) -> tuple[str, str]:
        dest = dest or self.label("destination")
        return f"{self.pick(DEST_PREPOSITIONS[dest])} the {dest}", dest

    def source(self) -> str:
        return self.fill(self.pick(SOURCES))

    def adjectives(self, p_color=0.5, p_size=0.35) -> tuple[list[str], dict[str, str]]:
        words, labels = [], {}
        if self.chance(p_size):
            labels["size"] = self.label("size")
            words.append(self.word("size", labels["size"]))
        if self.chance(p_color):
            labels["color"] = self.label("color")
            c = self.word("color", labels["color"])
            if words and self.chance(0.15):
                words.insert(0, c)  # "red big cup"
            else:
                words.append(c)
        return words, labels

    def noun_phrase(self, pronoun=0.15, one=0.08, position_adjective=0.06, article=None) -> tuple[str, dict]:
        """A noun phrase and its object/color/size(/position) labels."""
        r = self.rng.random()
        if r < pronoun:
            return self.pick(PRONOUNS), {}
        adjs, labels = self.adjectives()
        if self.chance(position_adjective):
            labels["position"] = self.label("position")
            adjs.insert(0, self.pick(POSITION_ADJECTIVES[labels["position"]]))
        det = article or self.pick(DETERMINERS)
        if r < pronoun + one and adjs:
            words = [*adjs, "one"]
        else:
            labels["object"] = self.label("object")
            words = [*adjs, self.word("object", labels["object"])]
        if det == "a" and words[0][0] in "aeiou":
            det = "an"
        return " ".join([det, *words]), labels

    def simple_noun_phrase(self) -> tuple[str, dict]:
        """A noun phrase that always names its object ("the red cup")."""
        return self.noun_phrase(pronoun=0.0, one=0.0, position_adjective=0.0)


def join(*parts: str) -> str:
    """The non-empty parts, space-separated."""
    return " ".join(p for p in parts if p)


def polite(d: Draw, core: str, p_prefix=0.55, p_suffix=0.35) -> str:
    """`core` with a random polite prefix (probability p_prefix) and suffix (p_suffix)."""
    prefix = d.pick(PREFIXES) if d.chance(p_prefix) else ""
    suffix = d.pick(SUFFIXES) if d.chance(p_suffix) else ""
    sep = ", " if prefix and d.chance(0.2) else " "
    return (prefix + sep + core if prefix else core) + (" " + suffix if suffix else "")


def maybe_location(d: Draw, labels: dict, p=0.35) -> str:
    """With probability p, where the object is (setting labels["position"]), unless it has a position."""
    if "position" in labels or not d.chance(p):
        return ""
    phrase, labels["position"] = d.location()
    return phrase
