"""A misheard object noun's second hearing: when the transcript names an object that is not in view,
`hri.verbal.speech.SpeechRecognizer` decodes the audio again with the language model of the
commands that name no object out of view (`in_view_sentences`), and takes that text when it names
an object in view; else the first hearing stands (a second hearing with only "that" or "them"
where the first named a noun, as "bring me that yellow go" for "yellow cup", is no better).

The robot's speaker asks for what the robot can see (the premise of the high voice's view
preference, `hri.verbal.warps`), and the command model's nouns share their contexts: "bring me the
red book" was heard as "red bowl" or "red apple" and "give me that book" as "give me the apple",
and for espeak-ng's British voice "en" the decoder's 20 best hypotheses of "bring me the blue
book" named bowl and ball but never book (so re-ranking the n-best list could not recover it),
while the second hearing, with no out-of-view noun to choose, heard "blue book". A command for no
object, or for "that", names no object out of view and is never decoded again; nor is one the
caller gives no words of the view for (the verbal suite's: its figures are unchanged).
"""

from __future__ import annotations

from collections.abc import Iterable

from hri.errors import InputError


def in_view_sentences(sentences: Iterable[list[str]], out_of_view: Iterable[str]) -> list[list[str]]:
    """The token lists of ``sentences`` that contain no word of ``out_of_view`` (the nouns of the
    objects not in view); InputError when none is left."""
    unwanted = frozenset(out_of_view)
    kept = [list(s) for s in sentences if not unwanted.intersection(s)]
    if not kept:
        raise InputError("in_view_sentences: every sentence names an object out of view")
    return kept
