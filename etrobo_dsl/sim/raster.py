"""The pre-rendered reflectance map the light sensor reads.

One byte per 2 mm pixel, 255 = white mat, 0 = black line, grey markers in between,
blurred by the sensor's spot so a reading near an edge is the mix a real sensor sees.
Rendered once per (course, barcode layout) and shared by every simulator instance;
the drawn lines and markers are also kept on disk between runs
(:mod:`etrobo_dsl.sim.raster_cache`), so a new process does not draw them again.
Drawing and blurring use numpy; a course without barcodes read from that cache needs
none (its pixels stay the ``bytes`` read, and a lookup is plain indexing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Union

from etrobo_dsl.sim import raster_cache
from etrobo_dsl.sim.course import Course
from etrobo_dsl.sim.geometry import LinePath

if TYPE_CHECKING:
    import numpy as np

#: an image: drawn (a numpy array) or read from the disk cache (its pixels, row by row)
Image = Union["np.ndarray", bytes]

PIXEL_MM = 2.0
WHITE, GREY, BLACK = 255, 128, 0  # assumption: grey markers reflect half way
#: elements per batch of the drawing and blurring temporaries (memory stays near the
#: raster's own size: docs/courses.md, "Limits")
_BATCH = 1 << 20


@dataclass(frozen=True)
class Raster:
    """Reflectance map: ``data[iy * width + ix]`` is the pixel at (ix, iy), 0..255."""

    data: bytes
    width: int
    height: int
    pixel_mm: float
    #: where the drawn course came from: "drawn" (and not stored), "drawn, cached"
    #: (stored for the next process), "disk cache", or "memory" (this process drew it)
    origin: str = field(default="drawn", compare=False)

    def at(self, x_mm: float, y_mm: float) -> int:
        ix = int(x_mm / self.pixel_mm)
        iy = int(y_mm / self.pixel_mm)
        if 0 <= ix < self.width and 0 <= iy < self.height:
            return self.data[iy * self.width + ix]
        return WHITE

    def as_array(self) -> np.ndarray:
        import numpy as np

        return np.frombuffer(self.data, dtype=np.uint8).reshape(self.height, self.width)


_CACHE: dict[tuple[int, tuple[tuple[int, ...], ...], float], tuple[object, Raster]] = {}
_BASE: dict[tuple[int, float], tuple[object, "Image | None", Image, str]] = {}


def raster_for(course: Course, spot_mm: float) -> Raster:
    """The (cached) blurred reflectance raster of ``course`` for a sensor spot of ``spot_mm``.

    The lines and markers are rendered once per course; a new obstacle layout only
    repaints and re-blurs the barcode's neighbourhood (trials randomise the layout).
    """
    bits = tuple(course.barcode_bits(b) for b in course.barcodes)
    key = (id(course.line), bits, round(spot_mm, 3))
    hit = _CACHE.get(key)
    if hit is None:
        if len(_CACHE) >= 16:
            _CACHE.pop(next(iter(_CACHE)))
        hit = (course.line, render(course, spot_mm))  # keep the line alive: its id is the key
        _CACHE[key] = hit
        return hit[1]
    return replace(hit[1], origin="memory")


def _disc(radius_px: float) -> tuple[np.ndarray, np.ndarray]:
    import numpy as np

    r = int(math.ceil(radius_px))
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1]
    keep = dx * dx + dy * dy <= radius_px * radius_px + 0.25
    return dx[keep].ravel(), dy[keep].ravel()


def _stamp(img: np.ndarray, pts: np.ndarray, radius_mm: float, value: int) -> None:
    """Paint a disc of ``radius_mm`` at every point (points 1 mm apart → a solid stroke).

    The points go in batches, so the index arrays stay small whatever the line's length
    and width (every batch paints the same value: the order does not matter).
    """
    import numpy as np

    if len(pts) == 0:
        return
    dx, dy = _disc(radius_mm / PIXEL_MM)
    cx = np.rint(pts[:, 0] / PIXEL_MM - 0.5).astype(np.int64)
    cy = np.rint(pts[:, 1] / PIXEL_MM - 0.5).astype(np.int64)
    step = max(1, _BATCH // len(dx))
    for i in range(0, len(cx), step):
        ix = (cx[i:i + step, None] + dx[None, :]).ravel()
        iy = (cy[i:i + step, None] + dy[None, :]).ravel()
        ok = (ix >= 0) & (ix < img.shape[1]) & (iy >= 0) & (iy < img.shape[0])
        img[iy[ok], ix[ok]] = value


def _fill_rect(img: np.ndarray, corners: tuple[tuple[float, float], ...], value: int) -> None:
    """Fill a convex quadrilateral (course frame corners) by testing pixel centres."""
    import numpy as np

    xs = [c[0] for c in corners]
    ys = [c[1] for c in corners]
    x0 = max(0, int(min(xs) / PIXEL_MM))
    x1 = min(img.shape[1], int(max(xs) / PIXEL_MM) + 2)
    y0 = max(0, int(min(ys) / PIXEL_MM))
    y1 = min(img.shape[0], int(max(ys) / PIXEL_MM) + 2)
    if x0 >= x1 or y0 >= y1:
        return
    gy, gx = np.mgrid[y0:y1, x0:x1]
    px = (gx + 0.5) * PIXEL_MM
    py = (gy + 0.5) * PIXEL_MM
    inside = np.ones(px.shape, dtype=bool)
    n = len(corners)
    area = sum(corners[i][0] * corners[(i + 1) % n][1] - corners[(i + 1) % n][0] * corners[i][1]
               for i in range(n))
    sign = 1.0 if area > 0 else -1.0
    for i in range(n):
        (ax, ay), (bx, by) = corners[i], corners[(i + 1) % n]
        inside &= sign * ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) >= 0
    img[y0:y1, x0:x1][inside] = value


def _box_blur(img: np.ndarray, k: int) -> np.ndarray:
    """Two passes of a k-pixel box filter along each axis (close to a Gaussian).

    Each pass runs over strips of columns (rows), in place: every column's sums are
    independent of its neighbours', so the result is the same as one pass over the
    whole image, and the temporaries stay the size of a strip, not of the mat.
    """
    import numpy as np

    if k <= 1:
        return img
    out = img.astype(np.float32)
    for axis in (0, 1):
        across = out.shape[1 - axis]
        step = max(1, _BATCH // max(1, out.shape[axis] + k))
        for _ in range(2):
            pad = [(0, 0), (0, 0)]
            pad[axis] = (k // 2 + 1, k - k // 2 - 1)
            for j in range(0, across, step):
                part = out[:, j:j + step] if axis == 0 else out[j:j + step, :]
                c = np.cumsum(np.pad(part, pad, mode="edge"), axis=axis, dtype=np.float64)
                if axis == 0:
                    part[...] = (c[k:, :] - c[:-k, :]) / k
                else:
                    part[...] = (c[:, k:] - c[:, :-k]) / k
    return out


def _to_u8(blurred: np.ndarray) -> np.ndarray:
    """Round and clip a blurred image to bytes, in place (no full-size temporaries)."""
    import numpy as np

    if blurred.dtype == np.uint8:
        return blurred.copy()
    np.rint(blurred, out=blurred)
    np.clip(blurred, 0, 255, out=blurred)
    return blurred.astype(np.uint8)


def _path_key(path: LinePath) -> tuple[object, ...]:
    p = path.start
    return ((p.x_mm, p.y_mm, p.heading_deg), path.width_mm,
            tuple((q.kind, q.length_mm, q.curvature, q.shift_mm) for q in path.pieces))


def disk_key(course: Course, spot_mm: float) -> str:
    """The on-disk cache key of the drawn course: everything :func:`draw_base` reads."""
    return raster_cache.key(("base", PIXEL_MM, (WHITE, GREY, BLACK), round(spot_mm, 3),
                             _kernel(spot_mm), tuple(course.mat_mm), _path_key(course.line),
                             tuple(_path_key(m) for m in course.marks), tuple(course.markers)))


def draw_base(course: Course, spot_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """Draw the lines and grey markers (no barcodes) and blur them by the spot."""
    import numpy as np

    w = int(math.ceil(course.mat_mm[0] / PIXEL_MM))
    h = int(math.ceil(course.mat_mm[1] / PIXEL_MM))
    img = np.full((h, w), WHITE, dtype=np.uint8)
    for path in (course.line, *course.marks):
        pts, _ = path.samples(1.0)
        _stamp(img, pts, path.width_mm / 2, BLACK)
    pts, ss = course.line.samples(1.0)
    for s0, length in course.markers:
        sel = pts[(ss >= s0) & (ss <= s0 + length)]
        _stamp(img, sel, course.line.width_mm, GREY)  # assumption: marker twice the line width
    blurred = _to_u8(_box_blur(img, _kernel(spot_mm)))
    return img, blurred


def _shape(course: Course) -> tuple[int, int]:
    """(rows, columns) of the course's images."""
    return (int(math.ceil(course.mat_mm[1] / PIXEL_MM)), int(math.ceil(course.mat_mm[0] / PIXEL_MM)))


