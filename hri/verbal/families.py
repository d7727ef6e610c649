"""The template families of the generated commands (the paper's command dataset, Section 3.3).

Each family is a sentence frame such as "put NP on the DEST" or "there is NP LOC, bring it to me":
a function of a `hri.verbal.phrases.Draw` returning (text, labels). Look one up by name in
`FAMILY_FUNCTIONS` (`FAMILIES`: their names, in order); `HELDOUT_FAMILIES` are the families the
test holds out whole and `VALIDATION_FAMILIES` those training choices are made on
(`hri.verbal.dataset.split`). Draw samples with `hri.verbal.dataset.CommandGenerator`.
"""

from __future__ import annotations

from collections.abc import Callable

from hri.verbal.phrases import RECIPIENTS, Draw, join, maybe_location, polite


def _bring_me(d: Draw):
    """bring me the red cup (on the left)."""
    action = d.pick(("bring", "give", "hand", "fetch", "show", "find", "hand"))
    np_, lab = d.noun_phrase()
    return polite(d, join(action, d.pick(RECIPIENTS), np_, maybe_location(d, lab))), {"action": action, **lab}


def _bring_to_me(d: Draw):
    """bring the red cup to me / over here."""
    action = d.pick(("bring", "give", "hand", "fetch", "take"))
    np_, lab = d.noun_phrase()
    tail = d.pick(("to me", "over to me", "here", "over here", "to us", "back to me"))
    return polite(d, join(action, np_, maybe_location(d, lab), tail)), {"action": action, **lab}


def _take(d: Draw):
    """grab the large green box (on your right)."""
    action = d.pick(("grab", "take", "pick", "fetch", "find", "push", "move", "pick", "follow"))
    verb = "pick up" if action == "pick" else action
    np_, lab = d.noun_phrase()
    return polite(d, join(verb, np_, maybe_location(d, lab, 0.45))), {"action": action, **lab}


def _look_point(d: Draw):
    """look at / point at / point to the cup."""
    action = d.pick(("look", "point"))
    prep = d.pick(("at", "at", "to", "towards")) if action == "point" else d.pick(("at", "at", "over at"))
    np_, lab = d.noun_phrase()
    return polite(d, join(action, prep, np_, maybe_location(d, lab, 0.45))), {"action": action, **lab}


def _put_on(d: Draw):
    """put the jar on the table."""
    action = d.pick(("put", "place", "move", "push", "bring", "take", "put", "place"))
    np_, lab = d.noun_phrase()
    loc = maybe_location(d, lab, 0.25)
    back = "back" if action in ("put", "place") and d.chance(0.1) else ""
    phrase, dest = d.destination()
    if action in ("bring", "take", "move", "push") and d.chance(0.5):
        phrase = d.pick(("to the", "over to the", "onto the" if dest != "basket" else "into the")) + " " + dest
    return polite(d, join(action, np_, loc, back, phrase)), {"action": action, **lab, "destination": dest}


def _pick_up_particle(d: Draw):
    """pick it up / pick the red cup up (particle after the object)."""
    action = d.pick(("pick", "pick", "hand", "bring"))
    particle = {"pick": "up", "hand": "over", "bring": "over"}[action]
    np_, lab = d.noun_phrase(pronoun=0.35)
    loc = maybe_location(d, lab, 0.3) if action == "pick" else ""
    return polite(d, join(action, np_, particle, loc)), {"action": action, **lab}


def _take_from(d: Draw):
    """take the cup from the shelf (a source, not a destination)."""
    verb = d.pick(("take", "grab", "pick up", "fetch", "bring me", "give me", "hand me"))
    action = verb.split()[0]
    np_, lab = d.simple_noun_phrase() if d.chance(0.7) else d.noun_phrase()
    return polite(d, join(verb, np_, d.source())), {"action": action, **lab}


def _from_to(d: Draw):
    """move the cup from the table to the shelf."""
    action = d.pick(("move", "take", "bring", "put", "place", "push"))
    np_, lab = d.simple_noun_phrase()
    src = d.place()
    phrase, dest = d.destination()
    if action in ("move", "take", "bring", "push") and d.chance(0.5):
        phrase = "to the " + dest
    source = d.pick((f"from the {src}", f"off the {src}", f"on the {src}", f"out of the {src}"))
    return polite(d, join(action, np_, source, phrase)), {"action": action, **lab, "destination": dest}


