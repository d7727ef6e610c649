import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from hri.errors import InputError
from hri.uoi import LIP_LANDMARKS, SpeakingDetector, lip_distance, lip_opening, mesh_radius

from .synth import face_model_points, head_pose, landmarks


def _lips(open_m, yaw=0.0, distance=0.8, pitch=0.0, slip=0.0):
    T = head_pose(yaw, pitch, distance_m=distance)
    return float(lip_distance(landmarks(T, face_model_points(open_m, lip_slip_m=slip)).points_px))


def test_lip_distance_is_zero_closed_and_grows_with_opening():
    closed, small, wide = _lips(0.0), _lips(0.005), _lips(0.015)
    assert closed == pytest.approx(0.0, abs=1e-9)
    assert 0 < small < wide


def test_lip_distance_does_not_depend_on_distance_or_image_position():
    near, far = _lips(0.01, distance=0.4), _lips(0.01, distance=1.2)
    assert near == pytest.approx(far, rel=0.05)


def test_lip_distance_is_invariant_to_a_3d_rotation_of_the_landmarks():
    pts = landmarks(head_pose(0.0, distance_m=0.8), face_model_points(0.01)).points_px
    centre = pts.mean(axis=0)
    ref = float(lip_distance(pts))
    for angles in ((50, 0, 0), (0, 35, 0), (-40, 20, 15), (10, -30, -25)):
        turned = Rotation.from_euler("YXZ", angles, degrees=True).apply(pts - centre) + centre
        assert float(lip_distance(turned)) == pytest.approx(ref, rel=1e-9), angles


def test_lip_distance_barely_changes_when_the_projected_head_turns():
    # through the camera (perspective, MediaPipe-like depth): within 7 % from frontal to 60 deg yaw / 30 deg pitch
    ref = _lips(0.01)
    for yaw, pitch in ((45, 0), (-60, 0), (0, 30), (20, -30)):
        assert _lips(0.01, yaw=yaw, pitch=pitch) == pytest.approx(ref, rel=0.07), (yaw, pitch)
        assert _lips(0.0, yaw=yaw, pitch=pitch) == pytest.approx(0.0, abs=1e-9)


def test_a_sideways_slip_of_the_lips_is_not_an_opening():
    assert _lips(0.01, slip=0.005) == pytest.approx(_lips(0.01), rel=1e-3)  # (the slip moves the mesh radius a little)
    assert _lips(0.0, slip=0.005) == pytest.approx(0.0, abs=1e-9)


def test_lip_opening_matches_lip_distance_and_rejects_bad_input():
    pts = np.stack([landmarks(head_pose(yaw, distance_m=0.7), face_model_points(0.008)).points_px for yaw in (0, 30)])
    parts = lip_opening(pts[:, list(LIP_LANDMARKS)], mesh_radius(pts))
    assert np.allclose(parts, lip_distance(pts))
    assert np.isnan(lip_opening(np.full((len(LIP_LANDMARKS), 3), np.nan), np.nan))  # no face in the frame
    with pytest.raises(InputError, match="lip points"):
        lip_opening(np.zeros((5, 3)), 1.0)
    with pytest.raises(InputError, match="face landmarks"):
        lip_distance(np.zeros((100, 3)))


def test_a_turned_face_with_a_bilabial_closure_stays_speaking_with_the_default_threshold():
    det = SpeakingDetector()  # the shipped theta_s and n
    openings = 0.004 + 0.008 * np.abs(np.sin(np.arange(det.n_frames) * 0.9))  # metres: talking
    for closure in ([det.n_frames - 1], [det.n_frames - 2, det.n_frames - 1], [4, 5, 6]):  # "b"/"p"/"m"
        mouth = openings.copy()
        mouth[closure] = 0.0
        seq = [lip_distance(landmarks(head_pose(40.0, 10.0, distance_m=0.9), face_model_points(m)).points_px) for m in mouth]
        assert det.predict(np.array(seq)), closure
    silent = [lip_distance(landmarks(head_pose(40.0, 10.0, distance_m=0.9), face_model_points(0.0), noise_px=0.3, seed=k).points_px)
              for k in range(det.n_frames)]
    assert not det.predict(np.array(silent))


def test_bilabial_closure_does_not_flip_a_speaking_decision():
    det = SpeakingDetector(theta_s=0.05, n_frames=10)
    speaking = np.array([0.2, 0.3, 0.1, 0.25, 0.3, 0.2, 0.3, 0.25, 0.2, 0.3])
    for closure in ([9], [8, 9], [4, 5], [0, 1, 2]):  # "b"/"p": lips together for 1-3 frames
        seq = speaking.copy()
        seq[closure] = 0.0
        assert det.predict(seq), closure
    # ...but a mouth that stays closed is not speaking
    assert not det.predict(np.r_[speaking[:3], np.zeros(7)])


def test_one_open_frame_in_a_still_face_is_not_speaking():
    det = SpeakingDetector(theta_s=0.05, n_frames=10)
    still = np.full(10, 0.01)
    still[-1] = 0.3
    assert not det.predict(still)
    assert det.score(still) == pytest.approx(det.score(np.r_[np.zeros(9), 1.0]))


