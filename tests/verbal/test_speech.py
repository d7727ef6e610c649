"""Speech: espeak-ng -> pocketsphinx -> parser round trip."""

import wave

import numpy as np
import pytest

from evaluation.speech_synth import synthesize
from hri.errors import InputError
from hri.verbal.speech import arpa_trigram, load_audio, lot_vowel_variants, trap_vowel_variants


@pytest.fixture(scope="module")
def recognizer():
    from hri.verbal.speech import SpeechRecognizer

    return SpeechRecognizer()


def test_synthesize_is_deterministic_and_noise_follows_snr(espeak):
    clean, rate = synthesize("bring me the red cup", voice="en-us", speed=160)
    again, _ = synthesize("bring me the red cup", voice="en-us", speed=160)
    noisy, _ = synthesize("bring me the red cup", voice="en-us", speed=160, noise_db=10, seed=1)
    assert rate == 22050 and clean.dtype == np.float32 and clean.ndim == 1 and len(clean) > rate // 2
    np.testing.assert_array_equal(clean, again)
    voiced = np.abs(clean) > 1e-3
    snr = 10 * np.log10(np.mean(clean[voiced] ** 2) / np.mean((noisy - clean)[voiced] ** 2))
    assert 9.0 < snr < 11.0


def test_audio_round_trip_through_espeak_and_pocketsphinx(espeak, recognizer, tmp_path):
    from hri.verbal.parser import CommandParser

    samples, rate = synthesize("grab the large green box on your right", voice="en-us", speed=160)
    path = tmp_path / "cmd.wav"
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1), w.setsampwidth(2), w.setframerate(rate)
        w.writeframes((samples * 32767).astype(np.int16).tobytes())
    text = recognizer.transcribe(*load_audio(path))
    assert text == recognizer.transcribe(samples, rate)
    cmd = CommandParser.load().parse(text)
    assert (cmd.action, cmd.object, cmd.color, cmd.size, cmd.position) == ("grab", "box", "green", "large", "right"), text


def test_load_audio_rejects_bad_input(tmp_path):
    bad = tmp_path / "bad.wav"
    bad.write_bytes(b"not a wav")
    with pytest.raises(InputError, match="bad.wav"):
        load_audio(bad)
    with pytest.raises(InputError):
        load_audio(np.zeros(10))
    x, r = load_audio((np.zeros((100, 2), np.int16), 8000))
    assert x.shape == (100,) and r == 8000


def test_arpa_model_counts_and_probabilities():
    arpa = arpa_trigram([["go", "left"], ["go", "right"], ["go", "left"]])
    lines = arpa.splitlines()
    assert "ngram 1=5" in lines  # <s> go left right </s>
    uni = {ln.split()[1]: float(ln.split()[0]) for ln in lines[lines.index("\\1-grams:") + 1: lines.index("\\2-grams:") - 1]}
    assert uni["go"] == pytest.approx(np.log10(3 / 9), abs=1e-3)
    big = {" ".join(ln.split()[1:3]): float(ln.split()[0]) for ln in lines[lines.index("\\2-grams:") + 1: lines.index("\\3-grams:") - 1]}
    assert big["go left"] == pytest.approx(np.log10((2 - 0.5) / 3), abs=1e-3)


def test_parse_audio_cli_prints_slots_and_transcript(espeak, tmp_path):
    import json

    from typer.testing import CliRunner

    from evaluation.cli import app

    samples, rate = synthesize("give me the plate", voice="en-us", speed=160)
    path = tmp_path / "give.wav"
    with wave.open(str(path), "wb") as w:
        w.setnchannels(1), w.setsampwidth(2), w.setframerate(rate)
        w.writeframes((samples * 32767).astype(np.int16).tobytes())
    result = CliRunner().invoke(app, ["parse", "--audio", str(path), "--json"])
    assert result.exit_code == 0, result.output
    row = json.loads(result.stdout)
    assert (row["action"], row["object"]) == ("give", "plate"), row["transcript"]


