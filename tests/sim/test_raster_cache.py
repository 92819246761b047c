"""The course rasters kept on disk between runs (etrobo_dsl.sim.raster_cache)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from etrobo_dsl.sim import raster as R
from etrobo_dsl.sim import raster_cache
from etrobo_dsl.sim.course import Course, load_course
from etrobo_dsl.sim.geometry import LinePath, Piece


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty cache folder of this test's own, and an empty in-memory cache (as in a
    new process)."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    monkeypatch.setattr(R, "_BASE", {})
    monkeypatch.setattr(R, "_CACHE", {})
    return tmp_path / "etrobo-dsl" / "rasters"


def _new_process() -> None:
    R._BASE.clear()
    R._CACHE.clear()


def _files(folder: Path) -> list[Path]:
    return sorted(folder.glob("*.npz"))


@pytest.mark.parametrize("name", ["oval", "barcode"])
def test_cached_raster_is_bit_identical_to_a_fresh_one(cache: Path, name: str) -> None:
    course = load_course(name)
    first = R.raster_for(course, 8.0)
    assert first.origin == "drawn, cached"
    assert len(_files(cache)) == 1
    assert R.raster_for(course, 8.0).origin == "memory"
    _new_process()
    again = R.raster_for(course, 8.0)
    assert again.origin == "disk cache"
    fresh_img, fresh_blurred = R.draw_base(course, 8.0)
    assert again.data == first.data
    assert (again.width, again.height) == (first.width, first.height)
    img, blurred = R._base(course, 8.0)
    assert np.array_equal(img, fresh_img) and np.array_equal(blurred, fresh_blurred)
    assert img.dtype == np.uint8 and blurred.dtype == np.uint8


def test_the_barcode_layout_is_painted_over_the_cached_course(cache: Path) -> None:
    from dataclasses import replace

    course = load_course("barcode")
    R.raster_for(course, 8.0)
    _new_process()
    other = replace(course, barcodes=tuple(replace(b, layout=(3, 2, 1, 0)) for b in course.barcodes))
    from_disk = R.raster_for(other, 8.0)
    assert from_disk.origin == "disk cache"
    _new_process()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ETROBO_DSL_NO_CACHE", "1")
        fresh = R.raster_for(other, 8.0)
    assert fresh.origin == "drawn"
    assert from_disk.data == fresh.data
    assert from_disk.data != R.raster_for(course, 8.0).data  # the layout does show


def _shifted(course: Course, dx: float) -> Course:
    from dataclasses import replace

    line = course.line
    start = replace(line.start, x_mm=line.start.x_mm + dx)
    return replace(course, line=LinePath(line.name, start, line.pieces, line.width_mm))


def test_the_key_follows_the_course_and_the_spot() -> None:
    course = load_course("oval")
    base = R.disk_key(course, 8.0)
    assert R.disk_key(load_course("oval"), 8.0) == base  # the same content, a new object
    assert R.disk_key(_shifted(course, 1.0), 8.0) != base
    assert R.disk_key(_shifted(course, 1e-9), 8.0) != base  # exact, not rounded
    line = course.line
    longer = LinePath(line.name, line.start, (*line.pieces, Piece("straight", 10.0)), line.width_mm)
    from dataclasses import replace

    assert R.disk_key(replace(course, line=longer), 8.0) != base
    assert R.disk_key(replace(course, markers=((100.0, 40.0),)), 8.0) != base
    assert R.disk_key(replace(course, mat_mm=(course.mat_mm[0] + 2, course.mat_mm[1])), 8.0) != base
    assert R.disk_key(course, 12.0) != base
    assert R.disk_key(load_course("R"), 8.0) != base


def test_a_changed_course_is_drawn_not_read_from_the_old_file(cache: Path) -> None:
    course = load_course("oval")
    R.raster_for(course, 8.0)
    _new_process()
    moved = _shifted(course, 40.0)
    r = R.raster_for(moved, 8.0)
    assert r.origin == "drawn, cached"
    assert len(_files(cache)) == 2
    assert r.data == R.Raster(R.draw_base(moved, 8.0)[1].tobytes(), r.width, r.height, R.PIXEL_MM).data


@pytest.mark.parametrize("damage", [b"", b"not a zip at all", b"PK\x03\x04truncated"])
def test_a_corrupt_cache_file_is_drawn_again(cache: Path, damage: bytes) -> None:
    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    path.write_bytes(damage)
    _new_process()
    again = R.raster_for(course, 8.0)
    assert again.origin == "drawn, cached"
    assert again.data == good
    _new_process()
    assert R.raster_for(course, 8.0).origin == "disk cache"  # the rewritten file is good


def test_a_cache_file_of_the_wrong_shape_or_type_is_ignored(cache: Path) -> None:
    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    img, blurred = R._base(course, 8.0)
    for bad in (blurred[:-1], blurred.astype(np.int16)):
        np.savez(path, img=img, blurred=bad)
        _new_process()
        again = R.raster_for(course, 8.0)
        assert again.origin == "drawn, cached" and again.data == good


def test_a_pickled_cache_file_is_not_unpickled(cache: Path) -> None:
    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    np.savez(path, img=np.array([object()], dtype=object), blurred=np.array([1], dtype=object))
    _new_process()
    assert R.raster_for(course, 8.0).data == good


def test_caching_can_be_turned_off(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ETROBO_DSL_NO_CACHE", "1")
    assert raster_cache.cache_dir() is None
    r = R.raster_for(load_course("oval"), 8.0)
    assert r.origin == "drawn"
    assert not cache.exists()


def test_no_temporary_files_are_left_behind(cache: Path) -> None:
    R.raster_for(load_course("oval"), 8.0)
    assert [p.suffix for p in cache.iterdir()] == [".npz"]


def test_an_unwritable_cache_folder_means_no_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # a file where the folder would go
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    monkeypatch.setattr(R, "_BASE", {})
    monkeypatch.setattr(R, "_CACHE", {})
    assert raster_cache.cache_dir() is None
    assert R.raster_for(load_course("oval"), 8.0).origin == "drawn"


def test_a_damaged_byte_inside_the_file_is_caught(cache: Path) -> None:
    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    raw = bytearray(path.read_bytes())
    for at in range(100, len(raw) - 100, max(1, len(raw) // 7)):  # headers, data, directory
        damaged = raw.copy()
        damaged[at] ^= 0xFF
        path.write_bytes(bytes(damaged))
        _new_process()
        assert R.raster_for(course, 8.0).data == good, at


def test_writers_racing_for_one_file_leave_a_good_one(cache: Path) -> None:
    import threading

    course = load_course("oval")
    img, blurred = R.draw_base(course, 8.0)
    name = R.disk_key(course, 8.0)
    results: list[bool] = []
    workers = [threading.Thread(target=lambda: results.append(raster_cache.save(name, img, blurred)))
               for _ in range(6)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    assert results == [True] * 6
    loaded = raster_cache.load(name, img.shape)
    assert loaded is not None
    assert loaded[0] == img.tobytes() and loaded[1] == blurred.tobytes()  # pixels as bytes
    assert [p.suffix for p in cache.iterdir()] == [".npz"]


def test_a_course_without_barcodes_reads_only_the_blurred_image(cache: Path) -> None:
    course = load_course("oval")  # no barcodes: the unblurred image is never repainted
    assert not course.barcodes
    drawn = R.raster_for(course, 8.0)
    _new_process()
    again = R.raster_for(course, 8.0)
    assert again.origin == "disk cache" and again.data == drawn.data
    assert R._BASE[next(iter(R._BASE))][1] is None  # not decompressed
    img, blurred = R._base(course, 8.0)  # asked for: read then (and checked as ever)
    assert np.array_equal(img, R.draw_base(course, 8.0)[0]) and blurred.tobytes() == drawn.data
    name = R.disk_key(course, 8.0)
    path = _files(cache)[0]
    damaged = bytearray(path.read_bytes())
    damaged[len(damaged) // 3] ^= 0xFF  # inside the blurred image's pixels (stored as they are)
    path.write_bytes(bytes(damaged))
    assert raster_cache.load(name, img.shape, img=False) is None  # refused: never wrong pixels


# -- hostile cache files: nothing read back is trusted ------------------------------


def _npy_header(shape: tuple[int, ...]) -> bytes:
    import io

    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(buf, {"descr": "|u1", "fortran_order": False, "shape": shape})
    return buf.getvalue()


def _hostile(path: Path, kind: str, img: np.ndarray, blurred: np.ndarray) -> None:
    import zipfile

    if kind == "all-black":  # the right shape and type, wrong pixels: no record of them
        np.savez_compressed(path, img=np.zeros_like(img), blurred=np.zeros_like(blurred))
        return
    if kind == "all-black-with-record":  # the good file's own record over black pixels
        with zipfile.ZipFile(path) as z:
            record = z.read("check.json")
        np.savez_compressed(path, img=np.zeros_like(img), blurred=np.zeros_like(blurred))
        with zipfile.ZipFile(path, "a") as z:
            z.writestr("check.json", record)
        return
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as z:
        if kind == "claims-1e12":  # a header claiming 10^12 pixels, over a few bytes
            z.writestr("img.npy", _npy_header((1_000_000, 1_000_000)) + b"\0" * 64)
            z.writestr("blurred.npy", _npy_header((1_000_000, 1_000_000)) + b"\0" * 64)
        elif kind == "zip-bomb":  # 300 MB of zeros packed into a few hundred KB
            with z.open("img.npy", "w", force_zip64=True) as fh:
                fh.write(_npy_header((1, 300 << 20)))
                chunk = b"\0" * (1 << 20)
                for _ in range(300):
                    fh.write(chunk)
            z.writestr("blurred.npy", _npy_header(blurred.shape) + blurred.tobytes())
    with zipfile.ZipFile(path, "a") as z:
        if kind in ("claims-1e12", "zip-bomb"):
            z.writestr("check.json", b"{}")


@pytest.mark.parametrize("kind", ["all-black", "all-black-with-record", "claims-1e12", "zip-bomb"])
def test_a_hostile_cache_file_is_drawn_again_within_bounded_memory(cache: Path, kind: str) -> None:
    import tracemalloc

    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    img, blurred = R._base(course, 8.0)
    _hostile(path, kind, img, blurred)
    _new_process()
    tracemalloc.start()
    try:
        assert raster_cache.load(R.disk_key(course, 8.0), img.shape) is None
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 4 * img.nbytes + (8 << 20), peak  # never the claimed size
    again = R.raster_for(course, 8.0)
    assert again.origin == "drawn, cached" and again.data == good
    _new_process()
    assert R.raster_for(course, 8.0).origin == "disk cache"  # the rewritten file is good


def test_a_fifo_in_the_cache_is_not_read(cache: Path) -> None:
    import os

    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    shape = R._base(course, 8.0)[0].shape
    (path,) = _files(cache)
    path.unlink()
    os.mkfifo(path)  # opening it for reading would block forever
    _new_process()
    assert raster_cache.load(R.disk_key(course, 8.0), shape) is None
    _new_process()
    assert R.raster_for(course, 8.0).data == good


def test_a_read_only_cache_is_used(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    course = load_course("oval")
    R.raster_for(course, 8.0)
    _new_process()
    real_access = os.access
    # root writes anywhere: the folder is made "read-only" the way the code asks
    monkeypatch.setattr(os, "access", lambda p, mode: False if mode & os.W_OK else real_access(p, mode))
    assert R.raster_for(course, 8.0).origin == "disk cache"


# -- barcode patches: a course with barcodes is pasted from the disk cache -------------


def test_barcode_patches_are_pasted_without_drawing(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    course = load_course("barcode")
    drawn = R.raster_for(course, 8.0)
    assert len(list(cache.glob("*.patch"))) == 1
    _new_process()

    def refuse(*args: object) -> None:
        raise AssertionError("blurred again, not read")

    monkeypatch.setattr(R, "_box_blur", refuse)
    again = R.raster_for(course, 8.0)
    assert again.origin == "disk cache" and again.data == drawn.data
    assert R._BASE[next(iter(R._BASE))][1] is None  # the unblurred image: not even read


def test_a_damaged_or_out_of_bounds_patch_is_drawn_again(cache: Path) -> None:
    course = load_course("barcode")
    drawn = R.raster_for(course, 8.0)
    path = next(cache.glob("*.patch"))
    raw = bytearray(path.read_bytes())
    raw[-5] ^= 0x10
    path.write_bytes(bytes(raw))
    _new_process()
    assert R.raster_for(course, 8.0).data == drawn.data
    assert path.read_bytes() != bytes(raw)  # rewritten
    name = R._patch_key(course, 8.0)
    shape = R._shape(course)
    # checksums right, rectangles wrong: outside the image, or not every byte accounted for
    for patches in ([(shape[0] - 1, 0, 2, 1, b"\0\0")], [(0, 0, 1, 2, b"\0\0\0")]):
        assert raster_cache.save_patches(name, patches)
        assert raster_cache.load_patches(name, shape) is None
        _new_process()
        assert R.raster_for(course, 8.0).data == drawn.data


def test_patch_files_are_bounded(cache: Path) -> None:
    import os

    for i in range(raster_cache.MAX_PATCH_FILES + 3):
        assert raster_cache.save_patches(f"{i:032x}", [(0, 0, 1, 1, b"\xff")])
        os.utime(cache / f"{i:032x}.patch", (1000 + i, 1000 + i))  # distinct ages
    kept = sorted(p.stem for p in cache.glob("*.patch"))
    assert len(kept) == raster_cache.MAX_PATCH_FILES
    assert f"{0:032x}" not in kept  # the oldest went first


@pytest.mark.parametrize("header", [
    {"descr": "|i1", "fortran_order": False},  # another type of the same size
    {"descr": "|u1", "fortran_order": True},  # the same bytes read column by column
    {"descr": "|u1", "fortran_order": False, "transposed": True},  # width and height swapped
])
def test_an_image_header_not_the_expected_one_is_refused(cache: Path, header: dict[str, object]) -> None:
    import io
    import zipfile

    course = load_course("oval")
    good = R.raster_for(course, 8.0).data
    (path,) = _files(cache)
    img, blurred = R._base(course, 8.0)
    shape = img.shape[::-1] if header.pop("transposed", False) else img.shape
    name = R.disk_key(course, 8.0)
    with zipfile.ZipFile(path, "w") as z:  # a record that matches these very members
        for member, image in (("img.npy", img), ("blurred.npy", blurred)):
            buf = io.BytesIO()
            np.lib.format.write_array_header_1_0(buf, {**header, "shape": shape})
            z.writestr(member, buf.getvalue() + image.tobytes())
        z.writestr("check.json", raster_cache._check(name, img.shape, z))
    assert raster_cache.load(name, img.shape) is None
    _new_process()
    assert R.raster_for(course, 8.0).data == good
