"""`hri detect`: detect planar templates in one RGB(-D) image and print their poses.

Registered in `evaluation/cli.py`; OpenCV is imported inside the command so `hri --help` is fast.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from hri.errors import InputError


def parse_template_spec(spec: str) -> tuple[str, Path, float]:
    """``NAME=IMAGE:WIDTH_M`` -> (name, image path, width in metres)."""
    name, sep, rest = spec.partition("=")
    path, sep2, width = rest.rpartition(":")
    if not sep or not sep2 or not name or not path:
        raise InputError(f"--template {spec!r}: expected NAME=IMAGE:WIDTH_M, e.g. box=box.png:0.2")
    try:
        width_m = float(width)
    except ValueError:
        raise InputError(f"--template {spec!r}: width {width!r} is not a number (metres)") from None
    if not width_m > 0 or width_m == float("inf"):
        raise InputError(f"--template {spec!r}: width must be > 0 metres, got {width}")
    return name, Path(path), width_m


def load_depth(path: Path, depth_scale_mm: float = 1.0):
    """Depth image in metres (float32, NaN = no reading) from a uint16 PNG whose unit is
    ``depth_scale_mm`` millimetres (1: plain millimetres; a BOP dataset's camera.json
    ``depth_scale``, 0.1 for `hri render`'s) or a float metre .npy."""
    import cv2
    import numpy as np

    if not path.is_file():
        raise InputError(f"--depth {path}: no such file")
    suffix = path.suffix.lower()
    if suffix == ".png":
        raw = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if raw is None:
            raise InputError(f"--depth {path}: not a readable PNG")
        if raw.dtype != np.uint16 or raw.ndim != 2:
            raise InputError(f"--depth {path}: expected a single-channel uint16 PNG in millimetres, got {raw.dtype} {raw.shape}")
        if not (np.isfinite(depth_scale_mm) and depth_scale_mm > 0):
            raise InputError(f"--depth-scale {depth_scale_mm}: must be a positive number of millimetres per unit")
        depth = raw.astype(np.float32) * np.float32(depth_scale_mm / 1000.0)
    elif suffix == ".npy":
        try:
            depth = np.load(path, allow_pickle=False)
        except (ValueError, OSError) as err:
            raise InputError(f"--depth {path}: not a readable .npy array ({err})") from None
        if depth.ndim != 2 or not np.issubdtype(depth.dtype, np.floating):
            raise InputError(f"--depth {path}: expected a 2D float array in metres, got {depth.dtype} {depth.shape}")
        depth = depth.astype(np.float32)
    else:
        raise InputError(f"--depth {path}: expected a .png (uint16 mm) or .npy (float metres) file")
    depth[~(depth > 0)] = np.nan
    return depth


def load_K(path: Path):
    """K (3, 3) from JSON: a 3x3 list, or an object with key "K" holding one."""
    from hri.perception.detector import validate_K

    if not path.is_file():
        raise InputError(f"--K {path}: no such file")
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"--K {path}: not valid JSON ({err})") from None
    if isinstance(data, dict):
        if "K" not in data:
            raise InputError(f'--K {path}: expected a 3x3 list or an object with key "K"')
        data = data["K"]
    try:
        return validate_K(data)
    except InputError as err:
        raise InputError(f"--K {path}: {err}") from None


def detection_to_dict(det) -> dict:
    """A detection as the JSON object printed by `hri detect --json`."""
    pose = det.pose
    return {
        "name": det.name,
        "corners_px": det.corners_px.round(2).tolist(),
        "inliers": det.inliers,
        "matches": det.matches,
        "pose": None if pose is None else pose.T_cam_obj.round(6).tolist(),
        "euler_deg": None if pose is None else pose.euler_deg.round(3).tolist(),
        "epsilon": None if pose is None or pose.epsilon is None else round(pose.epsilon, 6),
        "method": None if pose is None else pose.method,
        "reason": det.pose_reason,
        "second_look": det.second_look,
    }