def _array(image: Image, shape: tuple[int, int]) -> np.ndarray:
    """``image`` as a numpy array (a read-only view of pixels read from the disk cache)."""
    import numpy as np

    if isinstance(image, bytes):
        return np.frombuffer(image, dtype=np.uint8).reshape(shape)
    return image


def _base(course: Course, spot_mm: float) -> tuple[np.ndarray, np.ndarray]:
    """Unblurred and blurred images of the lines and grey markers (cached)."""
    img, blurred, _origin = _base_origin(course, spot_mm)
    assert img is not None  # asked for
    return _array(img, _shape(course)), _array(blurred, _shape(course))


def _pixels(image: Image) -> bytes:
    """The image's pixels as ``bytes``: read from the disk cache they already are."""
    return image if isinstance(image, bytes) else image.tobytes()


def _base_origin(course: Course, spot_mm: float, need_img: bool = True
                 ) -> tuple[Image | None, Image, str]:
    """Unblurred and blurred images of the lines and grey markers, and where they came
    from (cached per course in memory, and on disk between processes). Without
    ``need_img`` the unblurred image may be ``None`` (not read from the disk cache).
    Read from the disk cache they are ``bytes`` (no numpy), drawn numpy arrays."""
    key = (id(course.line), round(spot_mm, 3))
    hit = _BASE.get(key)
    if hit is not None and (hit[1] is not None or not need_img):
        return hit[1], hit[2], "memory"
    name = disk_key(course, spot_mm)
    loaded: tuple[Image | None, Image] | None = raster_cache.load(name, _shape(course), img=need_img)
    if loaded is not None:
        img, blurred = loaded
        origin = "disk cache"
    else:
        img, blurred = draw_base(course, spot_mm)
        origin = "drawn, cached" if raster_cache.save(name, img, blurred) else "drawn"
    if len(_BASE) >= 8:
        _BASE.pop(next(iter(_BASE)))
    _BASE[key] = (course.line, img, blurred, origin)
    return img, blurred, origin


