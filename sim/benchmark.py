"""Rendering benchmark: RGB-D frames per second of the bundled scenes at the profile's resolution.

    python -m sim.benchmark [--frames 100]

Each frame is a full `World.render`: RGB, depth and segmentation passes, masks and ground truth,
with the kinect_v1 sensor noise (and, on a second line, without noise).
"""

from __future__ import annotations

import os
import time

import typer

os.environ.setdefault("MUJOCO_GL", "egl")


def frames_per_second(scene_name: str, frames: int, noise: bool) -> tuple[float, tuple[int, int]]:
    """Mean RGB-D frames/s of ``frames`` renders of bundled scene ``scene_name`` (after one warm-up)."""
    from scenes import bundled_scene
    from sim.scene import load_scene
    from sim.world import World

    world = World(load_scene(bundled_scene(scene_name)))
    world.render(seed=0, noise=noise)
    start = time.perf_counter()
    for seed in range(frames):
        world.render(seed=seed, noise=noise)
    elapsed = time.perf_counter() - start
    size = (world.sensor.width_px, world.sensor.height_px)
    world.close()
    return frames / elapsed, size


def main(frames: int = typer.Option(100, min=1, help="Frames per measurement.")) -> None:
    """Print RGB-D frames/s for single_object and six_objects."""
    for name in ("single_object", "six_objects"):
        for noise in (True, False):
            fps, (w, h) = frames_per_second(name, frames, noise)
            label = "kinect_v1 noise" if noise else "no noise"
            typer.echo(f"{name:14s} {w}x{h} {label:15s} {fps:6.1f} frames/s ({1000 / fps:5.1f} ms/frame)")


if __name__ == "__main__":
    typer.run(main)