def _location_first(d: Draw):
    """on your right, grab the large green box."""
    loc, pos = d.location()
    action = d.pick(("grab", "take", "bring", "give", "hand", "fetch", "find", "pick"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    np_, lab = d.noun_phrase(position_adjective=0.0)
    sep = d.pick((", ", " ", ", please "))
    return loc + sep + polite(d, join(verb, np_), p_prefix=0.2), {"action": action, **lab, "position": pos}


def _topic_pronoun(d: Draw):
    """the red cup on the left, put it on the shelf."""
    np_, lab = d.simple_noun_phrase()
    loc = maybe_location(d, lab, 0.4)
    action = d.pick(("put", "place", "bring", "give", "grab", "take", "move", "hand"))
    pron = d.pick(("it", "that", "it", "this one"))
    labels = {"action": action, **lab}
    if action in ("put", "place", "move") or (action in ("bring", "take") and d.chance(0.5)):
        phrase, labels["destination"] = d.destination()
        rest = join(action, pron, phrase)
    elif action in ("bring", "give", "hand"):
        rest = join(action, pron, "to me")
    else:
        rest = join(action, pron)
    return join(np_, loc) + d.pick((", ", " ", " and ", ", now ")) + polite(d, rest, p_prefix=0.25), labels


def _there_is(d: Draw):
    """there is a red cup on the left, bring it to me."""
    intro = d.pick(("there is", "there's", "i see", "you can see", "there is", "look, there is"))
    np_, lab = d.noun_phrase(pronoun=0.0, one=0.0, position_adjective=0.0, article=d.pick(("a", "a", "the", "one")))
    loc = maybe_location(d, lab, 0.8)
    action = d.pick(("bring", "give", "grab", "take", "put", "fetch", "hand", "pick", "place", "move", "push"))
    labels = {"action": action, **lab}
    pron = d.pick(("it", "it", "that", "that one", "this one"))
    if action in ("put", "place") or (action in ("take", "move", "push") and d.chance(0.4)):
        phrase, labels["destination"] = d.destination()
        rest = join(action, pron, phrase)
    elif action in ("bring", "give", "hand", "fetch"):
        rest = join(action, d.pick((f"{pron} to me", f"me {pron}", f"{pron} over", f"{pron} here")))
    elif action == "pick":
        rest = f"pick {pron} up"
    else:
        rest = join(action, pron)
    return join(intro, np_, loc) + d.pick((", ", " ", " so ", ", please ")) + rest, labels


def _the_one(d: Draw):
    """grab the one on the left / the red one in the middle."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "push", "fetch"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    adjs, lab = d.adjectives(0.4, 0.3)
    loc, pos = d.location()
    rel = d.pick(("", "that is", "which is", "that's"))
    return polite(d, join(verb, "the", *adjs, "one", rel, loc)), {"action": action, **lab, "position": pos}


def _relative_location(d: Draw):
    """bring me the cup that is in the middle."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "move", "push", "fetch", "look", "point"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me",
            "look": "look at", "point": "point at"}.get(action, action)
    np_, lab = d.simple_noun_phrase()
    loc, pos = d.location()
    rel = d.pick(("that is", "which is", "that's", "sitting", "lying", "located", "that you see"))
    return polite(d, join(verb, np_, rel, loc)), {"action": action, **lab, "position": pos}


def _relative_attribute(d: Draw):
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
    return polite(d, join(verb, "the", obj, rel, " and ".join(attrs))), labels


def _appositive(d: Draw):
    """grab the box, the green one."""
    action = d.pick(("grab", "take", "bring", "give", "hand", "pick", "find", "fetch", "push", "move"))
    verb = {"pick": "pick up", "bring": "bring me", "give": "give me", "hand": "hand me"}.get(action, action)
    obj = d.label("object")
    adjs, lab = d.adjectives(0.7, 0.5)
    if not adjs:
        lab["color"] = d.label("color")
        adjs = [d.word("color", lab["color"])]
    mid = d.pick(("the", "i mean the", "no the", "the"))
    return polite(d, f"{verb} the {obj}, {join(mid, *adjs, 'one')}"), {"action": action, "object": obj, **lab}


def _want(d: Draw):
    """i need the blue cup / i want the cup moved to the sink (no action word: action none)."""
    intro = d.pick(("i need", "i want", "i would like", "can i have", "i'd like", "may i have", "i need", "let me have"))
    np_, lab = d.noun_phrase(pronoun=0.1)
    if intro in ("i need", "i want", "i would like", "i'd like") and d.chance(0.35):
        # "i want the cup moved to the sink": where it should end up
        lab["destination"] = d.label("destination")
        phrase = f"{d.pick(('moved to', 'put into', 'moved onto', 'put onto', 'over on', 'taken to'))} the {lab['destination']}"
    else:
        phrase = maybe_location(d, lab, 0.3)
    return polite(d, join(intro, np_, phrase), p_prefix=0.2), lab


def _bare(d: Draw):
    """the red cup please (action none)."""
    np_, lab = d.simple_noun_phrase()
    return join(np_, maybe_location(d, lab, 0.3), d.pick(("please", "please", "now", "", "for me"))), lab


def _navigate(d: Draw):
    """go left / turn to your right / move forward / look behind you."""
    action = d.pick(("go", "turn", "move", "look", "point", "come", "go", "turn"))
    phrase, pos = d.direction()
    if action == "come" and pos not in ("front", "back"):
        action = "go"
    if action == "turn" and pos in ("front", "back") and d.chance(0.5):
        phrase = {"front": "to face forward", "back": "back"}[pos]
    if action == "point":
        phrase = d.pick(("to the ", "towards the ", "")) + pos if pos != "front" else "forward"
    return polite(d, join(action, phrase)), {"action": action, "position": pos}


def _go_to(d: Draw):
    """go to the table / come over to the desk."""
    action = d.pick(("go", "come", "move", "go", "turn"))
    dest = d.label("destination")
    prep = d.pick(("to the", "over to the", "towards the", "to the", "back to the")) if action != "turn" else "towards the"
    return polite(d, join(action, prep, dest)), {"action": action, "destination": dest}


def _short(d: Draw):
    """stop / come here / follow me."""
    action, text = d.pick((
        ("stop", "stop"), ("stop", "stop now"), ("stop", "stop moving"), ("stop", "stop right there"),
        ("stop", "stop that"), ("come", "come here"), ("come", "come to me"), ("come", "come with me"),
        ("come", "come over here"), ("follow", "follow me"), ("follow", "follow me please"),
        ("follow", "follow me closely"), ("stop", "please stop"), ("come", "come closer"),
        ("look", "look here"), ("look", "look at me"), ("follow", "follow"), ("stop", "stop it"),
    ))
    return polite(d, text, p_prefix=0.5, p_suffix=0.3), {"action": action}


def _follow_find(d: Draw):
    """find the cup / show me where the cup is / follow the ball."""
    action = d.pick(("find", "show", "follow", "look", "find"))
    verb = {"show": "show me where", "look": "look for", "find": "find"}.get(action, action)
    np_, lab = d.simple_noun_phrase()
    tail = " is" if action == "show" else ""
    return polite(d, join(verb, np_) + tail), {"action": action, **lab}


def _push_direction(d: Draw):
    """push the box to the left / move the cup forward (which way it goes)."""
    action = d.pick(("push", "move", "push", "turn"))
    np_, lab = d.noun_phrase(position_adjective=0.0)
    phrase, pos = d.direction()
    return polite(d, join(action, np_, phrase)), {"action": action, **lab, "position": pos}


def _put_down(d: Draw):
    """put it down (on the floor) / set the cup down."""
    action = d.pick(("put", "place", "put"))
    np_, lab = d.noun_phrase(pronoun=0.3)
    labels = {"action": action, **lab}
    if d.chance(0.4):
        phrase, labels["destination"] = d.destination(d.pick(("floor", "table", "desk", "counter", "tray")))
        text = join(action, np_, "down", phrase)
    else:
        text = join(action, np_, "down")
    return polite(d, text), labels


def _and_then(d: Draw):
    """grab the cup and put it in the sink (the first verb is the action)."""
    action = d.pick(("grab", "take", "pick", "fetch"))
    verb = "pick up" if action == "pick" else action
    np_, lab = d.noun_phrase(pronoun=0.0)
    phrase, dest = d.destination()
    second = d.pick(("put", "place", "drop", "leave"))
    return polite(d, join(verb, np_, "and", second, "it", phrase)), {"action": action, **lab, "destination": dest}


def _need_you(d: Draw):
    """the blue cup needs to go on the shelf / the cup goes in the sink (action none)."""
    np_, lab = d.simple_noun_phrase()
    phrase, dest = d.destination()
    verb = d.pick(("goes", "needs to go", "should go", "belongs", "has to go"))
    return join(np_, verb, phrase), {**lab, "destination": dest}


def _hand_to_me_dest(d: Draw):
    """bring me the cup from the table (source) vs bring the cup to the table (destination)."""
    action = d.pick(("bring", "take", "fetch", "move"))
    np_, lab = d.noun_phrase()
    phrase = d.pick(("to the", "over to the", "back to the"))
    dest = d.label("destination")
    loc = maybe_location(d, lab, 0.3)
    return polite(d, join(action, np_, loc, phrase, dest)), {"action": action, **lab, "destination": dest}


def _where_question(d: Draw):
    """where is the red cup / can you find the cup (action find)."""
    verb = d.pick(("find", "can you find", "could you find", "try to find", "help me find", "search for and find"))
    np_, lab = d.simple_noun_phrase()
    return join(verb, np_, maybe_location(d, lab, 0.2)), {"action": "find", **lab}


FAMILY_FUNCTIONS: dict[str, Callable[[Draw], tuple[str, dict]]] = {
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
