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


def frames_per_second(scene_name: str, frames: int, noise: bool) -> tuple[float, float, tuple[int, int]]:
    """(wall-clock frames/s, CPU ms per frame summed over all threads, (width, height)) of ``frames``
    renders of bundled scene ``scene_name`` after one warm-up. On a shared machine the CPU time is
    the steadier number; on an idle one, frames/s is what a user gets."""
    from scenes import bundled_scene
    from sim.scene import load_scene
    from sim.world import World

    world = World(load_scene(bundled_scene(scene_name)))
    world.render(seed=0, noise=noise)
    start, cpu_start = time.perf_counter(), time.process_time()
    for seed in range(frames):
        world.render(seed=seed, noise=noise)
    elapsed, cpu = time.perf_counter() - start, time.process_time() - cpu_start
    size = (world.sensor.width_px, world.sensor.height_px)
    world.close()
    return frames / elapsed, 1000.0 * cpu / frames, size


def main(frames: int = typer.Option(100, min=1, help="Frames per measurement.")) -> None:
    """Print RGB-D frames/s for single_object and six_objects."""
    for name in ("single_object", "six_objects"):
        for noise in (True, False):
            fps, cpu_ms, (w, h) = frames_per_second(name, frames, noise)
            label = "kinect_v1 noise" if noise else "no noise"
            typer.echo(f"{name:14s} {w}x{h} {label:15s} {fps:6.1f} frames/s ({1000 / fps:5.1f} ms/frame wall, "
                       f"{cpu_ms:5.1f} ms CPU)")


if __name__ == "__main__":
    typer.run(main)
