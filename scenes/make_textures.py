"""Regenerate the bundled textures in scenes/textures/ from scikit-image's photographs.

    python scenes/make_textures.py

Object faces are crops at box-face proportions, at most 512 px on the long side; the backdrop
collage tiles random crops (fixed seed) of other photographs, none of them an object texture.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import skimage.data as data
from skimage.color import gray2rgb
from skimage.io import imsave
from skimage.transform import resize

OUT = Path(__file__).resolve().parent / "textures"


def rgb(image: np.ndarray) -> np.ndarray:
    return gray2rgb(image) if image.ndim == 2 else image[..., :3]


def fit(image: np.ndarray, size_hw: tuple[int, int]) -> np.ndarray:
    return (resize(image, size_hw, anti_aliasing=True) * 255).round().astype(np.uint8)


def save_face(name: str, image: np.ndarray, max_side: int = 512) -> None:
    h, w = image.shape[:2]
    scale = min(1.0, max_side / max(h, w))
    if scale < 1:
        image = fit(image, (round(h * scale), round(w * scale)))
    imsave(OUT / f"{name}.png", image, check_contrast=False)


def object_faces() -> None:
    save_face("astronaut", rgb(data.astronaut())[:, 56:456])
    save_face("coffee", rgb(data.coffee()))
    save_face("chelsea", rgb(data.chelsea())[:, :450])
    save_face("rocket", rgb(data.rocket())[:, 170:470])
    save_face("coins", rgb(data.coins()))
    save_face("camera", rgb(data.camera())[:, 51:461])
    save_face("immunohistochemistry", rgb(data.immunohistochemistry())[64:448])
    save_face("motorcycle", rgb(data.stereo_motorcycle()[0]))


def backdrop_collage(rows: int = 5, cols: int = 8, tile_hw: tuple[int, int] = (160, 168), seed: int = 7) -> None:
    tiles = [rgb(data.hubble_deep_field()), rgb(data.retina()), rgb(data.brick()), rgb(data.page()), rgb(data.text()),
             rgb(data.colorwheel()), rgb(data.gravel()), rgb(data.grass()), rgb(data.moon()), rgb(data.clock()),
             rgb(data.cell()), rgb(data.logo()), rgb(data.horse().astype(np.uint8) * 255)]
    rng = np.random.default_rng(seed)
    th, tw = tile_hw
    canvas = np.zeros((rows * th, cols * tw, 3), np.uint8)
    for i in range(rows * cols):
        tile = tiles[(i * 5) % len(tiles)]
        h, w = tile.shape[:2]
        ch, cw = int(h * rng.uniform(0.45, 0.8)), int(w * rng.uniform(0.45, 0.8))
        y, x = rng.integers(0, h - ch + 1), rng.integers(0, w - cw + 1)
        r, c = divmod(i, cols)
        canvas[r * th:(r + 1) * th, c * tw:(c + 1) * tw] = fit(tile[y:y + ch, x:x + cw], (th, tw))
    imsave(OUT / "backdrop_collage.png", canvas, check_contrast=False)


if __name__ == "__main__":
    OUT.mkdir(exist_ok=True)
    object_faces()
    backdrop_collage()