def detect_command(
    template: Annotated[list[str], typer.Option("--template", help="NAME=IMAGE:WIDTH_M (repeatable); width of the textured face in metres.")],
    rgb: Annotated[Path, typer.Option("--rgb", help="Colour image of the scene.")],
    depth: Annotated[Optional[Path], typer.Option("--depth", help="Depth: uint16 millimetre .png or float metre .npy, same size as --rgb.")] = None,
    depth_scale: Annotated[float, typer.Option("--depth-scale", help="Millimetres per unit of a uint16 depth PNG (BOP datasets' camera.json depth_scale: 0.1 for hri render's).")] = 1.0,
    K: Annotated[Optional[Path], typer.Option("--K", help='Intrinsics JSON: a 3x3 list or {"K": [[...]]}.')] = None,
    descriptor: Annotated[str, typer.Option(help="Feature extractor: sift, akaze, brisk, orb, kaze, asift, any other registered name (hri list) or module:attr.")] = "sift",
    pose: Annotated[str, typer.Option(help="paper (needs depth and K), ippe (needs K), depth_plane (needs depth and K), another registered name or module:attr.")] = "paper",
    matcher: Annotated[str, typer.Option(help="shared or per_template.")] = "shared",
    second_look: Annotated[Optional[list[str]], typer.Option("--second-look", help="Look again for the templates not found, on the frame contrast-normalised and optionally enlarged: clahe:2, gamma:0.5, clahe:4@1.5 (repeatable, tried in turn; the fusion suite's: clahe:2 then clahe:4@1.5).")] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print a JSON list of detections.")] = False,
    overlay: Annotated[Optional[Path], typer.Option("--overlay", help="Write the image with quadrilaterals and axes (PNG).")] = None,
) -> None:
    """Detect planar objects (the paper's Algorithm 1) in one image and estimate their poses."""
    import cv2

    from hri.perception.detector import ObjectDetector
    from hri.perception.overlay import draw_detections
    from hri.perception.template import Template, read_rgb

    if overlay is not None:
        from hri.outputs import output_file

        output_file(overlay, "--overlay")
        if not cv2.haveImageWriter(str(overlay)):
            raise InputError(f"--overlay {overlay}: OpenCV cannot write this image type; use .png or .jpg")
    templates = []
    for spec in template:
        name, path, width_m = parse_template_spec(spec)
        templates.append(Template.from_file(name, path, width_m))
    image = read_rgb(rgb, "--rgb")
    depth_m = None if depth is None else load_depth(depth, depth_scale)
    if depth_m is not None and depth_m.shape != image.shape[:2]:
        raise InputError(
            f"--depth {depth}: size {depth_m.shape[1]}x{depth_m.shape[0]} does not match --rgb {rgb} size {image.shape[1]}x{image.shape[0]}"
        )
    K_m = None if K is None else load_K(K)
    detector = ObjectDetector(templates, descriptor=descriptor, matcher=matcher, pose=pose, second_look=second_look or None)
    result = detector.run(image, depth_m, K_m)
    if as_json:
        typer.echo(json.dumps([detection_to_dict(d) for d in result.detections], indent=2))
    else:
        for d in result.detections:
            line = f"{d.name}: {d.inliers}/{d.matches} inliers"
            if d.pose is not None:
                t = d.pose.T_cam_obj[:3, 3]
                line += f", t = ({t[0]:.3f}, {t[1]:.3f}, {t[2]:.3f}) m, euler (phi, theta, psi) = {tuple(d.pose.euler_deg.round(1))} deg"
            else:
                line += f", no pose: {d.pose_reason}"
            if d.second_look:
                line += " (found by the second look)"
            typer.echo(line)
        for r in result.rejected:
            typer.echo(f"{r.name}: not detected: {r.reason}")
    if overlay is not None:
        drawn = draw_detections(image, result.detections, {t.name: t for t in templates}, K_m)
        if not cv2.imwrite(str(overlay), cv2.cvtColor(drawn, cv2.COLOR_RGB2BGR)):
            raise InputError(f"--overlay {overlay}: cannot write the image")
