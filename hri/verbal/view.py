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

Chosen on the fusion suite's development scenes (`hri eval --suite fusion --population
populations/development.toml --seed N`, 96 unambiguous and 42 truly ambiguous scenes a seed), end
to end before -> after, seeds 3 / 4 / 5 / 6: 0.948 -> 0.979 / 0.958 -> 0.979 / 0.948 -> 0.958 /
0.969 -> 0.969 (367 -> 373 of 384; the misheard nouns answered with the feedback, "red bowl",
"red apple", "orange ball", "blue bowl", all right now), transcripts exact 0.855 -> 0.913 / 0.899
-> 0.913 / 0.920 -> 0.942 / 0.891 -> 0.928; the ambiguous scenes answered with the feedback
unchanged (42, 40, 42, 41 of 42: the misses are pointing read in the gaze layout), no right scene
wrong (seeds 3-6 run with "that" also taking the second hearing; it differs from the rule here only
on the "yellow cup" scenes heard again as "that yellow go", feedback either way). Seeds 1 / 2
(final rule): 0.979 -> 0.990 / 0.948 -> 0.969, ambiguous 42 / 42 of 42 unchanged. The decoders' n-best lists re-ranked by the view instead (the hypothesis among each decode's
2-20 best that refers to the view and is closest to the best ones), scored offline on seed 5's
138 utterances: it recovered no misheard noun (no "book" among the 20 best of the British "blue
bowl") and, as "that" refers to the view, turned "give me the apple" into "give me that go".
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