def test_lot_vowel_gets_the_british_rounded_variant():
    assert lot_vowel_variants("box", ["B AA K S"]) == ["B AA K S", "B AO K S"]
    assert lot_vowel_variants("bottle", ["B AA T AH L"]) == ["B AA T AH L", "B AO T AH L"]
    # already there, no AA, or spelled with an "a": unchanged
    assert lot_vowel_variants("on", ["AA N", "AO N"]) == ["AA N", "AO N"]
    assert lot_vowel_variants("phone", ["F OW N"]) == ["F OW N"]
    assert lot_vowel_variants("father", ["F AA DH ER"]) == ["F AA DH ER"]


def test_a_transcript_does_not_depend_on_what_was_decoded_before(espeak):
    """pocketsphinx's feature state carried over between utterances; on these noisy commands the
    last one decoded after the others differed from its transcript by a fresh decoder."""
    from hri.verbal.speech import SpeechRecognizer

    texts = ["bring me the large gray apple lying at the front of the table for me please",
             "please follow your jar", "take the thing in the centre back to the bin",
             "hey bring a shirt out of the shelf in the drawer so i can look at it",
             "alright look for the plate", "take a plate from the sink please robot"]
    audio = [synthesize(t, voice="en", speed=140, noise_db=10, seed=i) for i, t in enumerate(texts)]
    fresh = [SpeechRecognizer().transcribe(*a) for a in audio]
    busy = SpeechRecognizer()
    assert [busy.transcribe(*a) for a in audio[::-1]][::-1] == fresh


def test_trap_vowel_gets_the_open_variant_unless_another_word_says_it():
    pron = {"that": ["DH AE T", "DH AH T"], "black": ["B L AE K"], "block": ["B L AA K"], "red": ["R EH D"],
            "hand": ["HH AE N D", "HH AA N D"]}
    out = trap_vowel_variants(pron)
    assert out["that"] == ["DH AE T", "DH AH T", "DH AA T"]
    assert out["black"] == ["B L AE K"]  # B L AA K is block
    # no "a" in the spelling, no AE, or the variant already there: unchanged
    assert out["block"] == ["B L AA K"] and out["red"] == ["R EH D"] and out["hand"] == ["HH AE N D", "HH AA N D"]


def test_the_british_voice_says_that_and_is_heard_so(espeak, recognizer):
    """espeak-ng's British voice opens the vowel of "that"; without the AA variant this command
    decoded as "give me a box", which in the fusion suite filtered the gazed objects to a box."""
    assert "that(3) DH AA T" in recognizer._language["dict"].splitlines()
    assert recognizer.transcribe(*synthesize("give me that", voice="en", speed=160)) == "give me that"


def test_median_pitch_of_a_pulse_train_and_of_silence():
    from hri.verbal.pitch import median_pitch_hz

    rate = 16000
    t = np.arange(rate) / rate
    buzz = np.sign(np.sin(2 * np.pi * 220.0 * t)) * (0.5 + 0.5 * np.sin(2 * np.pi * 3 * t) ** 2)
    assert median_pitch_hz(buzz, rate) == pytest.approx(220.0, rel=0.02)
    assert median_pitch_hz(np.zeros(rate), rate) is None
    assert median_pitch_hz(np.random.default_rng(0).normal(0, 0.1, rate), rate) is None  # noise is not voiced
    assert median_pitch_hz(buzz[:100], rate) is None  # shorter than a frame


def test_a_high_voice_is_decoded_lowered_in_frequency(espeak, recognizer):
    """espeak-ng's female voice: as is, the en-us model heard "bring me the middle"."""
    from hri.verbal.pitch import median_pitch_hz
    from hri.verbal.speech import HIGH_PITCH_HZ

    high, rate = synthesize("bring me the red book", voice="en-us+f3", speed=160)
    low, _ = synthesize("bring me the red book", voice="en-us", speed=160)
    assert median_pitch_hz(high, rate) > HIGH_PITCH_HZ > median_pitch_hz(low, rate)
    assert recognizer.transcribe(high, rate) == "bring me the red book"
    assert recognizer.transcribe(low, rate) == "bring me the red book"


