"""A deterministic generator of labelled robot commands (the paper's command dataset, Section 3.3).

Every sample comes from one *template family* (a sentence frame such as "put NP on the DEST" or
"there is NP LOC, bring it to me"). Prefixes ("hey robot", "could you please"), suffixes
("please", "for me"), noun phrases (pronouns, several attributes, relative clauses) and the
surface words of every label (synonyms from the vocabulary file) are drawn independently, so the
same building blocks appear in many families. `split` holds out whole families (`HELDOUT_FAMILIES`:
about every fifth family) to measure generalisation to phrasings never trained on, and sets aside
other whole families (`VALIDATION_FAMILIES`) and a random slice on which training choices are made.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from hri.errors import InputError
from hri.verbal.vocabulary import NONE, SLOTS, Vocabulary

PAPER_DATASET_SIZE = 154_065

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


class _Draw:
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


def _join(*parts: str) -> str:
    return " ".join(p for p in parts if p)


def _polite(d: _Draw, core: str, p_prefix=0.55, p_suffix=0.35) -> str:
    prefix = d.pick(PREFIXES) if d.chance(p_prefix) else ""
    suffix = d.pick(SUFFIXES) if d.chance(p_suffix) else ""
    sep = ", " if prefix and d.chance(0.2) else " "
    return (prefix + sep + core if prefix else core) + (" " + suffix if suffix else "")


def _maybe_location(d: _Draw, labels: dict, p=0.35) -> str:
    if "position" in labels or not d.chance(p):
        return ""
    phrase, labels["position"] = d.location()
    return phrase


# --- template families: each returns (text, labels) ---------------------------------------------

def _bring_me(d: _Draw):
    """bring me the red cup (on the left)."""
    action = d.pick(("bring", "give", "hand", "fetch", "show", "find", "hand"))
    np_, lab = d.noun_phrase()
    return _polite(d, _join(action, d.pick(RECIPIENTS), np_, _maybe_location(d, lab))), {"action": action, **lab}


def _bring_to_me(d: _Draw):
    """bring the red cup to me / over here."""
    action = d.pick(("bring", "give", "hand", "fetch", "take"))
    np_, lab = d.noun_phrase()
    tail = d.pick(("to me", "over to me", "here", "over here", "to us", "back to me"))
    return _polite(d, _join(action, np_, _maybe_location(d, lab), tail)), {"action": action, **lab}


def _take(d: _Draw):
    """grab the large green box (on your right)."""
    action = d.pick(("grab", "take", "pick", "fetch", "find", "push", "move", "pick", "follow"))
    verb = "pick up" if action == "pick" else action
    np_, lab = d.noun_phrase()
    return _polite(d, _join(verb, np_, _maybe_location(d, lab, 0.45))), {"action": action, **lab}


def _look_point(d: _Draw):
    """look at / point at / point to the cup."""
    action = d.pick(("look", "point"))
    prep = d.pick(("at", "at", "to", "towards")) if action == "point" else d.pick(("at", "at", "over at"))
    np_, lab = d.noun_phrase()
    return _polite(d, _join(action, prep, np_, _maybe_location(d, lab, 0.45))), {"action": action, **lab}


def _put_on(d: _Draw):
    """put the jar on the table."""
    action = d.pick(("put", "place", "move", "push", "bring", "take", "put", "place"))
    np_, lab = d.noun_phrase()
    loc = _maybe_location(d, lab, 0.25)
    back = "back" if action in ("put", "place") and d.chance(0.1) else ""
    phrase, dest = d.destination()
    if action in ("bring", "take", "move", "push") and d.chance(0.5):
        phrase = d.pick(("to the", "over to the", "onto the" if dest != "basket" else "into the")) + " " + dest
    return _polite(d, _join(action, np_, loc, back, phrase)), {"action": action, **lab, "destination": dest}


def _pick_up_particle(d: _Draw):
    """pick it up / pick the red cup up (particle after the object)."""
    action = d.pick(("pick", "pick", "hand", "bring"))
    particle = {"pick": "up", "hand": "over", "bring": "over"}[action]
    np_, lab = d.noun_phrase(pronoun=0.35)
    loc = _maybe_location(d, lab, 0.3) if action == "pick" else ""
    return _polite(d, _join(action, np_, particle, loc)), {"action": action, **lab}


def _take_from(d: _Draw):
    """take the cup from the shelf (a source, not a destination)."""
    verb = d.pick(("take", "grab", "pick up", "fetch", "bring me", "give me", "hand me"))
    action = verb.split()[0]
    np_, lab = d.simple_noun_phrase() if d.chance(0.7) else d.noun_phrase()
    return _polite(d, _join(verb, np_, d.source())), {"action": action, **lab}


def _from_to(d: _Draw):
    """move the cup from the table to the shelf."""
    action = d.pick(("move", "take", "bring", "put", "place", "push"))
    np_, lab = d.simple_noun_phrase()
    src = d.place()
    phrase, dest = d.destination()
    if action in ("move", "take", "bring", "push") and d.chance(0.5):
        phrase = "to the " + dest
    source = d.pick((f"from the {src}", f"off the {src}", f"on the {src}", f"out of the {src}"))
    return _polite(d, _join(action, np_, source, phrase)), {"action": action, **lab, "destination": dest}


def _location_first(d: _Draw):
    """on your right, grab the large green box."""
    loc, pos = d.location()
    action = d.pick(("grab", "take", "bring", "give", "hand", "fetch", "find", "pick"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    np_, lab = d.noun_phrase(position_adjective=0.0)
    sep = d.pick((", ", " ", ", please "))
    return loc + sep + _polite(d, _join(verb, np_), p_prefix=0.2), {"action": action, **lab, "position": pos}


def _topic_pronoun(d: _Draw):
    """the red cup on the left, put it on the shelf."""
    np_, lab = d.simple_noun_phrase()
    loc = _maybe_location(d, lab, 0.4)
    action = d.pick(("put", "place", "bring", "give", "grab", "take", "move", "hand"))
    pron = d.pick(("it", "that", "it", "this one"))
    labels = {"action": action, **lab}
    if action in ("put", "place", "move") or (action in ("bring", "take") and d.chance(0.5)):
        phrase, labels["destination"] = d.destination()
        rest = _join(action, pron, phrase)
    elif action in ("bring", "give", "hand"):
        rest = _join(action, pron, "to me")
    else:
        rest = _join(action, pron)
    return _join(np_, loc) + d.pick((", ", " ", " and ", ", now ")) + _polite(d, rest, p_prefix=0.25), labels


def _there_is(d: _Draw):
    """there is a red cup on the left, bring it to me."""
    intro = d.pick(("there is", "there's", "i see", "you can see", "there is", "look, there is"))
    np_, lab = d.noun_phrase(pronoun=0.0, one=0.0, position_adjective=0.0, article=d.pick(("a", "a", "the", "one")))
    loc = _maybe_location(d, lab, 0.8)
    action = d.pick(("bring", "give", "grab", "take", "put", "fetch", "hand", "pick", "place", "move", "push"))
    labels = {"action": action, **lab}
    pron = d.pick(("it", "it", "that", "that one", "this one"))
    if action in ("put", "place") or (action in ("take", "move", "push") and d.chance(0.4)):
        phrase, labels["destination"] = d.destination()
        rest = _join(action, pron, phrase)
    elif action in ("bring", "give", "hand", "fetch"):
        rest = _join(action, d.pick((f"{pron} to me", f"me {pron}", f"{pron} over", f"{pron} here")))
    elif action == "pick":
        rest = f"pick {pron} up"
    else:
        rest = _join(action, pron)
    return _join(intro, np_, loc) + d.pick((", ", " ", " so ", ", please ")) + rest, labels


def _the_one(d: _Draw):
    """grab the one on the left / the red one in the middle."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "push", "fetch"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    adjs, lab = d.adjectives(0.4, 0.3)
    loc, pos = d.location()
    rel = d.pick(("", "that is", "which is", "that's"))
    return _polite(d, _join(verb, "the", *adjs, "one", rel, loc)), {"action": action, **lab, "position": pos}


