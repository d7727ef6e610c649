"""Face behaviour over frames for the mannequins (`sim.human.Person`): head turns, gaze, speech-like jaw.

`FaceMotion(world, people).play(scripts, n_frames, seed)` drives each person's head, eyes and
jaw frame by frame from a `FaceScript`, renders, and yields the frame with per-person
`FaceTruth` (facing the camera, speaking, gaze ray and target). The mannequin's own mouth
(`sim.builders.person`) reads as open to MediaPipe from about 0.35 of the jaw's range; speech-like jaw tracks
peak at 0.45-0.8, so the rising and falling edges of each syllable read as closed, like real lips.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from sim.errors import SceneError
from sim.frame import Frame
from sim.human import Person
from sim.sensor import apply_rgb_noise

LOOKS = ("camera", "point")


def speech_jaw(n_frames: int, seed: int, fps: float = 30.0, amplitude: tuple[float, float] = (0.45, 0.8),
               bilabial_rate: float = 0.3) -> np.ndarray:
    """(n_frames,) jaw opening in [0, 1] for speech: syllables of 130-270 ms (about 4-7 per
    second) rising and falling with random peaks; a fraction `bilabial_rate` of syllables start
    with the lips shut for 1-3 frames (b, p, m), and a syllable may end closed too."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n_frames:
        length = max(3, int(round(rng.uniform(0.13, 0.27) * fps)))
        if rng.random() < bilabial_rate:
            out.extend([0.0] * int(rng.integers(1, 4)))
        peak = rng.uniform(*amplitude)
        out.extend(peak * np.sin(np.pi * (np.arange(length) + 1) / (length + 1)) ** 0.7)
    return np.clip(np.array(out[:n_frames]), 0.0, 1.0)


def still_jaw(n_frames: int, seed: int, rest_max: float = 0.04) -> np.ndarray:
    """(n_frames,) a silent face: the jaw at a small constant rest opening with slight tremor."""
    rng = np.random.default_rng(seed)
    rest = rng.uniform(0.0, rest_max)
    return np.clip(rest + rng.normal(0.0, 0.004, n_frames), 0.0, 1.0)


@dataclass
class FaceScript:
    """What one person's face does over a sequence.

    look: "camera" (the head faces the camera) or "point" (the head faces world point `point`,
    e.g. another person's head). yaw_deg (+ toward the person's left) / pitch_deg (+ down) then
    turn the head away from that, e.g. look="camera", yaw_deg=50 turns away from the camera.
    head_jitter_deg: std of small per-frame head motion. speaking: speech-like jaw, else still.
    gaze: world point the eyes fix (None: eyes straight ahead in the head); gaze_target names it.
    """

    look: str = "camera"
    point: np.ndarray | None = None
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0
    head_jitter_deg: float = 0.7
    speaking: bool = False
    gaze: np.ndarray | None = None
    gaze_target: str | None = None

    def __post_init__(self) -> None:
        if self.look not in LOOKS:
            raise SceneError(f"FaceScript.look: {self.look!r} is not one of {', '.join(LOOKS)}")
        if self.look == "point" and self.point is None:
            raise SceneError("FaceScript: look = 'point' needs point (a world point)")


@dataclass
class FaceTruth:
    """Per-frame ground truth of one face (camera frame = OpenCV, metres).

    facing: the head's forward axis is within the player's facing tolerance of the direction to
    the camera; facing_angle_deg: that angle. speaking: the script's speaking state; jaw_open: the
    jaw fraction this frame. gaze_origin_cam / gaze_dir_cam: the eyes' ray; gaze_target: its name.
    """

    name: str
    facing: bool
    facing_angle_deg: float
    speaking: bool
    jaw_open: float
    head_center_px: np.ndarray
    gaze_origin_cam: np.ndarray
    gaze_dir_cam: np.ndarray
    gaze_target: str | None


