"""The fusion suite's spoken commands: `speak` synthesises a case's command as its speech condition
says (`evaluation.suites.fusion.cases.speech_condition`), and `CachedRecognizer` wraps the chosen
recogniser so that a transcript is computed once per audio and recogniser (`hri.verbal.cache`)."""

from __future__ import annotations

import hashlib

import numpy as np

from hri.interfaces import call_recognizer


def speak(case: dict) -> tuple[np.ndarray, int]:
    """(samples float32 (N,), rate Hz) of ``case``'s command in its voice, rate, pitch and noise."""
    from evaluation.speech_synth import synthesize

    return synthesize(case["command"], voice=case["voice"], speed=case["speed_wpm"], noise_db=case["noise_db"],
                      seed=case["noise_seed"], pitch=case["pitch"])


class CachedRecognizer:
    """A `hri.interfaces.SpeechRecognizer` answering from the on-disk cache: the key is the sha256 of
    the audio itself (samples as float32 and the rate), the words in view and the wrapped
    recogniser's ``cache_identity``, so anything that changes the audio (text, voice, rate, pitch,
    noise, espeak-ng's version), the scene's objects or the recogniser is a new entry and a stale
    transcript is never read. A recogniser without a string ``cache_identity`` (e.g. a plugin's) is
    called every time. Use `CachedRecognizer(recognizer)` where the recogniser would go
    (`hri.Pipeline(speech=...)`)."""

    def __init__(self, recognizer):
        self.recognizer = recognizer
        identity = getattr(recognizer, "cache_identity", None)
        self.identity = identity if isinstance(identity, str) else None

    def transcribe(self, samples: np.ndarray, rate_hz: int, context_words: frozenset[str] = frozenset()) -> str:
        """The wrapped recogniser's text of ``samples`` (N,) float at ``rate_hz`` given ``context_words``
        (`hri.interfaces.SpeechRecognizer`), cached under both."""
        from hri.verbal import cache

        if self.identity is None:
            return call_recognizer(self.recognizer, samples, rate_hz, context_words)
        x = np.ascontiguousarray(samples, dtype=np.float32)
        audio = hashlib.sha256(x.tobytes() + f"|{int(rate_hz)}".encode()).hexdigest()
        return cache.cached("fusion-transcripts", {"recognizer": self.identity, "audio": audio,
                                                   "context_words": sorted(context_words)},
                            lambda: call_recognizer(self.recognizer, x, int(rate_hz), context_words))

