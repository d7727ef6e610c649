"""`hri fuse`: fuse one command with the objects in view (from a scenario file or a rendered scene)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Optional

import typer

from hri.errors import InputError


def fuse_command(
    scenario: Annotated[Optional[Path], typer.Option(help="Scenario TOML (e.g. hri/fusion/scenarios/paper.toml): its objects and cues.")] = None,
    id: Annotated[Optional[str], typer.Option("--id", help="Scenario id in --scenario; default: every scenario.")] = None,
    scene: Annotated[Optional[Path], typer.Option(help="Scene TOML: rendered, then objects detected (ids = scene object names).")] = None,
    command: Annotated[Optional[str], typer.Option(help="Command text (replaces the scenario's command).")] = None,
    audio: Annotated[Optional[Path], typer.Option(help="WAV file of the spoken command (transcribed with pocketsphinx).")] = None,
    pointed: Annotated[Optional[str], typer.Option(help="Id of the pointed-at object.")] = None,
    gazed: Annotated[Optional[list[str]], typer.Option(help="Id of a gazed-at object (repeatable, nearest first).")] = None,
    given_slots: Annotated[bool, typer.Option("--given-slots", help="Scenarios only: fuse the file's parsed slots, not the parser's.")] = False,
    seed: Annotated[int, typer.Option(help="Render noise seed (--scene).")] = 0,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON (one object per line).")] = False,
) -> None:
    """Print the task configuration (or the feedback) for a command and the objects in view."""
    if (scenario is None) == (scene is None):
        raise InputError("give exactly one of --scenario FILE or --scene SCENE.toml")
    if command is not None and audio is not None:
        raise InputError("give --command TEXT or --audio WAV, not both")
    if scene is not None and command is None and audio is None:
        raise InputError("--scene needs --command TEXT or --audio WAV")
    if given_slots and (command is not None or audio is not None):
        raise InputError("--given-slots uses the scenario's own parse; it cannot be combined with --command/--audio")
    if scenario is not None and command is None and audio is None:
        for record in _run_scenarios(scenario, id, given_slots):
            _print(record, as_json)
        return

    samples = None
    if audio is not None:
        from hri.verbal.speech import load_audio

        if not audio.is_file():
            raise InputError(f"--audio {audio}: file not found")
        samples = load_audio(audio)  # a bad file fails before the scene is rendered or the recogniser built
    if scenario is not None:
        from hri.fusion.scenario import load_scenarios

        found = [s for s in load_scenarios(scenario) if id is None or s.id == id]
        if len(found) != 1:
            raise InputError(f"--scenario {scenario}: --command/--audio needs --id of one scenario"
                             + ("" if id is None else f"; no scenario {id!r}"))
        objects = list(found[0].objects)
        if pointed is None and not gazed:
            pointed, gazed = found[0].pointed, list(found[0].gazed)
    else:
        objects = _detect_scene_objects(scene, seed)
    transcript = None
    if samples is not None:
        from hri.verbal.speech import SpeechRecognizer

        # the nouns of the objects in view settle what a hesitant recogniser heard, as in hri.Pipeline
        transcript = text = SpeechRecognizer().transcribe(*samples, context_words={o.name for o in objects})
    else:
        text = command
    from hri.fusion import Fuser
    from hri.verbal.parser import CommandParser

    parsed = CommandParser.load().parse(text)
    result = Fuser().fuse(objects, parsed, pointed, gazed or None)
    _print({"text": text, "transcript": transcript, "parsed": parsed.to_dict(),
            "objects": [_object_dict(o) for o in objects], "pointed": pointed, "gazed": list(gazed or []),
            "result": result.to_dict()}, as_json)


def _run_scenarios(path: Path, scenario_id: str | None, given_slots: bool) -> list[dict]:
    from hri.fusion.scenario import load_scenarios, run_scenario

    scenarios = [s for s in load_scenarios(path) if scenario_id is None or s.id == scenario_id]
    if not scenarios:
        raise InputError(f"--id {scenario_id}: no such scenario in {path}")
    parser = None
    if not given_slots:
        from hri.verbal.parser import CommandParser

        parser = CommandParser.load()
    records = []
    for s in scenarios:
        for outcome in run_scenario(s, parser=parser):
            if parser is not None and outcome.via == "slots":
                continue
            records.append({"scenario": s.id, "source": s.source, "via": outcome.via, "text": outcome.text,
                            "parsed": outcome.parsed, "pointed": s.pointed, "gazed": list(s.gazed),
                            "passed": outcome.passed, "mismatches": list(outcome.mismatches), "result": outcome.result})
    return records


def _detect_scene_objects(scene_path: Path, seed: int) -> list:
    from evaluation.suites.fusion import detect_objects
    from sim.scene_file import load_scene

    return detect_objects(load_scene(scene_path), seed)


def _object_dict(obj) -> dict:
    return {"id": obj.id, "name": obj.name, "attributes": obj.attributes, "center_px": [round(v, 1) for v in obj.center_px]}


def _print(record: dict, as_json: bool) -> None:
    if as_json:
        typer.echo(json.dumps(record))
        return
    result = record["result"]
    head = f"[{record['scenario']}] " if "scenario" in record else ""
    typer.echo(f"{head}{record['text']!r}" + ("  (transcribed from audio)" if record.get("transcript") else ""))
    if result["type"] == "task":
        typer.echo(f"  task: {result['action']} object={result['object_id']} ({result['object']}) destination={result['destination']} "
                   f"position={result['position']} decided_by={result['decided_by']} cues={','.join(result['cues'])}")
        for conflict in result["conflicts"]:
            typer.echo(f"  conflict: {conflict}")
    else:
        typer.echo(f"  feedback: {result['feedback']} ({result['reason']})")
    if "passed" in record:
        typer.echo("  " + ("pass" if record["passed"] else "FAIL: " + "; ".join(record["mismatches"])))