def _kernel(spot_mm: float) -> int:
    return max(1, int(round(spot_mm / PIXEL_MM)))


#: a re-blurred barcode neighbourhood: (first row, first column, rows, columns, pixels)
Patch = tuple[int, int, int, int, bytes]


def _patch_key(course: Course, spot_mm: float) -> str:
    """The disk cache key of the course's barcode patches: the drawn course's key and
    every barcode's place, size and bits (the layout it encodes)."""
    return raster_cache.key(("barcodes", disk_key(course, spot_mm), tuple(
        ((bc.frame.x_mm, bc.frame.y_mm, bc.frame.heading_deg), bc.bit_mm, bc.width_mm,
         course.barcode_bits(bc)) for bc in course.barcodes)))


def _paste(pixels: bytes, width: int, patches: list[Patch]) -> bytes:
    """``pixels`` (rows of ``width``) with each patch pasted in, row by row."""
    out = bytearray(pixels)
    for y0, x0, rows, cols, data in patches:
        for r in range(rows):
            at = (y0 + r) * width + x0
            out[at:at + cols] = data[r * cols:(r + 1) * cols]
    return bytes(out)


def render(course: Course, spot_mm: float) -> Raster:
    """Paint the course (lines, marks, grey markers, barcodes) and blur it by the spot.

    A course with barcodes is the blurred lines and markers with each barcode's
    re-blurred neighbourhood pasted in; those patches are kept on disk too, per layout
    (:func:`etrobo_dsl.sim.raster_cache.load_patches`), so a warm run pastes them
    without numpy."""
    rows, cols = _shape(course)
    if not course.barcodes:
        _img, blurred, origin = _base_origin(course, spot_mm, need_img=False)
        return Raster(_pixels(blurred), cols, rows, PIXEL_MM, origin)
    name = _patch_key(course, spot_mm)
    patches = raster_cache.load_patches(name, (rows, cols))
    if patches is not None:
        _img, blurred, origin = _base_origin(course, spot_mm, need_img=False)
        return Raster(_paste(_pixels(blurred), cols, patches), cols, rows, PIXEL_MM, origin)
    base, blurred, origin = _base_origin(course, spot_mm, need_img=True)
    assert base is not None  # asked for: the barcodes are painted on it
    img = _array(base, (rows, cols)).copy()
    out = _array(blurred, (rows, cols)).copy()
    patches = []
    k = _kernel(spot_mm)
    for bc in course.barcodes:
        bits = course.barcode_bits(bc)
        f = bc.frame
        half = bc.width_mm / 2
        total = bc.bit_mm * len(bits)
        corners = (f.point(0, half), f.point(0, -half), f.point(total, -half), f.point(total, half))
        _fill_rect(img, corners, WHITE)
        for i, bit in enumerate(bits):
            if bit:
                a, b = i * bc.bit_mm, (i + 1) * bc.bit_mm
                _fill_rect(img, (f.point(a, half), f.point(a, -half), f.point(b, -half), f.point(b, half)),
                           BLACK)
        # re-blur a window around the barcode (margin = two kernel widths) and paste its core
        xs = [c[0] / PIXEL_MM for c in corners]
        ys = [c[1] / PIXEL_MM for c in corners]
        m = 3 * k
        x0, x1 = max(0, int(min(xs)) - 2 * m), min(img.shape[1], int(max(xs)) + 2 * m + 1)
        y0, y1 = max(0, int(min(ys)) - 2 * m), min(img.shape[0], int(max(ys)) + 2 * m + 1)
        if x0 >= x1 or y0 >= y1:
            continue  # the barcode lies off the mat: nothing of it to see
        win = _to_u8(_box_blur(img[y0:y1, x0:x1], k))
        cx0, cy0 = (m if x0 > 0 else 0), (m if y0 > 0 else 0)
        cx1 = win.shape[1] - (m if x1 < img.shape[1] else 0)
        cy1 = win.shape[0] - (m if y1 < img.shape[0] else 0)
        core = win[cy0:cy1, cx0:cx1]
        out[y0 + cy0:y0 + cy1, x0 + cx0:x0 + cx1] = core
        patches.append((y0 + cy0, x0 + cx0, core.shape[0], core.shape[1], core.tobytes()))
    raster_cache.save_patches(name, patches)
    return Raster(out.tobytes(), img.shape[1], img.shape[0], PIXEL_MM, origin)
