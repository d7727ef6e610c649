"""`hri run`: the whole framework (`hri.Pipeline`) on a user's own image sequence.

Registered in `evaluation/cli.py`. Each --rgb frame is one `Pipeline.step` (histories carry over);
the command (--command or --audio) is fused on the last frame.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from hri.errors import InputError


def parse_attributes(specs: list[str]) -> dict[str, dict[str, str]]:
    """``NAME=KEY:VALUE[,KEY:VALUE...]`` specs -> template name -> attributes."""
    out: dict[str, dict[str, str]] = {}
    for spec in specs:
        name, sep, rest = spec.partition("=")
        pairs = [p.partition(":") for p in rest.split(",")] if rest else []
        if not sep or not name or not pairs or any(not k or not s or not v for k, s, v in pairs):
            raise InputError(f"--attr {spec!r}: expected NAME=KEY:VALUE[,KEY:VALUE], e.g. book=category:book,color:red")
        out.setdefault(name, {}).update({k.strip(): v.strip() for k, _, v in pairs})
    return out


def run_command(
    rgb: Annotated[list[Path], typer.Option("--rgb", help="A colour frame (repeat for a sequence, in time order).")],
    template: Annotated[list[str], typer.Option("--template", help="NAME=IMAGE:WIDTH_M (repeatable): a planar object and the width of its textured face.")],
    depth: Annotated[Optional[list[Path]], typer.Option("--depth", help="Depth per frame (uint16 mm .png or float m .npy); as many as --rgb.")] = None,
    depth_scale: Annotated[float, typer.Option("--depth-scale", help="Millimetres per unit of a uint16 depth PNG (0.1 for hri render's BOP export).")] = 1.0,
    K: Annotated[Optional[Path], typer.Option("--K", help='Intrinsics JSON: a 3x3 list or {"K": [[...]]}; default: a 60 deg field-of-view guess.')] = None,
    command: Annotated[Optional[str], typer.Option("--command", help="The command as text, fused on the last frame.")] = None,
    audio: Annotated[Optional[Path], typer.Option("--audio", help="The command as a 16-bit PCM WAV, transcribed and fused on the last frame.")] = None,
    attr: Annotated[Optional[list[str]], typer.Option("--attr", help="NAME=KEY:VALUE[,...] (repeatable): an object's attributes; category is the noun commands use.")] = None,
    calibration_frame: Annotated[Optional[Path], typer.Option("--calibration-frame", help="A frame in which the user looks into the camera: calibrates gaze.")] = None,
    descriptor: Annotated[str, typer.Option(help="Feature extractor (`hri list`).")] = "sift",
    pose: Annotated[Optional[str], typer.Option(help="Pose estimator; default paper with --depth, ippe without.")] = None,
    body_landmarker: Annotated[str, typer.Option("--body-landmarker", help="Body landmarker, or none (no pointing).")] = "mediapipe",
    face_landmarker: Annotated[str, typer.Option("--face-landmarker", help="Face landmarker, or none (no gaze, no users of interest).")] = "mediapipe_shipped",
    parser: Annotated[str, typer.Option("--parser", help="Command parser (`hri list`).")] = "bilstm",
    speech: Annotated[str, typer.Option("--speech", help="Speech recognizer for --audio (`hri list`).")] = "pocketsphinx",
    as_json: Annotated[bool, typer.Option("--json", help='Print {"K", "frames": [one result per frame]}.')] = False,
) -> None:
    """Run the whole framework (detection, pointing, users of interest, gaze, speech, fusion) on your frames."""
    from hri.cli_inputs import intrinsics, module, read_frames
    from hri.perception.cli import load_depth, parse_template_spec
    from hri.perception.template import Template, read_rgb
    from hri.pipeline import Pipeline

    if command is not None and audio is not None:
        raise InputError("give --command TEXT or --audio WAV, not both")
    if audio is not None and not audio.is_file():
        raise InputError(f"--audio {audio}: no such file")
    frames = read_frames(rgb)
    depths = [None] * len(frames)
    if depth:
        if len(depth) != len(frames):
            raise InputError(f"--depth: {len(depth)} depth image(s) for {len(frames)} --rgb frame(s); give one per frame or none")
        depths = [load_depth(d, depth_scale) for d in depth]
        for d, path in zip(depths, depth):
            if d.shape != frames[0].shape[:2]:
                raise InputError(f"--depth {path}: size {d.shape[1]}x{d.shape[0]} does not match the --rgb frames' "
                                 f"{frames[0].shape[1]}x{frames[0].shape[0]}")
    K_m, K_source = intrinsics(K, frames[0])
    templates = [Template.from_file(name, path, width_m) for name, path, width_m in map(parse_template_spec, template)]
    catalog = parse_attributes(attr or [])
    unknown = sorted(set(catalog) - {t.name for t in templates})
    if unknown:
        raise InputError(f"--attr {unknown[0]}: no --template of that name")
    pipe = Pipeline(templates, K_m, catalog=catalog, descriptor=descriptor, pose=pose or ("paper" if depth else "ippe"),
                    body_landmarker=module(body_landmarker), face_landmarker=module(face_landmarker),
                    parser=module(parser), speech=module(speech) if audio is not None else None)
    calibrated = None
    if calibration_frame is not None:
        calibrated = pipe.calibrate_gaze(read_rgb(calibration_frame, "--calibration-frame"))
    samples = None
    if audio is not None:
        from hri.verbal.speech import load_audio

        samples = load_audio(audio)
    results = []
    for i, (frame, d) in enumerate(zip(frames, depths)):
        last = i == len(frames) - 1
        results.append(pipe.step(frame, d, audio=samples if last else None, text=command if last else None))
    if as_json:
        typer.echo(json.dumps({"K": K_m.round(4).tolist(), "K_source": K_source, "gaze_calibrated": calibrated,
                               "frames": [r.to_dict() for r in results]}, indent=2))
        return
    for path, r in zip(rgb, results):
        people = "; ".join(_person_line(p) for p in r.people) or "nobody"
        typer.echo(f"{path}: objects {', '.join(o.id for o in r.objects) or 'none'}; {people}")
    last = results[-1]
    if last.transcript is not None:
        typer.echo(f"transcript: {last.transcript!r}")
    if last.task is not None:
        typer.echo(f"result: {json.dumps(last.task.to_dict())}")


def _person_line(p) -> str:
    parts = [f"track {p.track_id}" if p.track_id is not None else "body"]
    if p.facing is not None:
        parts.append("facing" if p.facing else "not facing")
    if p.speaking is not None:
        parts.append("speaking" if p.speaking else "silent")
    parts.append(p.pointing_state + (f" at {p.pointed}" if p.pointed else ""))
    if p.gaze is not None:
        parts.append("looks at the camera" if p.looks_at_camera else f"gazes at {', '.join(p.gazed) or 'nothing'}")
    return " ".join(parts)