def test_vote_uses_eq9_weights_and_batches():
    det = SpeakingDetector(theta_s=0.5, n_frames=3)
    # votes (0, 1, 1): weights 0.328580 + 0.404530
    assert det.score(np.array([0.0, 1.0, 1.0])) == pytest.approx(0.733110, abs=1e-5)
    batch = np.array([[0.0, 1.0, 1.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    assert det.predict(batch).tolist() == [True, False, False]


def test_speaking_rejects_bad_input():
    with pytest.raises(InputError, match="theta_s"):
        SpeakingDetector(theta_s=0.0)
    with pytest.raises(InputError, match="lip distances"):
        SpeakingDetector().score(np.zeros((2, 3, 4)))


def test_lip_motion_ignores_a_constant_bias_and_bridges_closures():
    from hri.uoi import LipMotionDetector

    det = LipMotionDetector(theta_m=0.15, n_frames=10)
    biased_still = np.full(10, 0.2) + np.random.default_rng(0).normal(0, 0.01, 10)  # silent, reads "open"
    assert not det.predict(biased_still)
    assert SpeakingDetector(theta_s=0.05, n_frames=10).predict(biased_still)  # the paper's rule says speaking
    talking = np.array([0.3, 0.05, 0.4, 0.35, 0.0, 0.0, 0.3, 0.45, 0.1, 0.0])  # ends on a closure
    assert det.predict(talking)
    assert det.score(talking) == pytest.approx(0.45 / 0.15)  # the range over theta_m
    with pytest.raises(InputError, match="n_frames must be >= 2"):
        LipMotionDetector(n_frames=1)


# Lip distances face mesh read in the development population's Figure 23 scenes (uoi suite,
# per_group=full, seed 1): a silent face turned to the robot in light_backlit_window, whose mesh
# jitters open and shut, and a speaker 1.05 m away turned 49 deg from the camera in skin_I, whose
# mouth the mesh mostly reads closed (frames without the face left out, as a track would).
BACKLIT_SILENT = [0.28, 0.03, 0.23, 0.10, 0.38, 0.02, 0.21, 0.02, 0.22, 0.02, 0.28, 0.20, 0.02, 0.45, 0.03]
TURNED_SPEAKER = [0.05, 0.05, 0.08, 0.17, 0.21, 0.15, 0.03, 0.22, 0.14, 0.08, 0.05, 0.06, 1.01, 0.07, 1.54]


def test_the_shipped_lip_motion_reads_the_scenes_the_paper_rule_misreads():
    from hri.uoi import make_speaking_detector

    shipped, paper = make_speaking_detector(), make_speaking_detector("paper")
    assert not shipped.predict(np.array(BACKLIT_SILENT)) and paper.predict(np.array(BACKLIT_SILENT))
    assert shipped.predict(np.array(TURNED_SPEAKER)) and not paper.predict(np.array(TURNED_SPEAKER))
    assert shipped.score(np.array(TURNED_SPEAKER)) == pytest.approx(1.54 - 0.03)


# A speaker turned to the robot whose mouth face mesh reads open in every frame (development
# population, uoi suite per_group=full seed 4, iris_blue, scene a:0, the right person's frames 1-15):
# the syllables' range 0.97 falls short of theta_m, the median opening 2.1 does not.
OPEN_SPEAKER = [2.26, 1.96, 2.33, 1.50, 1.60, 2.18, 2.47, 2.06, 1.55, 2.41, 2.41, 2.22, 1.60, 1.66, 2.14]


def test_the_shipped_lip_motion_reads_a_mouth_open_throughout_as_speaking():
    from hri.uoi import LipMotionDetector, make_speaking_detector

    shipped = make_speaking_detector()
    lips = np.array(OPEN_SPEAKER)
    assert np.ptp(lips) < shipped.theta_m and shipped.predict(lips)
    assert shipped.score(lips) == pytest.approx(np.median(lips) / shipped.theta_open)
    assert not LipMotionDetector(theta_open=3.0).predict(lips)  # the range alone misses it
    # a silent face read slightly open (below the median threshold) stays silent
    assert not shipped.predict(np.array(BACKLIT_SILENT) + 0.4)
    with pytest.raises(InputError, match="theta_open must be > 0"):
        LipMotionDetector(theta_open=0.0)


def test_speaking_rules_by_name_and_the_shipped_one():
    from hri.uoi import SHIPPED_SPEAKING, SPEAKING_RULES, LipMotionDetector, make_speaking_detector

    assert SHIPPED_SPEAKING in SPEAKING_RULES and isinstance(make_speaking_detector(), LipMotionDetector)
    paper = make_speaking_detector("paper")
    assert isinstance(paper, SpeakingDetector) and paper.theta_s == SpeakingDetector().theta_s
    with pytest.raises(InputError, match="unknown speaking rule 'lips'; choose one of paper, lip_motion"):
        make_speaking_detector("lips")


def test_lip_motion_decides_from_two_frames_and_rejects_bad_input():
    from hri.uoi import LipMotionDetector

    det = LipMotionDetector()
    assert not det.predict(np.array([0.02])) and det.predict(np.array([0.02, 1.5]))  # one frame: no motion yet
    assert list(det.predict(np.array([[0.0, 0.5, 0.1], [0.0, 2.0, 0.1]]))) == [False, True]
    assert det.score(np.r_[3.0, np.zeros(det.n_frames)]) == 0.0  # the opening older than n frames is forgotten
    for bad in (np.zeros(0), np.zeros((2, 2, 2))):
        with pytest.raises(InputError, match="lip distances must have shape"):
            det.score(bad)
    with pytest.raises(InputError, match="theta_m must be > 0"):
        LipMotionDetector(theta_m=0.0)