def _relative_location(d: _Draw):
    """bring me the cup that is in the middle."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "move", "push", "fetch", "look", "point"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me",
            "look": "look at", "point": "point at"}.get(action, action)
    np_, lab = d.simple_noun_phrase()
    loc, pos = d.location()
    rel = d.pick(("that is", "which is", "that's", "sitting", "lying", "located", "that you see"))
    return _polite(d, _join(verb, np_, rel, loc)), {"action": action, **lab, "position": pos}


def _relative_attribute(d: _Draw):
    """grab the box that is green / the cup which is big and red."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "fetch", "move"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    obj = d.label("object")
    labels = {"action": action, "object": obj}
    attrs = []
    if d.chance(0.75):
        labels["color"] = d.label("color")
        attrs.append(d.word("color", labels["color"]))
    if not attrs or d.chance(0.4):
        labels["size"] = d.label("size")
        attrs.insert(int(d.rng.integers(len(attrs) + 1)), d.word("size", labels["size"]))
    rel = d.pick(("that is", "which is", "that's", "that looks"))
    return _polite(d, _join(verb, "the", obj, rel, " and ".join(attrs))), labels


def _appositive(d: _Draw):
    """grab the box, the green one."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "fetch", "push", "move"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    obj = d.label("object")
    adjs, lab = d.adjectives(0.7, 0.5)
    if not adjs:
        lab["color"] = d.label("color")
        adjs = [d.word("color", lab["color"])]
    mid = d.pick(("the", "i mean the", "no the", "the"))
    return _polite(d, f"{verb} the {obj}, {_join(mid, *adjs, 'one')}"), {"action": action, "object": obj, **lab}


def _want(d: _Draw):
    """i need the blue cup / i want the cup moved to the sink (no action word: action none)."""
    intro = d.pick(("i need", "i want", "i would like", "can i have", "i'd like", "may i have", "i need", "let me have"))
    np_, lab = d.noun_phrase(pronoun=0.1)
    if intro in ("i need", "i want", "i would like", "i'd like") and d.chance(0.35):
        # "i want the cup moved to the sink": where it should end up
        lab["destination"] = d.label("destination")
        phrase = f"{d.pick(('moved to', 'put into', 'moved onto', 'put onto', 'over on', 'taken to'))} the {lab['destination']}"
    else:
        phrase = _maybe_location(d, lab, 0.3)
    return _polite(d, _join(intro, np_, phrase), p_prefix=0.2), lab


def _bare(d: _Draw):
    """the red cup please (action none)."""
    np_, lab = d.simple_noun_phrase()
    return _join(np_, _maybe_location(d, lab, 0.3), d.pick(("please", "please", "now", "", "for me"))), lab


def _navigate(d: _Draw):
    """go left / turn to your right / move forward / look behind you."""
    action = d.pick(("go", "turn", "move", "look", "point", "come", "go", "turn"))
    phrase, pos = d.direction()
    if action == "come" and pos not in ("front", "back"):
        action = "go"
    if action == "turn" and pos in ("front", "back") and d.chance(0.5):
        phrase = {"front": "to face forward", "back": "back"}[pos]
    if action == "point":
        phrase = d.pick(("to the ", "towards the ", "")) + pos if pos != "front" else "forward"
    return _polite(d, _join(action, phrase)), {"action": action, "position": pos}


def _go_to(d: _Draw):
    """go to the table / come over to the desk."""
    action = d.pick(("go", "come", "move", "go", "turn"))
    dest = d.label("destination")
    prep = d.pick(("to the", "over to the", "towards the", "to the", "back to the")) if action != "turn" else "towards the"
    return _polite(d, _join(action, prep, dest)), {"action": action, "destination": dest}


def _short(d: _Draw):
    """stop / come here / follow me."""
    action, text = d.pick((
        ("stop", "stop"), ("stop", "stop now"), ("stop", "stop moving"), ("stop", "stop right there"),
        ("stop", "stop that"), ("come", "come here"), ("come", "come to me"), ("come", "come with me"),
        ("come", "come over here"), ("follow", "follow me"), ("follow", "follow me please"),
        ("follow", "follow me closely"), ("stop", "please stop"), ("come", "come closer"),
        ("look", "look here"), ("look", "look at me"), ("follow", "follow"), ("stop", "stop it"),
    ))
    return _polite(d, text, p_prefix=0.5, p_suffix=0.3), {"action": action}


def _follow_find(d: _Draw):
    """find the cup / show me where the cup is / follow the ball."""
    action = d.pick(("find", "show", "follow", "look", "find"))
    verb = {"show": "show me where", "look": "look for", "find": "find"}.get(action, action)
    np_, lab = d.simple_noun_phrase()
    tail = " is" if action == "show" else ""
    return _polite(d, _join(verb, np_) + tail), {"action": action, **lab}


def _push_direction(d: _Draw):
    """push the box to the left / move the cup forward (which way it goes)."""
    action = d.pick(("push", "move", "push", "turn"))
    np_, lab = d.noun_phrase(position_adjective=0.0)
    phrase, pos = d.direction()
    return _polite(d, _join(action, np_, phrase)), {"action": action, **lab, "position": pos}


def _put_down(d: _Draw):
    """put it down (on the floor) / set the cup down."""
    action = d.pick(("put", "place", "put"))
    np_, lab = d.noun_phrase(pronoun=0.3)
    labels = {"action": action, **lab}
    if d.chance(0.4):
        phrase, labels["destination"] = d.destination(d.pick(("floor", "table", "desk", "counter", "tray")))
        text = _join(action, np_, "down", phrase)
    else:
        text = _join(action, np_, "down")
    return _polite(d, text), labels


def _and_then(d: _Draw):
    """grab the cup and put it in the sink (the first verb is the action)."""
    action = d.pick(("grab", "take", "pick", "fetch"))
    verb = "pick up" if action == "pick" else action
    np_, lab = d.noun_phrase(pronoun=0.0)
    phrase, dest = d.destination()
    second = d.pick(("put", "place", "drop", "leave"))
    return _polite(d, _join(verb, np_, "and", second, "it", phrase)), {"action": action, **lab, "destination": dest}


def _need_you(d: _Draw):
    """the blue cup needs to go on the shelf / the cup goes in the sink (action none)."""
    np_, lab = d.simple_noun_phrase()
    phrase, dest = d.destination()
    verb = d.pick(("goes", "needs to go", "should go", "belongs", "has to go"))
    return _join(np_, verb, phrase), {**lab, "destination": dest}


def _hand_to_me_dest(d: _Draw):
    """bring me the cup from the table (source) vs bring the cup to the table (destination)."""
    action = d.pick(("bring", "take", "fetch", "move"))
    np_, lab = d.noun_phrase()
    phrase = d.pick(("to the", "over to the", "back to the"))
    dest = d.label("destination")
    loc = _maybe_location(d, lab, 0.3)
    return _polite(d, _join(action, np_, loc, phrase, dest)), {"action": action, **lab, "destination": dest}


def _where_question(d: _Draw):
    """where is the red cup / can you find the cup (action find)."""
    verb = d.pick(("find", "can you find", "could you find", "try to find", "help me find", "search for and find"))
    np_, lab = d.simple_noun_phrase()
    return _join(verb, np_, _maybe_location(d, lab, 0.2)), {"action": "find", **lab}


FAMILY_FUNCTIONS: dict[str, Callable[[_Draw], tuple[str, dict]]] = {
    "bring_me": _bring_me,
    "bring_to_me": _bring_to_me,
    "take": _take,
    "look_point": _look_point,
    "pick_up_particle": _pick_up_particle,
    "put_on": _put_on,
    "take_from": _take_from,
    "from_to": _from_to,
    "location_first": _location_first,
    "topic_pronoun": _topic_pronoun,
    "there_is": _there_is,
    "the_one": _the_one,
    "relative_location": _relative_location,
    "relative_attribute": _relative_attribute,
    "appositive": _appositive,
    "want": _want,
    "bare": _bare,
    "navigate": _navigate,
    "go_to": _go_to,
    "short": _short,
    "follow_find": _follow_find,
    "push_direction": _push_direction,
    "put_down": _put_down,
    "and_then": _and_then,
    "need_you": _need_you,
    "hand_to_me_dest": _hand_to_me_dest,
    "where_question": _where_question,
}
FAMILIES: tuple[str, ...] = tuple(FAMILY_FUNCTIONS)
# Every fifth family, except that "short" (the only family saying "stop") is replaced by the
# family after it, so every label is still trained on.
HELDOUT_FAMILIES: tuple[str, ...] = ("pick_up_particle", "topic_pronoun", "appositive", "follow_find", "need_you")
# Model-selection families, never the test: for each held-out family, the training family that
# shares its structural trait (so validation predicts generalisation of that kind) without copying it:
# a particle after the object ("put it down" / "pick it up"), the object named in a first clause and
# acted on through a pronoun in a second ("there is a cup, bring it" / "the cup, bring it"),
# attributes after the noun ("the box that is green" / "the box, the green one"), the action verb
# inside a longer verb phrase ("help me find the cup" / "look for the cup"), and no action word with
# the goal stated by a predicate ("i want the cup moved to the sink" / "the cup goes in the sink").
VALIDATION_FAMILIES: tuple[str, ...] = ("put_down", "there_is", "relative_attribute", "where_question", "want")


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
        draw = _Draw(rng, self.vocabulary)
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
