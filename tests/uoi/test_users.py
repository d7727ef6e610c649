import numpy as np
import pytest

from hri.uoi import FacingClassifier, SpeakingDetector, UserOfInterest

from .synth import face_model_points, head_pose, landmarks


@pytest.fixture(scope="module")
def facing():
    rng = np.random.default_rng(0)
    X, y = [], []
    for i in range(40):
        yaw = rng.uniform(-4, 4) if i % 2 == 0 else rng.choice([-1, 1]) * rng.uniform(35, 70)
        X.append([landmarks(head_pose(yaw, distance_m=0.8), face_model_points()).mesh for _ in range(2)])
        y.append(i % 2 == 0)
    return FacingClassifier(n_frames=2, classifier="nearest_neighbors").fit(np.array(X), np.array(y))


def _frame(t, left_yaw, left_open, right_yaw, right_open):
    """Two faces side by side; the mouths open on odd frames when `*_open`."""
    out = []
    for x, yaw, speaking in ((-0.25, left_yaw, left_open), (0.25, right_yaw, right_open)):
        mouth = 0.012 if speaking and t % 3 else 0.0
        out.append(landmarks(head_pose(yaw, distance_m=0.9, offset_m=(x, 0.0)), face_model_points(mouth)))
    return out


def test_only_the_face_that_faces_the_camera_and_speaks_is_the_user_of_interest(facing):
    uoi = UserOfInterest(facing=facing, speaking=SpeakingDetector(theta_s=0.1, n_frames=6))
    for t in range(8):
        states = uoi.update(_frame(t, 45.0, True, 0.0, True))
    assert [s.track_id for s in states] == [0, 1]
    left, right = states
    assert (left.facing, left.speaking, left.is_user_of_interest) == (False, True, False)
    assert (right.facing, right.speaking, right.is_user_of_interest) == (True, True, True)


def test_tracks_follow_faces_and_facing_waits_for_n_frames(facing):
    uoi = UserOfInterest(facing=facing, speaking=SpeakingDetector(theta_s=0.1, n_frames=6))
    first = uoi.update(_frame(0, 0.0, False, 0.0, False))
    assert [s.facing for s in first] == [None, None]  # fewer than n_frames frames so far
    # the faces arrive in the other order: the ids follow the faces, not the list positions
    swapped = uoi.update(_frame(1, 0.0, False, 0.0, False)[::-1])
    assert [s.track_id for s in swapped] == [1, 0]
    assert all(s.facing and not s.speaking for s in swapped)
    uoi.reset()
    assert [s.track_id for s in uoi.update(_frame(2, 0.0, False, 0.0, False))] == [0, 1]


def test_a_silent_face_the_mesh_reads_slightly_open_is_not_speaking_by_default(facing):
    from hri.uoi import LipMotionDetector, make_speaking_detector

    def frame(t):  # one face turned to the camera, its mouth read 2.5-3.5 mm open and still (~0.3-0.45 lip distance)
        return [landmarks(head_pose(0.0, distance_m=0.9), face_model_points(0.003 + 0.0005 * (-1) ** t))]

    shipped, paper = UserOfInterest(facing=facing), UserOfInterest(facing=facing, speaking=make_speaking_detector("paper"))
    assert isinstance(shipped.speaking, LipMotionDetector)
    for t in range(8):
        s, p = shipped.update(frame(t))[0], paper.update(frame(t))[0]
    assert s.facing and (s.speaking, s.is_user_of_interest) == (False, False)
    assert (p.speaking, p.is_user_of_interest) == (True, True)  # the paper's rule reads the static opening as speech


def test_compared_rules_share_the_tracks_and_facing_and_decide_as_their_own_trackers(facing):
    from hri.errors import InputError
    from hri.uoi import make_speaking_detector

    class Counting(FacingClassifier):  # the real model, its calls counted
        calls = 0

        def predict_proba(self, sequences):
            Counting.calls += 1
            return super().predict_proba(sequences)

    counted = Counting(n_frames=facing.n_frames, classifier=facing.classifier)
    counted.pipeline_ = facing.pipeline_
    both = UserOfInterest(facing=counted, compared={"paper": make_speaking_detector("paper"),
                                                    "short": SpeakingDetector(theta_s=0.1, n_frames=6)})
    alone = {"paper": UserOfInterest(facing=facing, speaking=make_speaking_detector("paper")),
             "short": UserOfInterest(facing=facing, speaking=SpeakingDetector(theta_s=0.1, n_frames=6)),
             "shipped": UserOfInterest(facing=facing)}
    for t in range(20):
        faces = _frame(t, 45.0 if t < 10 else 0.0, t % 2 == 0, 0.0, True)
        got = both.update(faces)
        for rule, tracker in alone.items():
            want = tracker.update(faces)
            for g, w in zip(got, want):
                g = g if rule == "shipped" else g.as_rule(rule)
                assert (g.track_id, g.facing, g.facing_score, g.speaking, g.speaking_score, g.lip_distance) == \
                       (w.track_id, w.facing, w.facing_score, w.speaking, w.speaking_score, w.lip_distance)
    assert Counting.calls == 2 * (20 - facing.n_frames + 1)  # two faces, scored from their n_frames-th frame, once each
    with pytest.raises(InputError, match="lip_motion"):
        got[0].as_rule("lip_motion")
