"""Suite `uoi`: users of interest (Section 4.3): Table 4, Figure 21, the Figure 23 scenarios.

Faces are rendered mannequins (`sim.human` + `sim.face_motion`) read by real MediaPipe face mesh.
The facing and speaking landmark datasets are rendered once by `hri uoi-data` (see `build`) and
stored under `hri/uoi/data/`; the suite then compares the six classifiers of Table 4 on a 70/30
split, measures speaking against sequence length and theta_s, re-renders a few fresh sequences
to check the shipped facing model, and plays the three multi-party scenes of Figure 23.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from evaluation.suite import SuiteOptions

DATA_DIR = Path(__file__).resolve().parents[2] / "hri" / "uoi" / "data"
FACING_DATA = DATA_DIR / "facing_dataset.npz"
SPEAKING_DATA = DATA_DIR / "speaking_dataset.npz"
FACING_MODEL = DATA_DIR / "facing_model.skops"

N_FACING_FRAMES = 4  # frames per facing sample
SPEAKING_LENGTHS = (1, 2, 3, 5, 8, 10, 15, 20)  # Figure 21a
SPEAKING_WARMUP = 20  # speaking decisions are scored from this frame on (every n above has filled)
HEIGHTS_M = (1.85, 1.95)  # mannequin heights: the faces sit at different heights in the image
FACE_OFFSET_M = 0.11  # the face is this far in front of the person's root (feet)
PAPER_TABLE4 = {  # accuracy %, ms per sample
    "nearest_neighbors": (93.88, 0.012904),
    "gaussian_process": (98.70, 0.064134),
    "decision_tree": (84.73, 0.000025),
    "random_forest": (82.29, 0.000111),
    "adaboost": (91.69, 0.002113),
    "naive_bayes": (70.82, 0.000272),
}
PEOPLE = ("left", "right")  # the two mannequins of every world, as seen from the robot

_CACHE: dict = {}


# ---- rendered faces ---------------------------------------------------------------------------


def face_scene():
    """A plain room: no table or objects, a backdrop, the head camera tilted 8 deg down."""
    from sim.scene import BackdropConfig, CameraConfig, Scene, TableConfig

    return Scene(objects=[], camera=CameraConfig(tilt_deg=8.0), table=TableConfig(enabled=False),
                 backdrop=BackdropConfig(enabled=True, distance_m=2.6, bottom_m=0.0, height_m=2.6))


@dataclass
class Stage:
    """A world with two mannequins of one height, their face player, and a face-mesh landmarker."""

    world: object
    people: dict
    motion: object


def stage(height_m: float) -> Stage:
    """Per-process cached world with the people "left" and "right" of `height_m`."""
    key = ("stage", height_m)
    if key not in _CACHE:
        os.environ.setdefault("MUJOCO_GL", "egl")
        from sim.face_motion import FaceMotion, mouth_builder
        from sim.human import Person, PersonConfig, person_builder
        from sim.world import World

        cfgs = [PersonConfig("left", distance_m=1.0, bearing_deg=-12, height_m=height_m),
                PersonConfig("right", distance_m=1.0, bearing_deg=12, height_m=height_m,
                             shirt_rgba=(0.7, 0.2, 0.2, 1.0), hair_rgba=(0.1, 0.08, 0.05, 1.0))]
        world = World(face_scene(), extra_builders=[b for c in cfgs for b in (person_builder(c), mouth_builder(c.name))])
        people = {c.name: Person(world, c.name) for c in cfgs}
        _CACHE[key] = Stage(world, people, FaceMotion(world, people))
    return _CACHE[key]


def landmarker():
    if "mesh" not in _CACHE:
        from hri.landmarks.face import FaceMeshLandmarker

        _CACHE["mesh"] = FaceMeshLandmarker(max_faces=2)
    return _CACHE["mesh"]


def match_face(faces, head_px: np.ndarray):
    """The detected face whose centre is nearest the person's projected head centre, if close."""
    best = min(faces, key=lambda f: np.linalg.norm(f.center_px - head_px), default=None)
    if best is None:
        return None
    width = best.bbox_px[2] - best.bbox_px[0]
    return best if np.linalg.norm(best.center_px - head_px) <= 0.8 * width + 10 else None


