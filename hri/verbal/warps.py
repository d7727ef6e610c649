"""How a high-pitched voice is decoded: at several frequency warps (`HIGH_PITCH_WARPS`), the
transcript being the hypotheses' consensus (`consensus`). `hri.verbal.speech.SpeechRecognizer`
uses both; call `consensus` on (text, score) pairs to combine any set of hypotheses.

No single warp suits every high voice, nor every vowel of one voice: espeak-ng's female variants
scale their formants by different affine maps (f3: F1 x1.2 - 50 Hz, F2 x1.35 - 250 Hz; f4: F2 x1.3
- 200 Hz; f1, f2, f5 near-uniformly x1.0-1.2), so a uniform warp strong enough for the front vowels
lowers a back rounded vowel's F2 too far (en-us+f3's "book" heard as bowl, ball or block when
resampled at 0.85), while the filterbank warp, which keeps the pitch, heard "red book" as "middle".
The warps err on different words, so the hypothesis that agrees most with the others is right more
often than any one warp's. A hypothesis naming no object is chosen only when none names one: the
robot's commands refer to an object (or to none at all), and the high voice's "red book" heard as
"middle" by three of the five warps was otherwise the majority. Given the nouns of the objects in
view (`hri.Pipeline` passes them as ``context_words``), a hypothesis that refers to the view (names
one of those, or says "that", "it", and names no object out of view) comes first: a speaker asks for
what the robot can see, and the warps that hear "book" as "bowl" or "apple" name an object too
(figures above `HIGH_PITCH_WARPS`). The cost: a high voice takes five decodes
instead of one (the fusion suite's en-us+f3 commands, median 0.5 -> 2.4 s each on two shared
cores); a voice at or below `hri.verbal.speech.HIGH_PITCH_HZ` is decoded once, as before.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence

from hri.verbal.vocabulary import Vocabulary

# (kind, factor): "resample" decodes the audio read at factor x its sample rate (pitch and formants
# lowered, the timing slowed); "filterbank" keeps the audio and warps pocketsphinx's mel filterbank
# piecewise-linearly by the factor (`warp_type`). Chosen on development utterances (the fusion
# suite's 17 command texts twice and 30 training-family commands of generator seed 100, voices
# en-us, en, en-us+f3, en-us+f1, each at a rate 140-180 wpm, espeak-ng pitch 40-60 and white noise
# SNR 20-40 dB drawn by numpy seeds 100/101; 128 of them above HIGH_PITCH_HZ), exact transcripts of
# the 256 (f1 / f3 of 64 each): resampling 0.85 alone (the recogniser until 2026-12-18) 174 (39 /
# 44). Consensus without the object preference: of resampling 1.0, 0.9, 0.85, 0.8 175 (42 / 42); of
# those and filterbank 0.9, 0.85, 0.8, 0.75 176 (41 / 44); of the resampling four and filterbank 0.8
# 178 (43 / 44), with it 180 (44 / 45; the fusion commands 109 -> 116 of 136, the generated ones 65
# -> 64 of 120), shipped. Best single warps: resampling 0.85 174, filterbank 0.75 169; a warp from
# the pitch, (165 Hz / pitch)^k with k 0.5-1.25, no better than 0.85; the warp of the decoder's best
# per-frame score instead of the consensus 166-173. Pronunciation variants of UH as OW and AO (book
# as B OW K) instead: 173. Confirmed on voices and commands not used to choose: en-us+f2, +f4, +f5,
# en+f2, en-us+belinda (the fusion texts once and 20 training-family commands of generator seed 200,
# conditions by numpy seeds 200/201; 182 above HIGH_PITCH_HZ): exact 100 -> 125 (f2 25 -> 29, f4 20
# -> 23, f5 28 -> 31, en+f2 20 -> 25, belinda 7 -> 17 of 37), slot accuracy up for each; en-us+m3,
# en-gb-x-rp and en-029 are below HIGH_PITCH_HZ, unchanged. The fusion suite's en-us+f3 commands
# (development population, seeds 1 and 2, each at its case's rate, pitch and SNR): exact 27 -> 35 of
# 46, all slots 32 -> 37; "book" heard in 3 -> 7 of its 16 book commands (else apple 6, bowl 3).
# The verbal suite's en-us+f3 utterances (its test-set commands, 140/180 wpm, clean/20/10 dB), seed
# 1 / seed 2 of 120 each: exact 28 -> 32 / 48 -> 48, all slots 50 -> 54 / 59 -> 57, slot accuracy
# 0.790 -> 0.819 / 0.836 -> 0.846, WER 27.4 -> 23.1 % / 23.4 -> 22.1 %.
# The objects in view first (twelfth session), chosen on the fusion suite's en-us+f3 commands of the
# development population, seeds 1 and 2 (46 high-voice utterances, the table's nouns "book" and "box"
# in view): exact 35 -> 39 (a book heard as apple 2, bowl 2, now heard), none right before and wrong
# after. Preferring only texts that name an object in view, without "that" / "it", gave the same 39
# but, on held-out high voices (en-us+f2, +f4, +f5, en+f2, en-us+belinda saying the fusion texts,
# conditions from numpy seed 200; 84 utterances), turned en+f2's "give me that" into "your green
# box" (exact 58 -> 58 either way). Fusion suite, development population, seeds 1 / 2 (`hri eval
# --suite fusion --population populations/development.toml --seed N`): transcripts exact 0.899 ->
# 0.913 / 0.870 -> 0.913, end to end 0.958 -> 0.958 / 0.958 -> 0.979, nothing worse.
# A noun that is not in view still wins when no warp hears one that is or says "that".
HIGH_PITCH_WARPS: tuple[tuple[str, float], ...] = (
    ("resample", 1.0), ("resample", 0.9), ("resample", 0.85), ("resample", 0.8), ("filterbank", 0.8))


def word_edit_distance(a: str, b: str) -> int:
    """Levenshtein distance between the word sequences of ``a`` and ``b`` (substitutions,
    insertions and deletions of whole words each cost 1)."""
    x, y = a.split(), b.split()
    row = list(range(len(y) + 1))
    for i, wx in enumerate(x, 1):
        diag, row[0] = row[0], i
        for j, wy in enumerate(y, 1):
            diag, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, diag + (wx != wy))
    return row[-1]


def consensus(hypotheses: Sequence[tuple[str, float]], *preferences: Callable[[str], bool]) -> str:
    """The text among ``hypotheses`` ((text, score) pairs, e.g. one per warp) with the least total
    word edit distance to all of them (a minimum-Bayes-risk choice under equal weights); among
    equals the highest score (the decoder's per-frame log score), then the earliest.
    ``preferences``: tests of a text in order of preference (`naming`: e.g. refers to the objects
    in view, then names any object): the texts passing the first test that any text passes are the
    only ones chosen from (every text still counts in the distances). "" for no hypotheses."""
    if not hypotheses:
        return ""
    texts = [t for t, _ in hypotheses]
    choose = range(len(texts))
    for test in preferences:
        passing = [i for i, t in enumerate(texts) if test(t)]
        if passing:
            choose = passing
            break
    risk = [sum(word_edit_distance(t, o) for o in texts) for t in texts]
    return texts[min(choose, key=lambda i: (risk[i], -hypotheses[i][1], i))]


def naming(words: Iterable[str], excluding: Iterable[str] = ()) -> Callable[[str], bool]:
    """A test of a text for `consensus`: it contains a word of ``words`` and none of ``excluding``."""
    wanted, unwanted = frozenset(words), frozenset(excluding)
    return lambda text: bool(wanted.intersection(text.split())) and not unwanted.intersection(text.split())


def object_nouns(vocabulary: Vocabulary | None = None) -> frozenset[str]:
    """The nouns by which a command names an object in ``vocabulary`` (default: the shipped one):
    the object slot's labels and synonyms."""
    v = vocabulary or Vocabulary.load()
    return frozenset(v.labels["object"]) | frozenset(v.synonyms["object"])


def object_words(vocabulary: Vocabulary | None = None) -> frozenset[str]:
    """The words by which a command refers to an object in ``vocabulary`` (default: the shipped
    one): `object_nouns` and the object fillers ("that", "it", "thing")."""
    v = vocabulary or Vocabulary.load()
    return object_nouns(v) | frozenset(v.object_fillers)
