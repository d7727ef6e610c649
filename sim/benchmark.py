"""Rendering benchmark: RGB-D frames per second of the bundled scenes at the profile's resolution.

    python -m sim.benchmark [--frames 100] [--against /path/to/other/checkout]

Each frame is a full `World.render`: RGB, depth and segmentation passes, masks and ground truth,
with the kinect_v1 sensor noise and without it, alternating in rounds of a few frames (so that
other load on the machine hits both alike). The noise's own cost, `apply_depth_noise` plus
`apply_rgb_noise` on each noise-free frame, is timed directly and printed as ms per frame (median;
wall, the calling thread's CPU time and the process's: work handed to other threads shows in the
process's alone), and so is its cost inside a frame (noisy minus noise-free frame time); so is
`apply_rgb_noise` alone on a 1920x1080 image at the ``c920`` profile's sigma (the webcam of the
person suites). The CPU time of a frame (all the process's threads, the GL driver's included) is
less sensitive to other load than the wall clock. With ``--against``, the same measurement runs
on another checkout's code (e.g. ``/work/main``) in a second process, the two taking turns round
by round, and the ratios (this checkout / the other) are printed: side-by-side figures from one
run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import typer

ROOT = Path(__file__).resolve().parents[1]
KINDS = ("noisy", "clean", "noise", "c920")
ROUND = 5  # frames of one kind per turn: short, so that changes of the load hit every kind and checkout alike (not tuned)

# Runs in a child process whose PYTHONPATH is one checkout; uses only World.render and the two
# noise functions, so it measures older checkouts too. Reads "kind n seed0" lines (kind: noisy,
# clean, noise or c920), answers each with a JSON list of [wall s, thread CPU s, process CPU s] per
# frame (the process's CPU includes the GL driver's threads).
_WORKER = """
import json, os, sys, time
os.environ.setdefault("MUJOCO_GL", "egl")
import cv2
import numpy as np
from scenes import bundled_scene
from sim.scene_file import load_scene
from sim.sensor import PROFILES, apply_depth_noise, apply_rgb_noise
from sim.world import World

world = World(load_scene(bundled_scene(sys.argv[1])))
world.render(seed=0, noise=True)
full_hd = cv2.resize(world.render(seed=0, noise=False).rgb, (1920, 1080))
print(json.dumps({"size": [world.sensor.width_px, world.sensor.height_px], "profile": world.sensor.name}), flush=True)
for line in sys.stdin:
    kind, n, seed0 = line.split()
    times = []
    for seed in range(int(seed0), int(seed0) + int(n)):
        if kind == "noise":
            frame = world.render(seed=seed, noise=False)
            rng = np.random.default_rng(seed)
            t0, c0, p0 = time.perf_counter(), time.thread_time(), time.process_time()
            apply_depth_noise(frame.depth, world.K, world.sensor, rng)
            apply_rgb_noise(frame.rgb, world.sensor.rgb_noise_sigma, rng)
        elif kind == "c920":
            rng = np.random.default_rng(seed)
            t0, c0, p0 = time.perf_counter(), time.thread_time(), time.process_time()
            apply_rgb_noise(full_hd, PROFILES["c920"].rgb_noise_sigma, rng)
        else:
            t0, c0, p0 = time.perf_counter(), time.thread_time(), time.process_time()
            world.render(seed=seed, noise=kind == "noisy")
        times.append([time.perf_counter() - t0, time.thread_time() - c0, time.process_time() - p0])
    print(json.dumps(times), flush=True)
