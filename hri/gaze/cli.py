"""`hri gaze`: the gaze (Algorithm 4) of the person in a user's own images.

Registered in `evaluation/cli.py`. Each --rgb image gives the gaze of its largest face; with
several images, "voted" is the Eq. 17 vote over the last n of them (one person, in time order).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from hri.errors import InputError


def gaze_command(
    rgb: Annotated[list[Path], typer.Option("--rgb", help="An image of the person (repeat for a sequence, in time order).")],
    K: Annotated[Optional[Path], typer.Option("--K", help='Intrinsics JSON: a 3x3 list or {"K": [[...]]}; default: a 60 deg field-of-view guess.')] = None,
    calibration_frame: Annotated[Optional[Path], typer.Option("--calibration-frame", help="An image in which the person looks into the camera: their own face model and eyes (method corners).")] = None,
    method: Annotated[str, typer.Option(help="Without a calibration frame: paper or sphere (`hri.gaze.GazeEstimator`).")] = "paper",
    face_landmarker: Annotated[str, typer.Option("--face-landmarker", help="Face landmarker (`hri list`); the default is the one hri.Pipeline ships (tracking: give the frames in time order).")] = "mediapipe_shipped",
    as_json: Annotated[bool, typer.Option("--json", help='Print {"K", "method", "frames": [...], "voted"}.')] = False,
) -> None:
    """Head pose, pupils and the gaze line and ray of the person in each image (paper Section 3.6)."""
    from hri.cli_inputs import intrinsics, read_frames
    from hri.gaze import GazeEstimator, calibrate_user, looks_at_camera, shipped_eyes
    from hri.interfaces import FACE_LANDMARKERS, call_face_landmarker
    from hri.perception.template import read_rgb
    from hri.pipeline import gaze_to_dict

    if calibration_frame is not None and method != "paper":
        raise InputError("--method: a calibration frame sets the method (corners); leave --method out")
    frames = read_frames(rgb)
    K_m, K_source = intrinsics(K, frames[0])
    landmarker = FACE_LANDMARKERS.create(face_landmarker)
    kwargs = {"method": method}
    if calibration_frame is not None:
        image = read_rgb(calibration_frame, "--calibration-frame")
        faces = call_face_landmarker(landmarker, image)
        if not faces:
            raise InputError(f"--calibration-frame {calibration_frame}: no face found")
        model, eyes = calibrate_user(shipped_eyes(largest(faces), image), K_m)
        kwargs = {"method": "corners", "face_model": model, "eye_calibration": eyes}
    estimator = GazeEstimator(K_m, **kwargs)
    out, seen = [], []
    for path, frame in zip(rgb, frames):
        faces = call_face_landmarker(landmarker, frame)
        if not faces:
            out.append({"image": str(path), "face": False})
            continue
        face = shipped_eyes(largest(faces), frame)
        seen.append(face)
        gaze = estimator.estimate(face)
        out.append({"image": str(path), "face": True, **gaze_to_dict(gaze),
                    "looks_at_camera": looks_at_camera(gaze.origin_cam, gaze.direction_cam)})
    voted = None
    if len(seen) > 1:
        v = estimator.estimate_sequence(seen)
        voted = {**gaze_to_dict(v), "looks_at_camera": looks_at_camera(v.origin_cam, v.direction_cam), "frames": min(len(seen), estimator.n_frames)}
    if as_json:
        typer.echo(json.dumps({"K": K_m.round(4).tolist(), "K_source": K_source, "method": kwargs["method"],
                               "frames": out, "voted": voted}, indent=2))
        return
    for row in out:
        if not row["face"]:
            typer.echo(f"{row['image']}: no face found")
        else:
            typer.echo(f"{row['image']}: head (phi, theta, psi) {tuple(round(a, 1) for a in row['head_euler_deg'])} deg, "
                       f"gaze {row['camera_angle_deg']:.1f} deg from the camera"
                       + (" (looks at the camera)" if row["looks_at_camera"] else ""))
    if voted is not None:
        typer.echo(f"voted over {voted['frames']} frames: {voted['camera_angle_deg']:.1f} deg from the camera")


def largest(faces: list):
    """The face with the widest mesh (the one nearest the camera)."""
    return max(faces, key=lambda f: f.bbox_px[2] - f.bbox_px[0])
