"""Speaking state from the lips: the paper's rule (`SpeakingDetector`, Algorithm 2, lines 14-33, and
Eq. 9) and the lip-motion rule the framework ships (`LipMotionDetector`, `SHIPPED_SPEAKING`).

Use `make_speaking_detector()` for the shipped rule, `make_speaking_detector("paper")` for the paper's.
"""

from __future__ import annotations

import numpy as np

from hri.errors import InputError
from hri.uoi.weights import recency_weights


# `LipMotionDetector`'s median opening that means speaking on its own (units of `lip_distance`).
# Every silent window on development data stays far below it and the speakers it rescues far above:
# over every decided window of the uoi suite's Figure 23 scenes (per_group=full, development
# population seeds 3 and 4, 378 scenes; and 72 scenes of eight groups combining the development
# population's own dark skins, side / backlit / dim lights and glasses, seed 1) and every window of
# the stored speaking dataset (140 sequences, both halves), silent medians reached at most 0.45
# (a backlit window face), while the speakers whose range fell short of theta_m but read open had
# medians 1.57-2.14 (dev seed 4 iris_blue: a facing speaker read 1.5-2.5 open throughout, range
# 0.95-0.97, which failed two Figure 23 scenes). Any value from 0.5 to 1.25 scored the same there
# (scenes 0.9983 of 2379 decided frames, 450 / 450 scenes; dataset calibration half 97.5 %, was
# 95.9 %; test half 95.0 %, unchanged); 1.0, inside that gap, was chosen.
# On a re-render of the speaking dataset (seed 102, not shipped) one silent face turned away read
# 0.6-2.0 open (median 1.40); the range alone calls it speaking too, and the accuracy is the same.
THETA_OPEN = 1.0


class SpeakingDetector:
    """Speaking when the recency-weighted vote of per-frame lip decisions reaches `threshold`.

    theta_s: per-frame threshold on `lip_distance` (summed inner-lip gaps along the head's vertical
        axis, in units of the face's RMS radius); a frame votes 1 (speaking) when its distance is
        >= theta_s. The paper used ~0.009 on its own scaling; the default 0.15 is the first best value
        (n = 15) on the calibration half of the stored speaking dataset, rendered over the development
        population (`hri uoi-data`: 140 sequences over populations/development.toml; 97.6 %, 96.1 %
        at 0.2, 96.0 % at 0.1; `calibrate` in `evaluation.suites.uoi.data`).
    n_frames: length n of the decision vector (15 frames = 0.5 s at 30 fps).
    alpha, base: Eq. 9. threshold: 0.5 in the paper.
    A lip closure (b, p, m) in a few frames lowers the vote only by those frames' weights, so it does
    not flip a speaking decision.
    """

    def __init__(self, theta_s: float = 0.15, n_frames: int = 15, alpha: float = 0.1, base: float = 2.0, threshold: float = 0.5):
        if theta_s <= 0:
            raise InputError(f"theta_s must be > 0, got {theta_s}")
        if n_frames < 1:
            raise InputError(f"n_frames must be >= 1, got {n_frames}")
        self.theta_s = theta_s
        self.n_frames = n_frames
        self.alpha = alpha
        self.base = base
        self.threshold = threshold

    def score(self, lip_distances: np.ndarray) -> np.ndarray:
        """Weighted vote in [0, 1] from the last n per-frame lip distances.

        lip_distances: (m,) or (N, m), oldest to newest; with m < n_frames only the m frames seen
        so far vote (weights of length m). Returns () or (N,).
        """
        d = np.asarray(lip_distances, dtype=np.float64)
        if d.ndim not in (1, 2) or d.shape[-1] == 0:
            raise InputError(f"lip distances must have shape (m,) or (N, m) with m >= 1, got {d.shape}")
        d = d[..., -self.n_frames :]
        votes = (d >= self.theta_s).astype(np.float64)
        return votes @ recency_weights(d.shape[-1], self.alpha, self.base)

    def predict(self, lip_distances: np.ndarray) -> np.ndarray:
        """Speaking (True) or not for (m,) or (N, m) lip distances, oldest to newest."""
        return self.score(lip_distances) >= self.threshold


class LipMotionDetector:
    """Speaking when the lips MOVE, or stay OPEN: over the last n frames of `lip_distance`, the range
    (max - min) reaches theta_m, or the median opening reaches theta_open.

    Not the paper's rule; the rule the framework ships (`SHIPPED_SPEAKING`): the range ignores a
    constant bias in the mouth opening (a face-landmark model that reads a silent mouth as slightly
    open, or jittering open and shut in a backlit face) and still bridges lip closures; the median
    catches a speaker whose mouth face mesh reads open in every frame, so that the range of its
    syllables falls just short of theta_m (a face far above any silent face's opening).
    theta_m: range threshold (units of `lip_distance`); the default 1.0 is the first best value
    (n = 15) on the same development calibration half as `SpeakingDetector`'s theta_s (95.9 %;
    95.7 % at 1.1). theta_open: median threshold, same units; see `THETA_OPEN` for the data.
    score: max(range / theta_m, median / theta_open), so speaking is score >= 1 (`threshold`).
    Same interface as `SpeakingDetector`.
    """

    def __init__(self, theta_m: float = 1.0, n_frames: int = 15, theta_open: float = THETA_OPEN):
        for name, value in (("theta_m", theta_m), ("theta_open", theta_open)):
            if value <= 0:
                raise InputError(f"{name} must be > 0, got {value}")
        if n_frames < 2:
            raise InputError(f"n_frames must be >= 2 to see motion, got {n_frames}")
        self.theta_m = theta_m
        self.theta_open = theta_open
        self.n_frames = n_frames
        self.threshold = 1.0

    def score(self, lip_distances: np.ndarray) -> np.ndarray:
        """max(range / theta_m, median / theta_open) of the last n lip distances, (m,) or (N, m)
        oldest to newest -> () or (N,); speaking when >= 1."""
        d = np.asarray(lip_distances, dtype=np.float64)
        if d.ndim not in (1, 2) or d.shape[-1] == 0:
            raise InputError(f"lip distances must have shape (m,) or (N, m) with m >= 1, got {d.shape}")
        d = d[..., -self.n_frames :]
        return np.maximum((d.max(axis=-1) - d.min(axis=-1)) / self.theta_m, np.median(d, axis=-1) / self.theta_open)

    def predict(self, lip_distances: np.ndarray) -> np.ndarray:
        return self.score(lip_distances) >= self.threshold


