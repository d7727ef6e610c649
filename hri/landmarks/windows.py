"""Zoom windows for landmark models that miss small people or faces in a wide image."""

from __future__ import annotations


def zoom_windows(width: int, height: int) -> list[tuple[int, int, int, int]]:
    """The 3x3 grid of half-size windows (50% overlap) of a width x height image, nearest the
    centre first, as (x0, y0, window width, window height) in pixels."""
    ww, wh = width // 2, height // 2
    windows = [(x0, y0, ww, wh) for y0 in (0, height // 4, height - wh) for x0 in (0, width // 4, width - ww)]
    windows.sort(key=lambda c: (c[0] + ww / 2 - width / 2) ** 2 + (c[1] + wh / 2 - height / 2) ** 2)
    return windows
