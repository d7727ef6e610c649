"""`hri render`: render a scene and write it in the BOP dataset layout."""

from __future__ import annotations

from pathlib import Path

import typer


def render_command(
    scene: Path = typer.Argument(..., help="Scene file (TOML), e.g. scenes/six_objects.toml."),
    out: Path = typer.Option(..., "--out", help="Output folder (BOP layout)."),
    seed: int = typer.Option(0, "--seed", help="Noise seed of the first frame; frame i uses seed + i."),
    frames: int = typer.Option(1, "--frames", min=1, help="Number of frames (different noise seeds)."),
    noise: bool = typer.Option(True, "--noise/--no-noise", help="Apply the camera profile's sensor noise."),
) -> None:
    """Render SCENE through the robot's head camera and write RGB, depth, masks and ground truth
    (BOP layout: scene_camera.json, scene_gt.json, scene_gt_info.json, rgb/, depth/, mask/, mask_visib/)."""
    from sim.bop import write_bop
    from sim.errors import SceneError
    from sim.scene_file import load_scene
    from sim.world import World

    loaded = load_scene(scene)
    try:  # before rendering; a file in the way, a read-only place, ...
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise SceneError(f"--out {out}: cannot create the folder: {err.strerror or err}") from None
    world = World(loaded)
    rendered = [world.render(seed=seed + i, noise=noise) for i in range(frames)]
    world.close()
    scene_dir = write_bop(rendered, loaded.objects, out)
    typer.echo(f"wrote {frames} frame(s) of {len(loaded.objects)} object(s) to {scene_dir}")
