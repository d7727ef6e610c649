"""Gate key lookup: dotted keys, including summary keys that themselves contain dots."""

from evaluation.gates import Gate, check_gates, lookup


def test_lookup_nested_and_dotted_keys():
    summary = {"pointing": {"mediapipe": {"1.22": {"accuracy": 0.99}}}, "rotation": {"sift": {"x": 1.0}}}
    assert lookup(summary, "pointing.mediapipe.1.22.accuracy") == 0.99
    assert lookup(summary, "rotation.sift.x") == 1.0


def test_absent_key_is_skipped_and_present_key_is_checked():
    summary = {"pointing": {"mediapipe": {"1.22": {"accuracy": 0.9}}}}
    gates = [Gate("pointing.mediapipe.1.22.accuracy", ">=", 0.95), Gate("pointing.mediapipe.2.44.accuracy", ">=", 0.95)]
    failed, skipped = check_gates(gates, summary, quick=False)
    assert (failed.status, failed.actual) == ("failed", 0.9)
    assert skipped.status == "skipped"
