"""Barcode decoding (REQ01-05, seed element technology).

The barcode is a start bit, ``n`` data bits and a stop bit, ``bit_length`` mm each
(30 mm, docs/facts.md); white = 0, black = 1. Each bit is decided by the median of the
light samples taken inside it (the seed samples at every encoder degree, about 43
per bit), which stays right while the position error is under half a bit (15 mm).
The 8 data bits are 4 pairs: column j's obstacle row = 2 b[2j] + b[2j+1].

Before deciding, :func:`phase_offset` re-aligns the bit grid on the black/white
crossings the samples show (every one lies on a bit boundary): an error in the
assumed start position below half a bit is then removed rather than merely tolerated,
so a small odometry bias does not eat into the seed's 15 mm margin.
"""

from __future__ import annotations

from typing import Sequence


def median(values: Sequence[float]) -> float:
    """:func:`statistics.median`, imported when a code is read: statistics brings
    fractions and decimal with it, which every other run would import for nothing."""
    from statistics import median as _median

    return _median(values)


def decide_bits(positions_mm: Sequence[float], lights: Sequence[float], n_data: int,
                bit_length_mm: float, threshold: float) -> tuple[int, ...]:
    """Data bits from samples at ``positions_mm`` (0 = the start bit's leading edge).

    Bit k (k = 0 start, 1..n data, n + 1 stop) spans [k L, (k + 1) L); the start and
    stop bits are skipped. A bit with no sample reads 0 (white).
    """
    groups: list[list[float]] = [[] for _ in range(n_data)]
    for pos, light in zip(positions_mm, lights):
        k = int(pos // bit_length_mm) - 1  # index among the data bits
        if 0 <= k < n_data:
            groups[k].append(light)
    return tuple(1 if g and median(g) < threshold else 0 for g in groups)


def phase_offset(positions_mm: Sequence[float], lights: Sequence[float], n_data: int,
                 bit_length_mm: float, threshold: float) -> float:
    """Median distance of the light's threshold crossings from the nearest bit boundary.

    Crossings are interpolated between neighbouring samples and taken over the code
    (start bit to stop bit, plus half a bit each side). 0 when there is none (a code
    of all black bits).
    """
    lo, hi = -0.5 * bit_length_mm, (n_data + 2.5) * bit_length_mm
    offsets: list[float] = []
    for i in range(len(positions_mm) - 1):
        a, b = lights[i] - threshold, lights[i + 1] - threshold
        if a * b < 0.0:
            p = positions_mm[i] + (positions_mm[i + 1] - positions_mm[i]) * a / (a - b)
            if lo <= p <= hi:
                offsets.append(p - round(p / bit_length_mm) * bit_length_mm)
    return median(offsets) if offsets else 0.0


def decode(positions_mm: Sequence[float], lights: Sequence[float], n_data: int,
           bit_length_mm: float, threshold: float) -> tuple[int, ...]:
    """Data bits after re-aligning the bit grid (:func:`phase_offset`)."""
    off = phase_offset(positions_mm, lights, n_data, bit_length_mm, threshold)
    shifted = [p - off for p in positions_mm]
    return decide_bits(shifted, lights, n_data, bit_length_mm, threshold)


def layout_from_bits(bits: Sequence[int]) -> tuple[int, ...]:
    """Obstacle row of each column: row_j = 2 b[2j] + b[2j+1] (docs/facts.md)."""
    return tuple(2 * bits[2 * j] + bits[2 * j + 1] for j in range(len(bits) // 2))


def bits_from_layout(layout: Sequence[int]) -> tuple[int, ...]:
    """The inverse of :func:`layout_from_bits` (for tests and course generation)."""
    out: list[int] = []
    for row in layout:
        out += [row >> 1 & 1, row & 1]
    return tuple(out)