# The rules by name (`make_speaking_detector`).
SPEAKING_RULES = {"paper": SpeakingDetector, "lip_motion": LipMotionDetector}
# The rule `UserOfInterest` uses by default, each rule with its default threshold (chosen before, on
# the stored speaking dataset's calibration half: theta_s 0.15, theta_m 1.0; not re-chosen). Lip
# motion, not the paper's rule: on the development population's Figure 23 scenes (uoi suite, every
# decided person-frame from frame 15; per_group=full seeds 1 and 2 and spread seed 2, replayed from
# the scenes' per-frame traces: 2104 decided frames, the same for both rules) the paper's rule was
# right in 0.967 (worst group 0.880, light_backlit_window; per_group=full seed 1 / 2: 0.966 / 0.965,
# worst 0.833 / 0.896) and lip motion in 0.996 (worst 0.962, skin_III; seed 1 / 2: 0.996 / 0.995,
# worst 0.938 skin_I / 0.917 skin_III), and Figure 23's users of interest right in 391 / 399 and
# 399 / 399 scenes. The paper's 69 wrong frames: 32 of silent faces turned to the robot whose mesh
# jitters open (light_backlit_window, glasses_thin_slim_short, skin_V_backlit_glasses,
# light_frontal_cool), 36 frames of speakers 1.05 m away turned 40-49 deg, read nearly closed, 1 facing speaker.
# Lip motion's 9: 8 of those far turned speakers (44-49 deg, ranges 0.67-0.98) and one silent face
# whose first frame read 1.07 open. On the dataset's test half: 93.0 % and 95.0 %.
# Re-measured once a scene's renders no longer depended on the scene before it (its look-at target
# read at rest, `evaluation.suites.uoi.run`; per_group=full seeds 1 / 2, 997 / 1003 decided frames): lip
# motion 0.999 / 0.999 (worst 0.979, skin_V: that silent first frame; skin_IV: a speaker turned 50 deg
# read 0.95), every group >= 0.95; the paper's rule 0.961 / 0.972 (worst 0.771 glasses_thin_slim_short,
# 0.915 light_frontal_cool: silent faces read 0.15-0.37 open, speakers turned 42-50 deg whose mouth
# reads closed in over half the frames; no theta_s from 0.15 to 0.5 holds 0.95 in every group).
# theta_m replayed on those traces: 0.9 -> 996 + 1003, 1.0 -> 996 + 1002, 1.1 -> 997 + 998 frames
# right; kept at 1.0 (the calibration half: 94.5 % at 0.9, 95.7 % at 1.1).
# With THETA_OPEN (a mouth read open throughout is speaking), replayed on recorded scenes (uoi
# suite's Figure 23 scenes, per_group=full, development population; lip motion without / with it):
# seed 1 0.999 / 0.999 of 997 decided frames (worst skin_V 0.979, the silent first frame), seed 3
# 0.997 / 0.997 (worst glasses_low_bald_heavy 0.936: a speaker turned 47 deg whose range read
# 0.95-0.96 and mouth 0.37 open), seed 4 0.991 / 0.999 (worst iris_blue 0.833 -> skin_II 0.979; a
# speaker turned 52 deg read closed), Figure 23 189 / 189, 189 / 189, 187 / 189 -> 189 / 189; eight
# groups combining the development population's dark skins, side, backlit and dim lights and glasses
# (seed 1): 1.0 either way. Confirmed on seed 2: 0.999 / 0.999 of 1003 (worst skin_IV 0.979, a
# speaker turned 50 deg read 0.95), Figure 23 189 / 189 either way. The paper's rule there: 0.961, 0.969, 0.978 (worst 0.771
# glasses_thin_slim_short, 0.872 skin_VI, 0.915 light_backlit_window).
# theta_m 0.9 with THETA_OPEN on seeds 3 + 4: 1996 of 1997 frames right (1.0: 1993), but 96.0 % on
# the dataset's calibration half (1.0: 97.5 %) and 93.4 % on its test half (95.0 %); kept at 1.0.
# Turned speakers read closed (range < 0.1, median < 0.3) stay wrong: their mesh has no open mouth.
SHIPPED_SPEAKING = "lip_motion"


def make_speaking_detector(name: str = SHIPPED_SPEAKING) -> SpeakingDetector | LipMotionDetector:
    """A speaking detector by rule name (`SPEAKING_RULES`), with its default thresholds; default the shipped rule."""
    if name not in SPEAKING_RULES:
        raise InputError(f"unknown speaking rule {name!r}; choose one of {', '.join(SPEAKING_RULES)}")
    return SPEAKING_RULES[name]()