world.close()
"""


class _Worker:
    """A child process measuring the code of the checkout ``root`` on bundled scene ``scene``."""

    def __init__(self, root: Path, scene: str):
        env = dict(os.environ, PYTHONPATH=str(root), MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
        self.process = subprocess.Popen([sys.executable, "-c", _WORKER, scene], cwd=root, env=env, text=True,
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.info = json.loads(self._line())
        self.times: dict[str, list] = {kind: [] for kind in KINDS}

    def _line(self) -> str:
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"sim.benchmark: the worker process failed (exit code {self.process.wait()})")
        return line

    def run(self, kind: str, frames: int, seed0: int) -> None:
        self.process.stdin.write(f"{kind} {frames} {seed0}\n")
        self.process.stdin.flush()
        self.times[kind] += json.loads(self._line())

    def close(self) -> None:
        self.process.stdin.close()
        self.process.wait()

    def figures(self) -> dict:
        """Frames/s with and without noise, CPU ms per frame of each (process, mean), noise ms per
        frame (median wall, thread and process CPU), the noise's ms inside a frame (mean noisy minus
        mean noise-free frame time) and the RGB noise's ms on a 1920x1080 image (median CPU)."""
        noisy, clean, noise, c920 = (1000 * np.array(self.times[k]) for k in KINDS)
        return {"fps_noise": 1000 / noisy[:, 0].mean(), "fps_clean": 1000 / clean[:, 0].mean(),
                "cpu_noise_ms": float(noisy[:, 2].mean()), "cpu_clean_ms": float(clean[:, 2].mean()),
                "noise_ms": float(np.median(noise[:, 0])), "noise_cpu_ms": float(np.median(noise[:, 1])),
                "noise_process_cpu_ms": float(np.median(noise[:, 2])),
                "in_frame_ms": float(noisy[:, 0].mean() - clean[:, 0].mean()),
                "rgb_1080p_cpu_ms": float(np.median(c920[:, 1]))}


def measure(scene_name: str, frames: int, roots: list[Path]) -> list[dict]:
    """`_Worker.figures` of each checkout in ``roots`` over ``frames`` frames of each kind of bundled
    scene ``scene_name``, the checkouts and kinds taking turns every `ROUND` frames."""
    workers = [_Worker(root, scene_name) for root in roots]
    try:
        for turn, seed0 in enumerate(range(0, frames, ROUND)):
            n = min(ROUND, frames - seed0)
            for kind in KINDS:
                for worker in workers[::-1] if turn % 2 else workers:
                    worker.run(kind, n, seed0)
    finally:
        for worker in workers:
            worker.close()
    return [{**worker.info, **worker.figures()} for worker in workers]


def describe(m: dict) -> str:
    w, h = m["size"]
    return (f"{w}x{h} {m['profile']} noise {m['fps_noise']:6.1f} frames/s, no noise {m['fps_clean']:6.1f} frames/s; "
            f"noise {m['noise_ms']:5.1f} ms/frame wall ({m['noise_cpu_ms']:5.1f} ms CPU of the thread, "
            f"{m['noise_process_cpu_ms']:5.1f} of the process), "
            f"{m['in_frame_ms']:5.1f} ms in the frame; CPU a frame {m['cpu_noise_ms']:5.1f} / {m['cpu_clean_ms']:5.1f} ms; "
            f"RGB noise at 1920x1080 {m['rgb_1080p_cpu_ms']:5.1f} ms CPU")


def main(frames: int = typer.Option(100, min=1, help="Frames of each kind per scene."),
         against: Path = typer.Option(None, help="Another checkout (e.g. /work/main) to measure side by side.")) -> None:
    """Print RGB-D frames/s with and without noise, and the noise's ms per frame, for
    single_object and six_objects (and the ratios to ``--against``'s code)."""
    if against and not (against / "sim" / "world.py").is_file():
        raise typer.BadParameter(f"{against}: no sim/world.py there, not a checkout of this project", param_hint="--against")
    roots = [ROOT] + ([against.resolve()] if against else [])
    typer.echo(f"# {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    for name in ("single_object", "six_objects"):
        results = measure(name, frames, roots)
        typer.echo(f"{name:14s} {describe(results[0])}")
        if against:
            this, other = results
            typer.echo(f"{'':14s} {describe(other)}  [{roots[1]}]")
            typer.echo(f"{'':14s} this / other: noisy frame time {other['fps_noise'] / this['fps_noise']:.2f}, "
                       f"noise-free {other['fps_clean'] / this['fps_clean']:.2f}, "
                       f"noise {this['noise_ms'] / other['noise_ms']:.2f} (CPU {this['noise_process_cpu_ms'] / other['noise_process_cpu_ms']:.2f}), "
                       f"RGB noise at 1920x1080 {this['rgb_1080p_cpu_ms'] / other['rgb_1080p_cpu_ms']:.2f}; CPU a frame noisy "
                       f"{this['cpu_noise_ms'] / other['cpu_noise_ms']:.2f}, noise-free {this['cpu_clean_ms'] / other['cpu_clean_ms']:.2f}")
    typer.echo(f"# load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    typer.run(main)