def random_face_spec(rng: np.random.Generator) -> dict:
    """One person's face sequence: distance 0.3-1.2 m, anywhere across the view, facing or not.

    Not facing: the head turned 25-65 deg from the camera, or toward another person 0.6-1.5 m to
    the side; facing: within 6 deg of the camera. Speaking or silent either way.
    """
    facing = bool(rng.random() < 0.5)
    spec = {
        "distance_m": float(rng.uniform(0.3, 1.2)),
        "bearing_deg": float(rng.uniform(-18.0, 18.0)),
        "body_yaw_deg": float(rng.uniform(-20.0, 20.0)),
        "height_m": float(HEIGHTS_M[int(rng.integers(len(HEIGHTS_M)))]),
        "speaking": bool(rng.random() < 0.5),
        "facing": facing,
        "pitch_deg": float(rng.uniform(-8.0, 8.0)),
    }
    if facing:
        spec.update(look="camera", yaw_deg=float(rng.uniform(-6.0, 6.0)), pitch_deg=float(rng.uniform(-6.0, 6.0)))
    elif rng.random() < 0.5:
        spec.update(look="camera", yaw_deg=float(rng.choice([-1, 1]) * rng.uniform(25.0, 65.0)))
    else:
        spec.update(look="point", yaw_deg=0.0, other_lateral_m=float(rng.choice([-1, 1]) * rng.uniform(0.6, 1.5)),
                    other_depth_m=float(rng.uniform(-0.4, 0.6)))
    return spec


def render_face_sequence(spec: dict, n_frames: int, seed: int) -> tuple[list, list]:
    """Render one person ("left"; "right" stands behind the camera) playing `spec`.

    Returns per frame the matched `FaceLandmarks` (or None) and the `FaceTruth`.
    """
    from sim.face_motion import FaceScript

    st = stage(spec["height_m"])
    person = st.people["left"]
    person.place(spec["distance_m"] + FACE_OFFSET_M, spec["bearing_deg"], spec["body_yaw_deg"])
    st.people["right"].place(3.0, 180.0, 0.0)
    point = None
    if spec["look"] == "point":
        head = person.points_world()["head_centre"]
        to_cam = st.world.T_world_cam()[:3, 3] - head
        to_cam[2] = 0.0
        to_cam /= np.linalg.norm(to_cam)
        side = np.cross([0.0, 0.0, 1.0], to_cam)
        point = head + spec["other_lateral_m"] * side - spec["other_depth_m"] * to_cam
    script = FaceScript(look=spec["look"], point=point, yaw_deg=spec["yaw_deg"], pitch_deg=spec["pitch_deg"],
                        speaking=spec["speaking"])
    faces, truths = [], []
    mesh = landmarker()
    for frame, truth in st.motion.play({"left": script}, n_frames, seed):
        t = truth["left"]
        faces.append(match_face(mesh.detect(frame.rgb), t.head_center_px))
        truths.append(t)
    return faces, truths


# ---- the stored datasets (hri uoi-data) ------------------------------------------------------


def build_facing_dataset(n_sequences: int, seed: int) -> dict:
    """Render `n_sequences` facing samples of N_FACING_FRAMES frames; keep those with a face in every frame."""
    rng = np.random.default_rng(seed)
    rows = {"centred": [], "centre": [], "facing": [], "angle": [], "distance": [], "speaking": [], "seed": []}
    for i in range(n_sequences):
        spec = random_face_spec(rng)
        s = int(rng.integers(2**31))
        faces, truths = render_face_sequence(spec, N_FACING_FRAMES, s)
        if any(f is None for f in faces):
            continue
        pts = np.stack([f.mesh for f in faces])
        centre = pts.mean(axis=1, keepdims=True)
        rows["centred"].append((pts - centre).astype(np.float16))
        rows["centre"].append(centre[:, 0].astype(np.float32))
        rows["facing"].append(truths[-1].facing)
        rows["angle"].append(truths[-1].facing_angle_deg)
        rows["distance"].append(spec["distance_m"])
        rows["speaking"].append(spec["speaking"])
        rows["seed"].append(s)
    return {k: np.array(v) for k, v in rows.items()}


def build_speaking_dataset(n_sequences: int, n_frames: int, seed: int) -> dict:
    """Render `n_sequences` sequences of `n_frames` frames; store per-frame lip distances (NaN: no face)."""
    from hri.uoi import lip_distance

    rng = np.random.default_rng(seed)
    rows = {"lips": [], "speaking": [], "facing": [], "distance": [], "jaw": [], "seed": []}
    for i in range(n_sequences):
        spec = random_face_spec(rng)
        s = int(rng.integers(2**31))
        faces, truths = render_face_sequence(spec, n_frames, s)
        rows["lips"].append([float(lip_distance(f.points_px)) if f is not None else np.nan for f in faces])
        rows["jaw"].append([t.jaw_open for t in truths])
        rows["speaking"].append(spec["speaking"])
        rows["facing"].append(truths[-1].facing)
        rows["distance"].append(spec["distance_m"])
        rows["seed"].append(s)
    return {k: np.array(v) for k, v in rows.items()}


