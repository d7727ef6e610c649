"""The fusion suite's spoken commands: speech conditions drawn per case seed, the synthesis, and the
transcript cache keyed on the audio."""

import numpy as np
import pytest

from evaluation.speech_synth import synthesize
from evaluation.suite import SuiteOptions
from evaluation.suites.fusion import cases as fusion_cases
from evaluation.suites.fusion.speech import CachedRecognizer, speak
from hri.errors import InputError


def _e2e(seed: int, per_group: bool = False) -> dict[str, dict]:
    extra = {"population": "populations/development.toml", **({"per_group": "full"} if per_group else {})}
    options = SuiteOptions(seed=seed, extra=extra)
    return {c["case_id"]: c for c in fusion_cases.e2e_cases(options)}


def test_speech_conditions_follow_the_seed_within_the_fixed_ranges():
    assert fusion_cases.speech_condition(7) == fusion_cases.speech_condition(7)
    one, again, two = _e2e(1), _e2e(1), _e2e(2)
    assert one == again and one.keys() == two.keys()
    keys = ("speed_wpm", "pitch", "noise_db", "noise_seed")
    for c in one.values():
        assert fusion_cases.E2E_SPEED_WPM[0] <= c["speed_wpm"] <= fusion_cases.E2E_SPEED_WPM[1]
        assert fusion_cases.E2E_PITCH[0] <= c["pitch"] <= fusion_cases.E2E_PITCH[1]
        assert fusion_cases.E2E_SNR_DB[0] <= c["noise_db"] <= fusion_cases.E2E_SNR_DB[1]
    # every case of seed 2 is spoken otherwise than the same case of seed 1
    assert all(tuple(one[i][k] for k in keys) != tuple(two[i][k] for k in keys) for i in one)
    assert len({c["speed_wpm"] for c in one.values()}) > 10 and len({c["pitch"] for c in one.values()}) > 10
    # --set per_group=full: each group's copy of a case has a seed and so a condition of its own
    full = _e2e(1, per_group=True)
    copies = [c for i, c in full.items() if i.endswith("/" + next(iter(one)))]
    assert len(copies) > 1 and len({(c["speed_wpm"], c["pitch"], c["noise_db"]) for c in copies}) == len(copies)


def test_speak_is_deterministic_and_uses_the_condition(espeak):
    case = {"command": "bring me that", "voice": "en-us", **fusion_cases.speech_condition(3)}
    a, rate = speak(case)
    b, _ = speak(case)
    assert np.array_equal(a, b) and a.dtype == np.float32 and rate > 0
    assert not np.array_equal(a, speak({**case, "noise_seed": case["noise_seed"] + 1})[0])
    slower = speak({**case, "speed_wpm": case["speed_wpm"] - 30})[0]
    assert len(slower) > len(a)
    # pitch None is the voice's own, as 50 is; a higher pitch is other audio
    plain = synthesize("bring me that", voice="en", speed=160)[0]
    assert np.array_equal(plain, synthesize("bring me that", voice="en", speed=160, pitch=50)[0])
    assert not np.array_equal(plain, synthesize("bring me that", voice="en", speed=160, pitch=60)[0])
    with pytest.raises(InputError, match="pitch"):
        synthesize("bring me that", pitch=120)


def test_cached_recognizer_keys_on_the_audio(espeak, tmp_path, monkeypatch):
    from hri.verbal.speech import SpeechRecognizer

    recognizer = SpeechRecognizer()  # its language model from the repository's cache, before the switch
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    cached = CachedRecognizer(recognizer)
    case = {"command": "give me the book", "voice": "en", **fusion_cases.speech_condition(11)}
    audio = speak(case)
    direct = recognizer.transcribe(*audio)
    assert cached.transcribe(*audio) == direct == cached.transcribe(*audio)
    entries = lambda: sorted((tmp_path / "fusion-transcripts").glob("*.json"))  # noqa: E731
    assert len(entries()) == 1
    cached.transcribe(*speak({**case, "pitch": case["pitch"] + 5}))  # other audio: another entry
    assert len(entries()) == 2
    # a corrupted entry is recomputed, never read
    entries()[0].write_text("{}")
    assert cached.transcribe(*audio) == direct


def test_cached_recognizer_calls_a_recognizer_without_identity_every_time():
    class Plugin:  # a plugin recogniser has no cache_identity
        calls = 0

        def transcribe(self, samples, rate_hz):
            Plugin.calls += 1
            return "give me that"

    cached = CachedRecognizer(Plugin())
    x = np.zeros(100, np.float32)
    assert cached.transcribe(x, 16000) == cached.transcribe(x, 16000) == "give me that" and Plugin.calls == 2