def test_the_high_voice_says_book_and_is_heard_so(espeak, recognizer):
    """espeak-ng's en-us+f3 at its own rate and pitch: "bring me the blue book" decoded as "bring me
    the blue block" when resampled at 0.85 alone (the book defect); the warps' consensus hears it."""
    samples, rate = synthesize("bring me the blue book", voice="en-us+f3", speed=160)
    assert recognizer.transcribe(samples, rate) == "bring me the blue book"


def test_word_edit_distance_counts_whole_words():
    from hri.verbal.warps import word_edit_distance

    assert word_edit_distance("bring me the red book", "bring me the red book") == 0
    assert word_edit_distance("bring me the red book", "bring me the middle") == 2
    assert word_edit_distance("give me that", "") == 3
    assert word_edit_distance("", "") == 0


def test_consensus_takes_the_majority_and_prefers_a_named_object():
    from hri.verbal.warps import consensus, naming, object_nouns, object_words

    hyps = [("bring me the blue block", -1.0), ("bring me the blue book", -2.0), ("bring me the blue book", -3.0),
            ("bring me the blue bowl", -0.5)]
    assert consensus(hyps) == "bring me the blue book"
    # a tie in distance goes to the better score
    assert consensus([("give me that box", -2.0), ("give me that knife", -1.0)]) == "give me that knife"
    # the majority names no object: the best of those that do
    middle = [("bring me the middle", -1.0), ("bring me the red book", -2.0), ("bring me the middle", -1.0),
              ("bring me the red book", -2.5), ("bring me the middle", -1.5)]
    assert consensus(middle) == "bring me the middle"
    assert consensus(middle, naming(object_words())) == "bring me the red book"
    # none names one: the plain consensus
    assert consensus([("follow me", -1.0), ("follow me", -1.0), ("hollow me", -0.1)], naming(object_words())) == "follow me"
    assert consensus([]) == ""
    assert {"book", "box", "that", "it"} <= object_words() and "middle" not in object_words()
    assert "that" not in object_nouns() and {"book", "box"} <= object_nouns()
    # tests in order of preference: a text that refers to the objects in view first, then any object
    view = naming({"book", "box", "that"}, object_nouns() - {"book", "box"})
    bowl = [("give me the book", -2.0), ("give me the bowl", -1.0), ("give me the bowl", -1.0), ("give me the apple", -1.0)]
    assert consensus(bowl, naming(object_words())) == "give me the bowl"
    assert consensus(bowl, view, naming(object_words())) == "give me the book"
    # "that" refers to the view too, and a text naming an object out of view does not
    that = [("give me that", -1.0), ("give me that", -1.0), ("your green box", -1.0), ("give me that apple", -0.5)]
    assert consensus(that, view) == "give me that"
    assert consensus(middle, naming({"cup"}), naming(object_words())) == "bring me the red book"


def test_the_objects_in_view_settle_what_a_high_voice_said(espeak, recognizer):
    """The fusion suite's development case e2e/13 (seed 2, en-us+f3 at its rate, pitch and SNR): three
    of the five warps hear "book" as "bowl"; with the table's nouns in view (as `hri.Pipeline` passes
    them, through `call_recognizer`) the warp that heard "book" is chosen."""
    from hri.interfaces import call_recognizer

    audio = synthesize("give me the book", voice="en-us+f3", speed=145, pitch=48, noise_db=28.05, seed=645666735)
    assert recognizer.transcribe(*audio) == "give me the bowl"
    assert call_recognizer(recognizer, *audio, context_words={"book", "box"}) == "give me the book"
    assert call_recognizer(recognizer, *audio, context_words={"cup"}) == "give me the bowl"
