"""The light raster is drawn in bounded memory, with exactly the pixels of a one-shot
drawing (the seed records depend on every pixel)."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest

from etrobo_dsl.sim import raster as R
from etrobo_dsl.sim.course import load_course


def _whole_image_blur(img: np.ndarray, k: int) -> np.ndarray:
    """The blur as one pass over the whole image (what the strips must reproduce)."""
    out = img.astype(np.float32)
    for axis in (0, 1):
        for _ in range(2):
            pad = [(0, 0), (0, 0)]
            pad[axis] = (k // 2 + 1, k - k // 2 - 1)
            c = np.cumsum(np.pad(out, pad, mode="edge"), axis=axis, dtype=np.float64)
            out = ((c[k:, :] - c[:-k, :]) / k if axis == 0 else (c[:, k:] - c[:, :-k]) / k).astype(np.float32)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


@pytest.mark.parametrize("batch", [1, 97, 1 << 20])
def test_blur_in_strips_is_the_whole_image_blur(monkeypatch: pytest.MonkeyPatch, batch: int) -> None:
    rng = np.random.default_rng(5)
    img = (rng.random((61, 83)) < 0.3).astype(np.uint8) * 255
    monkeypatch.setattr(R, "_BATCH", batch)
    assert np.array_equal(R._to_u8(R._box_blur(img, 4)), _whole_image_blur(img, 4))


def test_drawing_the_official_mat_costs_little_more_than_the_raster() -> None:
    course = load_course("R")  # 5460 x 3640 mm: 2730 x 1820 pixels, 5 MB a byte each
    pixels = int(np.ceil(course.mat_mm[0] / R.PIXEL_MM)) * int(np.ceil(course.mat_mm[1] / R.PIXEL_MM))
    tracemalloc.start()
    try:
        R.draw_base(course, 8.0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    # the two byte images and one float32 working copy, plus strips: 33 bytes a pixel before
    assert peak < 12 * pixels, peak / pixels