def facing_angle_deg(T_cam_head: np.ndarray) -> float:
    """Angle between the head's forward axis (x) and the direction from the head to the camera."""
    fwd = T_cam_head[:3, 0]
    to_cam = -T_cam_head[:3, 3] / np.linalg.norm(T_cam_head[:3, 3])
    return float(np.degrees(np.arccos(np.clip(fwd @ to_cam, -1.0, 1.0))))


class FaceMotion:
    """Plays `FaceScript`s on the people of a world and renders each frame.

    world: a `sim.world.World` holding the people; people: name -> `Person`.
    facing_tol_deg: the largest head-to-camera angle that counts as facing the camera.
    """

    def __init__(self, world, people: dict[str, Person], facing_tol_deg: float = 15.0):
        self.world, self.people, self.facing_tol_deg = world, people, facing_tol_deg

    def _head_toward(self, person: Person, target: np.ndarray) -> tuple[float, float]:
        """Head (yaw, pitch) in degrees that points the face at world point `target`."""
        person.set_head(0.0, 0.0)
        T = person.T_world_person()
        d = T[:3, :3].T @ (np.asarray(target, float) - person.points_world()["head_centre"])
        return float(np.degrees(np.arctan2(d[1], d[0]))), float(np.degrees(np.arctan2(-d[2], np.hypot(d[0], d[1]))))

    def _pose_head(self, person: Person, script: FaceScript, rng: np.random.Generator) -> None:
        target = np.asarray(script.point, float) if script.look == "point" else self.world.T_world_cam()[:3, 3]
        yaw, pitch = self._head_toward(person, target)
        jy, jp = rng.normal(0.0, script.head_jitter_deg, 2)
        person.set_head(float(np.clip(yaw + script.yaw_deg + jy, -90.0, 90.0)),
                        float(np.clip(pitch + script.pitch_deg + jp, -50.0, 50.0)))

    def play(self, scripts: dict[str, FaceScript], n_frames: int, seed: int, noise: bool = True,
             depth_and_masks: bool = False) -> Iterator[tuple[Frame, dict[str, FaceTruth]]]:
        """Yield (frame, {name: FaceTruth}) for `n_frames` frames; deterministic for `seed`.

        noise: the sensor's RGB noise. Faces are read from RGB, so by default a frame is the colour
        pass only (`sim.world.World.render` with ``depth_and_masks=False``: depth None, no masks);
        depth_and_masks: also render the segmentation pass (noise-free depth and the masks; the
        depth noise model would triple the cost of a frame). The RGB is the same either way.
        """
        unknown = set(scripts) - set(self.people)
        if unknown:
            raise SceneError(f"FaceMotion.play: no person named {sorted(unknown)} in this world")
        rng = np.random.default_rng(seed)
        jaws = {n: (speech_jaw if s.speaking else still_jaw)(n_frames, int(rng.integers(2**31))) for n, s in scripts.items()}
        for i in range(n_frames):
            for name, script in scripts.items():
                person = self.people[name]
                self._pose_head(person, script, rng)
                if script.gaze is not None:
                    person.look_at(np.asarray(script.gaze, float))
                else:
                    person.set_eyes(0.0, 0.0)
                person.set_jaw(float(jaws[name][i]))
            frame = self.world.render(seed=0, noise=False, depth_and_masks=depth_and_masks)
            if noise:
                frame.rgb = apply_rgb_noise(frame.rgb, self.world.sensor.rgb_noise_sigma, rng)
            truths = {}
            for name, script in scripts.items():
                t = self.people[name].truth(frame)
                angle = facing_angle_deg(t.T_cam_head)
                truths[name] = FaceTruth(
                    name=name, facing=angle <= self.facing_tol_deg, facing_angle_deg=angle, speaking=script.speaking,
                    jaw_open=float(jaws[name][i]), head_center_px=t.points_px["head_centre"],
                    gaze_origin_cam=t.gaze_origin_cam, gaze_dir_cam=t.gaze_dir_cam, gaze_target=script.gaze_target,
                )
            yield frame, truths
