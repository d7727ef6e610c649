"""`hri uoi`: users of interest (Algorithm 2: facing and speaking) in a user's own frame sequence.

Registered in `evaluation/cli.py`. The frames are one video in time order: faces are tracked
across them, facing needs the facing model's n frames and speaking (the shipped lip motion,
`hri.uoi.SHIPPED_SPEAKING`) a face the facing model has placed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer


def uoi_command(
    rgb: Annotated[list[Path], typer.Option("--rgb", help="A frame (repeat for the sequence, in time order).")],
    face_landmarker: Annotated[str, typer.Option("--face-landmarker", help="Face landmarker (`hri list`); the default is the one hri.Pipeline ships (tracking: give the frames in time order).")] = "mediapipe_shipped",
    as_json: Annotated[bool, typer.Option("--json", help='Print {"frames": [{"image", "users": [...]}]}.')] = False,
) -> None:
    """Who faces the camera and speaks, per tracked face and frame (paper Section 3.4)."""
    from hri.cli_inputs import read_frames
    from hri.interfaces import FACE_LANDMARKERS, call_face_landmarker
    from hri.uoi import UserOfInterest

    frames = read_frames(rgb)
    landmarker = FACE_LANDMARKERS.create(face_landmarker)
    tracker = UserOfInterest()
    out = []
    for path, frame in zip(rgb, frames):
        states = tracker.update(call_face_landmarker(landmarker, frame))
        out.append({"image": str(path), "users": [
            {"track_id": s.track_id, "center_px": s.center_px.round(2).tolist(), "facing": s.facing,
             "speaking": s.speaking, "speaking_score": round(s.speaking_score, 4), "lip_distance": round(s.lip_distance, 5),
             "user_of_interest": s.is_user_of_interest} for s in states]})
    if as_json:
        typer.echo(json.dumps({"frames": out}, indent=2))
        return
    for row in out:
        users = "; ".join(f"face {u['track_id']}: {'facing' if u['facing'] else 'not facing' if u['facing'] is False else 'facing unknown'}, "
                          f"{'speaking' if u['speaking'] else 'silent' if u['speaking'] is False else 'speaking unknown'}{' (user of interest)' if u['user_of_interest'] else ''}"
                          for u in row["users"])
        typer.echo(f"{row['image']}: {users or 'no face'}")
