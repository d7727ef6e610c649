"""Fusion of a parsed verbal command with pointing, gaze and the objects in view (paper Sections 4.4-4.5)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Protocol

from hri.errors import InputError
from hri.fusion.objects import SceneObject
from hri.fusion.position import resolve_position
from hri.fusion.task import NEED_ACTION, NEED_OBJECT, Feedback, TaskConfiguration

NAVIGATION_ACTIONS = ("go", "turn", "stop", "come", "follow")
GAZE_CONFLICT = ("gaze", "ask")


class CommandSlots(Protocol):
    """What fusion reads from a command (``hri.verbal.ParsedCommand`` has these); None = absent."""

    action: str | None
    object: str | None
    color: str | None
    size: str | None
    position: str | None
    destination: str | None


class Fuser:
    """Identify the object of a command from speech, pointing and gaze.

    Priority, as in the paper: the pointed-at object wins over speech when they disagree (speech
    to text can miss words), and over gaze; ours, with ``outvote_pointing`` (the default): when
    speech rules the pointed object out and the nearest gazed object is one speech allows, two cues
    agree against one and the gazed object wins (a body landmarker guesses arms it cannot see, and
    a guessed arm "points"). Gaze supplements the same way when nobody points: among the gazed
    objects (nearest first) the first one speech allows is taken, else (``gaze_conflict="gaze"``)
    the nearest gazed object wins over speech. Without pointing or gaze, speech must single out one object (noun, colour,
    size, then the position word resolved in the image frame among those), otherwise the result is
    :class:`Feedback`. Commands whose action is in ``navigation_actions`` and that name no object
    ("go left") need none. A command without an action gets Feedback "Need additional information
    to identify action" whose candidates are the identified object (or the objects in question).

    Parameters
    ----------
    position_margin_px : a position word picks one object only if it leads the runner-up by more
        than this many pixels (see :func:`resolve_position`).
    navigation_actions : actions that need no object when the command names none.
    gaze_conflict : when no gazed object fits the spoken description: "gaze" (the nearest gazed
        object wins, as pointing does) or "ask" (Feedback: gaze is coarser than pointing).
    outvote_pointing : speech and the nearest gazed object agreeing on an object overrule a pointing
        gesture at another (False: pointing always wins, the paper's rule). Chosen on the fusion
        suite's development scenes (populations/development.toml: seeds 1 and 2, 138 scenes, and
        seed 1 --set per_group=full, the 273 pointing and gaze scenes of voice en-us): of the 4
        scenes with both a pointed and a gazed object, all gaze scenes whose person's arms were
        hidden behind the table while MediaPipe drew a forearm "pointing" across (the short 1.58 m
        group's; wrist visibility 0.72), it changes the 2 where the user said "give me that book"
        and gazed nearest at the blue book while the guessed arm met the cracker box: wrong ->
        right, none right -> wrong (the other 2 said "give me that" / "that box", which the pointed
        box fits). No paper scenario has both cues.
    """

    def __init__(self, position_margin_px: float = 20.0, navigation_actions: Sequence[str] = NAVIGATION_ACTIONS,
                 gaze_conflict: str = "gaze", outvote_pointing: bool = True):
        if gaze_conflict not in GAZE_CONFLICT:
            raise InputError(f"Fuser: gaze_conflict={gaze_conflict!r}; choose one of {', '.join(GAZE_CONFLICT)}")
        self.position_margin_px = position_margin_px
        self.navigation_actions = tuple(navigation_actions)
        self.gaze_conflict = gaze_conflict
        self.outvote_pointing = bool(outvote_pointing)

    def fuse(
        self,
        objects: Sequence[SceneObject],
        command: CommandSlots,
        pointed: str | None = None,
        gazed: str | Sequence[str] | None = None,
    ) -> TaskConfiguration | Feedback:
        """Fuse one command.

        ``objects``: the objects in view; ``pointed``: id of the pointed-at object (None: not
        pointing or the pointing line meets no object); ``gazed``: id of the gazed-at object, or
        the ids of every object within the gaze threshold, nearest first (None: none).
        """
        objects = list(objects)
        by_id: dict[str, SceneObject] = {}
        for obj in objects:
            if obj.id in by_id:
                raise InputError(f"object id {obj.id!r} appears twice in the view")
            by_id[obj.id] = obj
        gaze_ids = [gazed] if isinstance(gazed, str) else list(gazed or [])
        for cue, ids in (("pointed", [pointed] if pointed is not None else []), ("gazed", gaze_ids)):
            for object_id in ids:
                if object_id not in by_id:
                    raise InputError(f"{cue} object {object_id!r} is not among the objects in view ({', '.join(by_id) or 'none'})")

        slots = dict(color=command.color, size=command.size, position=command.position, destination=command.destination)
        names_object = bool(command.object or command.color or command.size)
        if command.action in self.navigation_actions and not names_object and pointed is None:
            return TaskConfiguration(command.action, None, None, **slots, decided_by="speech", cues=("speech",))
        found = self._identify(objects, by_id, command, pointed, gaze_ids)
        if command.action is None:
            if isinstance(found, Feedback):
                return Feedback(NEED_ACTION, f"the command has no action; {found.reason}", found.candidates)
            return Feedback(NEED_ACTION, f"the command has no action; the object is {found[0].id}", (found[0].id,))
        if isinstance(found, Feedback):
            return found
        chosen, decided_by, cues, conflicts = found
        return TaskConfiguration(
            command.action, chosen.id, chosen.name, dict(chosen.attributes), **slots,
            decided_by=decided_by, cues=tuple(cues), conflicts=tuple(conflicts),
        )

    def _identify(self, objects, by_id, command, pointed, gaze_ids):
        """(object, decided_by, cues, conflicts) of the identified object, or Feedback."""
        constrained = bool(command.object or command.color or command.size or command.position)
        spoken = self._spoken_candidates(objects, command)
        reference = _describe(command)

        def spoken_text() -> str:
            return f"speech ({reference}) matched {', '.join(o.id for o in spoken) or 'no object in view'}"

        outvoted = (pointed is not None and self.outvote_pointing and constrained and gaze_ids
                    and by_id[pointed] not in spoken and by_id[gaze_ids[0]] in spoken)
        if outvoted:
            return (by_id[gaze_ids[0]], "gaze", ["gaze", "speech"],
                    [f"{spoken_text()}; gaze at {gaze_ids[0]} agrees; pointing at {pointed} outvoted"])
        if pointed is not None:
            chosen = by_id[pointed]
            cues, conflicts = ["pointing"], []
            if constrained:
                if chosen in spoken:
                    cues.append("speech")
                else:
                    conflicts.append(f"{spoken_text()}; pointing at {pointed} wins")
            if gaze_ids:
                if pointed in gaze_ids:
                    cues.append("gaze")
                else:
                    conflicts.append(f"gaze at {gaze_ids[0]}; pointing at {pointed} wins")
            return chosen, "pointing", cues, conflicts

        if gaze_ids:
            if not constrained:
                return by_id[gaze_ids[0]], "gaze", ["gaze"], []
            agreeing = [g for g in gaze_ids if by_id[g] in spoken]
            if agreeing:
                return by_id[agreeing[0]], "gaze", ["gaze", "speech"], []
            if self.gaze_conflict == "ask":
                return Feedback(NEED_OBJECT, f"{spoken_text()}; gaze at {gaze_ids[0]} disagrees",
                                tuple(dict.fromkeys([*gaze_ids, *(o.id for o in spoken)])))
            return by_id[gaze_ids[0]], "gaze", ["gaze"], [f"{spoken_text()}; gaze at {gaze_ids[0]} wins"]

        if len(spoken) == 1:
            return spoken[0], "speech", ["speech"], []
        if not objects:
            return Feedback(NEED_OBJECT, "no objects in view")
        if not constrained:
            return Feedback(NEED_OBJECT, f"the command does not say which of the {len(objects)} objects in view", tuple(by_id))
        if not spoken:
            return Feedback(NEED_OBJECT, f"no object in view matches {reference}")
        return Feedback(NEED_OBJECT, f"{len(spoken)} objects match {reference}", tuple(o.id for o in spoken))

    def _spoken_candidates(self, objects: list[SceneObject], command: CommandSlots) -> list[SceneObject]:
        """The objects speech allows: noun, colour and size, then the position word among them."""
        candidates = objects
        if command.object:
            candidates = [o for o in candidates if command.object in (o.name, *o.name.split())]
        for key in ("color", "size"):
            value = getattr(command, key)
            if value:
                candidates = [o for o in candidates if value in _words(o.attributes.get(key, ""))]
        if command.position and candidates:
            candidates = resolve_position(candidates, command.position, self.position_margin_px)
        return candidates


def _words(value: str) -> set[str]:
    """An attribute value may list several words ("red, yellow")."""
    return set(filter(None, re.split(r"[,/\s]+", value)))


def _describe(command: CommandSlots) -> str:
    words = [w for w in (command.size, command.color) if w]
    text = " ".join([*words, command.object or "thing"])
    if command.position:
        text += f" on the {command.position}" if command.position in ("left", "right") else f" in the {command.position}"
    return f"'{text}'"
