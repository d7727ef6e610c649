"""Suite `pointing`: pointing gesture recognition (paper Section 4.4, Table 5) and the object of
interest (Algorithm 3), on a rendered mannequin scored against its ground truth.

Camera: a webcam-like free camera (the paper used a webcam for this module), 1280x720, vertical
field of view 43.3 deg (a Logitech C920's 78 deg diagonal), 1.45 m above the floor, RGB noise
sigma 2; no depth is used. For every Table-5 frame it turns to the person (`aim_at_person`: centred
on their mid-height, tilted up just enough to keep the top of the head in view), so every height
of either population keeps the head and the pointing forearm in the image (at 1.22 m the image is
~0.97 m high: a tall person's hanging wrists fall below it, and a tall person's outstretched wrist
can leave its sides). The object-of-interest camera keeps its fixed aim. The room's back wall is
moved to 6.6 m so a person fits at 4.88 m.

Table 5 part: one mannequin stands 1.22, 2.44, 3.66 or 4.88 m from the camera (random bearing
+-4 deg, body yaw +-20 deg) and performs one of the arm presets of `sim.human` with either hand
(extended/bent x outward/across, straight toward the camera, with up to 12 deg random direction
jitter) or does not point. Every frame gives two samples, one per hand, labelled by the paper's
definitions: the pointing hand predicted pointing = TP, missed = FN; the other hand predicted
pointing = FP, else TN. A frame where MediaPipe finds nobody predicts "not pointing" for both
hands (it counts; the detection rate is reported separately). Scored twice: through real
MediaPipe pose on the render, and from the projected ground-truth joints with N(0, 3 px) noise;
each with the shipped gesture rule (`hri.pointing.SHIPPED_RULE`, the headline and the gates) and
the paper's (theta_t 15 deg, rho_t 0.8) beside it. Each row keeps the keypoints the rules saw.
A MediaPipe joint outside the image is not observed (`PoseLandmarks.body` gives it visibility 0,
which the classifier treats as missing). Two consistency rules, both with defaults chosen on seeds
3-5 (not on the reported seeds): `PoseLandmarker.mirror_check` (an elbow or wrist less visible
than 0.6: MediaPipe also runs on the mirrored image, the more confident result is kept) and the
classifier's duplicated forearm (a raised forearm lying on the other raised forearm does not point).

Object of interest part: two books and a box stand on a table 1.6 m from the camera, 0.45 m
apart; the person stands behind it at 3.0 m and points (either hand, extended or bent) at one
object's face centre (`Person.point_at`). The objects are given: their ground-truth face
quadrilaterals in the image. Correct = the predicted object is the pointed one (a gesture missed
or no object found counts as wrong). Four rules: the main one (`ooi_accuracy`) is
`nearest_object` on the line from the elbow through the index fingertip
(`PointingClassifier(line_end="index")`): the object whose centre is at the smallest angle from
the ray; the paper's (`ooi_accuracy_paper`) is Algorithm 3 on the elbow -> wrist line (Eq. 12)
of the paper's gesture rule (the others use the shipped gesture rule);
also Algorithm 3 on the elbow -> index line (`ooi_accuracy_index`) and `nearest_object` on the
elbow -> wrist line (`ooi_accuracy_angle_wrist`). The main rule was chosen on validation cases
(seeds 1-6 of these OOI cases), not on the reported ones.

Population: every Table-5 and OOI frame shows one group's person under its lighting (the run's
population, default the test population; cases spread over the groups by distance / pointed
object, `--set per_group=full` for every group the whole grid); `by_group.<g>.<metric>`,
`worst_group.<metric>` and `worst_group_name.<metric>` for the Table-5 accuracy per distance
(`mediapipe.<d>.accuracy`) and `ooi_accuracy` (`evaluation.group_figures`). The timing frames use
the default mannequin.

Summary keys: `rule` (the shipped gesture rule's name), `mediapipe.<d>.accuracy|precision|recall`
and `keypoints.<d>...` (the shipped rule) with the distance as one key (summary["mediapipe"]["1.22"];
the gate key "pointing.mediapipe.1.22.accuracy" finds it), the paper's rule under
`paper.mediapipe.<d>...` / `paper.keypoints.<d>...` (per group `paper.mediapipe.<d>.accuracy`),
the same numbers grouped per distance under `table5["1.22"]` for the report, `ooi_accuracy`
(MediaPipe, main rule), `ooi_accuracy_paper` (MediaPipe, the paper's gesture rule and Algorithm 3),
timings.
"""

from __future__ import annotations

from evaluation.context import PackageSuite
from evaluation.suites.pointing import cases as _cases
from evaluation.suites.pointing import report, run, summary
from evaluation.suites.pointing.cases import DISTANCES, HANDS, POINTING_PRESETS, dkey
from evaluation.suites.pointing.run import JITTER_DEG, KEYPOINT_NOISE_PX, find_body
from evaluation.suites.pointing.scene import CAMERA, OOI_OBJECTS, build_world, deep_room, pointing_scene

__all__ = ["CAMERA", "DISTANCES", "HANDS", "JITTER_DEG", "KEYPOINT_NOISE_PX", "OOI_OBJECTS", "POINTING_PRESETS", "SUITE",
           "build_world", "deep_room", "dkey", "find_body", "pointing_scene"]


SUITE = PackageSuite("pointing", _cases.cases, run.run_case, summary.summarize, report.report)