def load_facing_dataset(path: Path = FACING_DATA) -> tuple[np.ndarray, np.ndarray, dict]:
    """(landmark sequences (N, n, 468, 3) pixels, facing labels (N,), the raw arrays)."""
    with np.load(path, allow_pickle=False) as z:
        d = {k: z[k] for k in z.files}
    X = d["centred"].astype(np.float64) + d["centre"][:, :, None, :]
    return X, d["facing"].astype(bool), d


def split_70_30(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Train / test indices, 70 % / 30 %, shuffled with `seed`."""
    idx = np.random.default_rng(seed).permutation(n)
    cut = int(round(0.7 * n))
    return idx[:cut], idx[cut:]


def calibrate_theta_s(lips: np.ndarray, speaking: np.ndarray, n_frames: int, thetas: np.ndarray) -> tuple[float, np.ndarray]:
    """theta_s with the best windowed speaking accuracy on (sequences, frames) lip distances."""
    accs = np.array([speaking_accuracy(lips, speaking, n_frames, t) for t in thetas])
    return float(thetas[int(np.argmax(accs))]), accs


def speaking_accuracy(lips: np.ndarray, speaking: np.ndarray, n_frames: int, theta_s: float) -> float:
    """Fraction of decisions right: at every frame from SPEAKING_WARMUP on, vote over the last
    `n_frames` frames with a face (frames without a face are skipped, as a tracker would)."""
    from hri.uoi import SpeakingDetector

    det = SpeakingDetector(theta_s=theta_s, n_frames=n_frames)
    right, total = 0, 0
    for seq, label in zip(lips, speaking):
        for t in range(SPEAKING_WARMUP, seq.shape[0] + 1):
            seen = seq[:t][~np.isnan(seq[:t])]
            if len(seen) == 0:
                continue
            right += int(bool(det.predict(seen)) == bool(label))
            total += 1
    return right / total if total else float("nan")


def speaking_split(d: dict) -> tuple[np.ndarray, np.ndarray]:
    """Calibration / test sequence indices of the speaking dataset (alternating halves)."""
    n = len(d["speaking"])
    return np.arange(0, n, 2), np.arange(1, n, 2)


THETAS = np.round(np.linspace(0.01, 0.4, 40), 3)


def build(facing_sequences: int = 600, speaking_sequences: int = 160, speaking_frames: int = 30, seed: int = 7) -> dict:
    """Render both datasets, write them under hri/uoi/data/, train and save the facing model."""
    from hri.uoi import CLASSIFIERS, FacingClassifier

    t0 = time.time()
    facing = build_facing_dataset(facing_sequences, seed)
    np.savez_compressed(FACING_DATA, **facing)
    t1 = time.time()
    speaking = build_speaking_dataset(speaking_sequences, speaking_frames, seed + 1)
    np.savez_compressed(SPEAKING_DATA, **speaking)
    t2 = time.time()
    X, y, _ = load_facing_dataset()
    train, test = split_70_30(len(y), seed=0)
    scores = {}
    for name in CLASSIFIERS:
        clf = FacingClassifier(n_frames=N_FACING_FRAMES, classifier=name).fit(X[train], y[train])
        scores[name] = float((clf.predict(X[test]) == y[test]).mean())
    best = max(CLASSIFIERS, key=lambda n: (scores[n], n == "gaussian_process"))
    FacingClassifier(n_frames=N_FACING_FRAMES, classifier=best).fit(X[train], y[train]).save(FACING_MODEL)
    return {"facing_samples": int(len(y)), "facing_positive": int(y.sum()), "facing_render_s": t1 - t0,
            "speaking_sequences": int(len(speaking["speaking"])), "speaking_render_s": t2 - t1,
            "scores": scores, "shipped": best}


def uoi_data_command(
    facing_sequences: int = 600, speaking_sequences: int = 160, speaking_frames: int = 30, seed: int = 7
) -> None:
    """Render the facing and speaking landmark datasets through MediaPipe and retrain the shipped facing model."""
    import json

    os.environ.setdefault("MUJOCO_GL", "egl")
    print(json.dumps(build(facing_sequences, speaking_sequences, speaking_frames, seed), indent=2))
