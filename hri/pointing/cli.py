"""`hri point`: the pointing gesture (and optionally the pointed object) in one image."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from hri.errors import InputError


def parse_object_spec(spec: str) -> tuple[str, np.ndarray]:
    """'NAME=x1,y1,x2,y2,x3,y3,x4,y4' (pixels, vertices in order around the object) -> (name, (4, 2))."""
    name, sep, rest = spec.partition("=")
    try:
        values = [float(v) for v in rest.split(",")]
    except ValueError:
        values = []
    if not sep or not name or len(values) != 8 or not all(np.isfinite(values)):
        raise InputError(f"--object {spec!r}: expected NAME=x1,y1,x2,y2,x3,y3,x4,y4 (8 finite pixel numbers)")
    return name, np.array(values).reshape(4, 2)


def point_command(
    rgb: Annotated[Path, typer.Option("--rgb", help="Colour image with one person.")],
    obj: Annotated[list[str], typer.Option("--object", help="NAME=x1,y1,...,x4,y4: an object's quadrilateral in pixels (repeatable).")] = [],  # noqa: B006
    gesture: Annotated[str, typer.Option("--gesture", help=(
        "Gesture rule (hri.pointing.RULES): the shipped one (default, hri.pointing.SHIPPED_RULE) or 'paper' "
        "(theta_t 15 deg, rho_t 0.8)."))] = "",
    theta_t: Annotated[float | None, typer.Option(
        help="Forearm angle threshold theta_t (degrees); default the rule's.")] = None,
    rho_t: Annotated[float | None, typer.Option(help="Forearm length ratio threshold rho_t; default the rule's.")] = None,
    rule: Annotated[str, typer.Option(help=(
        "Pointed-object rule: 'paper' (Algorithm 3 on the elbow-wrist line) or 'nearest' (the object "
        "nearest in angle to the elbow-index-fingertip ray)."))] = "paper",
    body_landmarker: Annotated[str, typer.Option("--body-landmarker", help="Body landmarker (`hri list`).")] = "mediapipe",
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
) -> None:
    """Pointing state, hand, direction and the object of interest (paper Section 3.5) via MediaPipe pose."""
    from hri.interfaces import BODY_LANDMARKERS, call_body_landmarker
    from hri.perception.template import read_rgb
    from hri.pointing import (RULES, SHIPPED_RULE, PointingClassifier, nearest_object, object_angles, object_distances,
                              object_of_interest)

    if rule not in ("paper", "nearest"):
        raise InputError(f"--rule {rule!r}: choose 'paper' or 'nearest'")
    gesture = gesture or SHIPPED_RULE
    if gesture not in RULES:
        raise InputError(f"--gesture {gesture!r}: choose one of {', '.join(RULES)}")
    quads = dict(parse_object_spec(s) for s in obj)
    params = dict(RULES[gesture])
    params.update({k: v for k, v in (("theta_t_deg", theta_t), ("rho_t", rho_t)) if v is not None})
    classifier = PointingClassifier(**params, line_end="wrist" if rule == "paper" else "index")
    image = read_rgb(rgb, "--rgb")
    landmarker = BODY_LANDMARKERS.create(body_landmarker)
    try:
        bodies = call_body_landmarker(landmarker, image)
    finally:
        close = getattr(landmarker, "close", None)
        if callable(close):
            close()
    if not bodies:
        result = {"person": False, "pointing": False}
    else:
        r = classifier.classify(bodies[0])
        result = {
            "person": True, "pointing": r.pointing, "hand": r.hand, "direction": r.direction, "kind": r.kind,
            "line": None if r.line is None else {"point_px": r.line[0].tolist(), "direction_px": r.line[1].tolist()},
            "hands": {h: {"pointing": s.pointing, "theta_deg": s.theta_deg, "rho": s.rho} for h, s in r.hands.items()},
        }
        if quads and rule == "paper":
            result["object"] = object_of_interest(r.line, quads)
            result["delta_px"] = object_distances(r.line, quads) if r.line is not None else {}
        elif quads:
            result["object"] = nearest_object(r.line, quads)
            result["angle_deg"] = object_angles(r.line, quads) if r.line is not None else {}
    if as_json:
        typer.echo(json.dumps(result, indent=2))
    elif not result["person"]:
        typer.echo("no person found")
    elif not result["pointing"]:
        typer.echo("not pointing")
    else:
        toward = "toward the camera" if result["kind"] == "straight" else f"toward the person's {result['direction']}"
        line = f"pointing with the {result['hand']} hand, {result['kind']} ({toward})"
        if quads:
            line += f"; object of interest: {result['object'] or 'none (ambiguous)'}"
        typer.echo(line)
