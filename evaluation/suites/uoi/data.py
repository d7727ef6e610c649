"""The stored facing and speaking landmark datasets (`hri uoi-data`, `uoi_data_command` -> `build`):
rendered over the development population, loaded by the suite (`load_facing_dataset`,
`load_speaking_dataset`), with the 70/30 split, the speaking accuracy and theta calibration the
suite scores them with."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from evaluation.context import Context
from evaluation.suite import SuiteOptions
from evaluation.suites.uoi.scene import random_face_spec, render_face_sequence

DATA_DIR = Path(__file__).resolve().parents[3] / "hri" / "uoi" / "data"
FACING_DATA = DATA_DIR / "facing_dataset.npz"
SPEAKING_DATA = DATA_DIR / "speaking_dataset.npz"
FACING_MODEL = DATA_DIR / "facing_model.skops"
# The stored facing dataset and model: `hri uoi-data --seed 101` (training data: development seeds
# >= 100) with the suite's face landmarker (zoom windows searched, `fill_windows`): 273 of 320
# sequences kept (was 253 at seed 7 without them); Table 4 split seed 0: GP 1.0 (82 / 82), split
# seeds 1-4 326 / 328 (the seed-7 data: 302 / 304). Shipped because development did not get worse:
# the suite's facing re-renders (per_group=full, dev seeds 1 + 2) 1441 / 1447 right (seed-7 model
# 1440), worst group 33 / 35 light_backlit_window and 32 / 33 skin_VI_side (was 33 / 35 and 34 / 36
# skin_V_backlit_glasses); Figure 23 scenes replayed with it (dev seeds 1, 3, 4): 189 / 189 each and
# the same speaking accuracy, 9-18 fewer decided frames per seed. The speaking dataset re-rendered at
# seed 102 was not shipped (it would move the paper's calibrated theta_s from 0.15 to 0.4, no better
# on the dev scenes' worst group); the stored one is still the seed-8 render.

N_FACING_FRAMES = 4  # frames per facing sample
SPEAKING_WARMUP = 20  # speaking decisions are scored from this frame on (every n of `cases.SPEAKING_LENGTHS` has filled)


def dataset_groups(n_sequences: int, population) -> list[dict]:
    """The population group (`Group.case_fields`) of each of `n_sequences` dataset sequences: the
    groups in file order, each an equal consecutive block (so a build compiles each group's stage
    once); all default mannequins when `population` is None."""
    if population is None:
        return [{}] * n_sequences
    groups = population.groups
    return [groups[i * len(groups) // n_sequences].case_fields() for i in range(n_sequences)]


def build_facing_dataset(n_sequences: int, seed: int, ctx: Context, population=None) -> dict:
    """Render `n_sequences` facing samples of N_FACING_FRAMES frames over `population`'s groups
    (`dataset_groups`); keep those with a face in every frame."""
    rng = np.random.default_rng(seed)
    rows = {"centred": [], "centre": [], "facing": [], "angle": [], "distance": [], "speaking": [], "seed": [],
            "group": []}
    for i, group in enumerate(dataset_groups(n_sequences, population)):
        spec = random_face_spec(rng)
        s = int(rng.integers(2**31))
        faces, truths = render_face_sequence(spec, N_FACING_FRAMES, s, ctx, group)
        if i % 25 == 0:
            print(f"facing dataset: {i}/{n_sequences} sequences", flush=True)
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
        rows["group"].append(group.get("population_group", ""))
    return {k: np.array(v) for k, v in rows.items()}


def build_speaking_dataset(n_sequences: int, n_frames: int, seed: int, ctx: Context, population=None) -> dict:
    """Render `n_sequences` sequences of `n_frames` frames over `population`'s groups
    (`dataset_groups`); store per frame what `lip_opening` reads: the `LIP_LANDMARKS` points
    (pixels, z scaled like x) and the `mesh_radius` (NaN: no face)."""
    from hri.uoi.features import LIP_LANDMARKS, mesh_radius

    rng = np.random.default_rng(seed)
    rows = {"lip_points": [], "mesh_radius": [], "speaking": [], "facing": [], "distance": [], "jaw": [], "seed": [],
            "group": []}
    missing = np.full((len(LIP_LANDMARKS), 3), np.nan)
    for i, group in enumerate(dataset_groups(n_sequences, population)):
        spec = random_face_spec(rng)
        s = int(rng.integers(2**31))
        faces, truths = render_face_sequence(spec, n_frames, s, ctx, group)
        if i % 10 == 0:
            print(f"speaking dataset: {i}/{n_sequences} sequences", flush=True)
        rows["lip_points"].append([f.points_px[list(LIP_LANDMARKS)] if f is not None else missing for f in faces])
        rows["mesh_radius"].append([float(mesh_radius(f.points_px)) if f is not None else np.nan for f in faces])
        rows["jaw"].append([t.jaw_open for t in truths])
        rows["speaking"].append(spec["speaking"])
        rows["facing"].append(truths[-1].facing)
        rows["distance"].append(spec["distance_m"])
        rows["seed"].append(s)
        rows["group"].append(group.get("population_group", ""))
    out = {k: np.array(v) for k, v in rows.items()}
    out["lip_points"] = out["lip_points"].astype(np.float32)
    out["mesh_radius"] = out["mesh_radius"].astype(np.float32)
    return out


def load_speaking_dataset(path: Path = SPEAKING_DATA) -> dict:
    """The stored speaking arrays plus "lips": (N, frames) per-frame `lip_opening`, NaN without a face."""
    from hri.uoi.features import lip_opening

    with np.load(path, allow_pickle=False) as z:
        d = {k: z[k] for k in z.files}
    d["lips"] = lip_opening(d["lip_points"], d["mesh_radius"])
    return d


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


def calibrate(lips: np.ndarray, speaking: np.ndarray, make, thetas: np.ndarray) -> tuple[float, np.ndarray]:
    """The threshold among `thetas` whose detector `make(theta)` is most accurate on these sequences."""
    accs = np.array([speaking_accuracy(lips, speaking, make(float(t))) for t in thetas])
    return float(thetas[int(np.argmax(accs))]), accs


def speaking_accuracy(lips: np.ndarray, speaking: np.ndarray, detector) -> float:
    """Fraction of decisions right over (sequences, frames) lip distances: at every frame from
    SPEAKING_WARMUP on, `detector` decides from the frames so far that had a face (frames without
    one are skipped, as a tracker would)."""
    right, total = 0, 0
    for seq, label in zip(lips, speaking):
        for t in range(SPEAKING_WARMUP, seq.shape[0] + 1):
            seen = seq[:t][~np.isnan(seq[:t])]
            if len(seen) == 0:
                continue
            right += int(bool(detector.predict(seen)) == bool(label))
            total += 1
    return right / total if total else float("nan")


def speaking_split(d: dict) -> tuple[np.ndarray, np.ndarray]:
    """Calibration / test sequence indices of the speaking dataset (alternating halves)."""
    n = len(d["speaking"])
    return np.arange(0, n, 2), np.arange(1, n, 2)


THETAS = np.round(np.linspace(0.05, 2.0, 40), 3)  # theta_s sweep (Figure 21b), units of the face's RMS radius
THETAS_M = np.round(np.linspace(0.1, 3.0, 30), 3)  # lip-motion range thresholds, same units


def build(facing_sequences: int, speaking_sequences: int, speaking_frames: int, seed: int,
          population: Path | None = None, train: bool = True) -> dict:
    """Render the datasets asked for (0 sequences: keep the stored one) over the population file
    (default: the bundled development population, `evaluation.populations.bundled_population`),
    write them under hri/uoi/data/, then (`train`) train and save the facing model on the stored
    facing dataset."""
    from contextlib import closing

    from evaluation.populations import bundled_population, load_population
    from hri.uoi import CLASSIFIERS, FacingClassifier

    pop = load_population(population or bundled_population("development"))
    out = {"population": str(pop.path)}
    with closing(Context(SuiteOptions(seed=seed))) as ctx:
        if facing_sequences:
            t0 = time.time()
            np.savez_compressed(FACING_DATA, **build_facing_dataset(facing_sequences, seed, ctx, pop))
            out["facing_render_s"] = time.time() - t0
        if speaking_sequences:
            t0 = time.time()
            speaking = build_speaking_dataset(speaking_sequences, speaking_frames, seed + 1, ctx, pop)
            np.savez_compressed(SPEAKING_DATA, **speaking)
            out.update(speaking_render_s=time.time() - t0, speaking_sequences=int(len(speaking["speaking"])))
    if not train:
        return out
    X, y, _ = load_facing_dataset()
    train, test = split_70_30(len(y), seed=0)
    scores = {}
    for name in CLASSIFIERS:
        clf = FacingClassifier(n_frames=N_FACING_FRAMES, classifier=name).fit(X[train], y[train])
        scores[name] = float((clf.predict(X[test]) == y[test]).mean())
    best = max(CLASSIFIERS, key=lambda n: (scores[n], n == "gaussian_process"))
    FacingClassifier(n_frames=N_FACING_FRAMES, classifier=best).fit(X[train], y[train]).save(FACING_MODEL)
    out.update(facing_samples=int(len(y)), facing_positive=int(y.sum()), scores=scores, shipped=best)
    return out


def uoi_data_command(
    facing_sequences: int = 320, speaking_sequences: int = 140, speaking_frames: int = 30, seed: int = 101,
    population: Path | None = None, train: bool = True,
) -> None:
    """Render the facing and speaking landmark datasets through MediaPipe over a population (default
    the bundled development population) and retrain the shipped facing model.

    Pass 0 sequences to keep a stored dataset; --no-train keeps the stored facing model.
    """
    import json

    from hri.errors import InputError

    for flag, value, least in (("--facing-sequences", facing_sequences, 0), ("--speaking-sequences", speaking_sequences, 0),
                               ("--speaking-frames", speaking_frames, 1)):
        if value < least:
            raise InputError(f"{flag} {value}: must be at least {least}")
    print(json.dumps(build(facing_sequences, speaking_sequences, speaking_frames, seed, population, train), indent=2))
