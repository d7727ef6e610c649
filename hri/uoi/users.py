"""Users of interest (Algorithm 2): facing the camera AND speaking, per tracked face."""

from __future__ import annotations

from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from hri.errors import InputError
from hri.landmarks.face import FaceLandmarks
from hri.uoi.facing import FACING_THRESHOLD, FacingClassifier
from hri.uoi.features import lip_distance
from hri.uoi.speaking import LipMotionDetector, SpeakingDetector, make_speaking_detector


@dataclass
class UserState:
    """One tracked face after the latest frame.

    track_id: stable id while the face stays in view. facing: None until n_frames frames are seen
    (`FacingClassifier.decide`); facing_score: its probability of facing (None likewise).
    speaking: None (no decision) until the facing model has placed the mesh (it scores a track
    from its n_frames-th frame) and while it cannot place it (`FacingClassifier.unplaced`: a head in profile, whose
    mouth face mesh guesses).
    speaking_score: the speaking detector's score (by default the shipped lip motion's range of the lip
    distance over its window, `hri.uoi.speaking.SHIPPED_SPEAKING`; the paper's rule: the Eq. 9 weighted
    vote in [0, 1]). center_px: face centre in the latest frame.
    compared: the decision and score of each compared speaking rule (`UserOfInterest(compared=...)`)
    on the same lips and the same facing decision, by name; `as_rule` gives the state under one.
    """

    track_id: int
    center_px: np.ndarray
    facing: bool | None
    speaking: bool | None
    speaking_score: float
    lip_distance: float
    facing_score: float | None = None
    compared: dict[str, tuple[bool | None, float]] = field(default_factory=dict)

    @property
    def is_user_of_interest(self) -> bool:
        return bool(self.facing) and bool(self.speaking)

    def as_rule(self, name: str) -> UserState:
        """This state with compared rule `name`'s speaking decision and score in place of the main rule's."""
        if name not in self.compared:
            raise InputError(f"no compared speaking rule {name!r}; the tracker compares {', '.join(self.compared) or 'none'}")
        speaking, score = self.compared[name]
        return replace(self, speaking=speaking, speaking_score=score, compared={})


@dataclass
class _Track:
    track_id: int
    center_px: np.ndarray
    frames: deque
    lips: deque
    missed: int = 0
    facing: bool | None = field(default=None)
    facing_score: float | None = None


class UserOfInterest:
    """Streams frames of face landmarks and reports each face's facing, speaking and UOI state.

    facing: a fitted `FacingClassifier` (default: the shipped model). speaking: a `LipMotionDetector`
    (default: the shipped rule, `hri.uoi.speaking.SHIPPED_SPEAKING`) or a `SpeakingDetector` (the
    paper's vote; `make_speaking_detector("paper")`). compared: other speaking detectors by name, run
    on the same tracks, lips and facing decisions (the facing model scores each face-frame once for
    all of them); their decisions are in `UserState.compared` and do not change the users of interest.
    facing_threshold: the facing probability a face needs (`hri.uoi.facing.FACING_THRESHOLD`).
    max_jump: a face matches the previous frame's track whose centre is nearest, if within this
    fraction of the face's width; max_missed: frames a track survives without a face.
    """

    def __init__(self, facing: FacingClassifier | None = None, speaking: SpeakingDetector | LipMotionDetector | None = None,
                 max_jump: float = 1.0, max_missed: int = 5, facing_threshold: float = FACING_THRESHOLD,
                 compared: Mapping[str, SpeakingDetector | LipMotionDetector] | None = None):
        self.facing_threshold = facing_threshold
        self.facing = facing if facing is not None else FacingClassifier.load()
        self.speaking = speaking if speaking is not None else make_speaking_detector()
        self.compared = dict(compared or {})
        # the lip history every detector reads its own last n_frames from
        self._n_lips = max([self.speaking.n_frames] + [d.n_frames for d in self.compared.values()])
        self.max_jump = max_jump
        self.max_missed = max_missed
        self._tracks: list[_Track] = []
        self._next_id = 0

    def reset(self) -> None:
        self._tracks, self._next_id = [], 0

    def _match(self, faces: list[FaceLandmarks]) -> list[_Track]:
        free = list(self._tracks)
        out = []
        for face in faces:
            width = face.bbox_px[2] - face.bbox_px[0]
            best = min(free, key=lambda t: np.linalg.norm(t.center_px - face.center_px), default=None)
            if best is not None and np.linalg.norm(best.center_px - face.center_px) <= self.max_jump * width:
                free.remove(best)
            else:
                best = _Track(self._next_id, face.center_px, deque(maxlen=self.facing.n_frames),
                              deque(maxlen=self._n_lips))
                self._next_id += 1
                self._tracks.append(best)
            out.append(best)
        for t in free:
            t.missed += 1
        self._tracks = [t for t in self._tracks if t.missed <= self.max_missed]
        return out

    def update(self, faces: list[FaceLandmarks]) -> list[UserState]:
        """Add one frame's faces; returns their states in the order given."""
        states = []
        tracks = self._match(faces)
        for face, track in zip(faces, tracks):
            track.missed, track.center_px = 0, face.center_px
            track.frames.append(face.mesh)
            track.lips.append(float(lip_distance(face.points_px)))
            if len(track.frames) == self.facing.n_frames:
                track.facing_score = float(self.facing.predict_proba(np.stack(track.frames)[None])[0])
                track.facing = track.facing_score >= self.facing_threshold
            lips = np.array(track.lips)
            # No speaking decision before the facing model has scored the track either: on the
            # development population (uoi suite, spread, seeds 1 and 2) the only wrong decisions left
            # were the first frames of faces found late (speaking 0.982 / 0.973 -> 1.0 / 1.0 of the
            # decided frames; undecided person-frames 8 -> 10 and 9 -> 12; Figure 23 21 / 21 both).
            unplaced = track.facing_score is None or self.facing.unplaced(track.facing_score, self.facing_threshold)
            speaking, score = self._speaking(self.speaking, lips, unplaced)
            compared = {name: self._speaking(det, lips, unplaced) for name, det in self.compared.items()}
            states.append(UserState(track.track_id, face.center_px, track.facing, speaking, score, float(lips[-1]),
                                    track.facing_score, compared))
        return states

    @staticmethod
    def _speaking(detector: SpeakingDetector | LipMotionDetector, lips: np.ndarray, unplaced: bool) -> tuple[bool | None, float]:
        """(decision or None while the mesh is unplaced, score) of one detector on a track's lip history."""
        score = float(detector.score(lips))
        return (None if unplaced else score >= detector.threshold), score
