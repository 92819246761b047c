"""Light normalisation and threshold from calibration (REQ03-01..04).

The sensor's raw scale is the robot's own: on the NXT darker = larger (black 591,
white 542 in a sample program, docs/facts.md), elsewhere brighter = larger. Dividing by
``white - black`` handles either sign: the result is always 0 on black, 1 on white.
"""

from __future__ import annotations

from etrobo_dsl.errors import DeviceError


def check_calibration(black_raw: float, white_raw: float) -> None:
    """Refuse a calibration with no contrast (the normalisation would divide by 0)."""
    if black_raw == white_raw:
        raise DeviceError(
            f"calibration has no contrast: black and white both read {black_raw:g}",
            hint="sample the light sensor over the line and over the white mat again")


def normalise(raw: float, black_raw: float, white_raw: float) -> float:
    """REQ03-03: (raw - black) / (white - black); 0 = black, 1 = white (not clamped)."""
    return (raw - black_raw) / (white_raw - black_raw)


def threshold_raw(black_raw: float, white_raw: float, fraction: float) -> float:
    """REQ03-04: the raw value that lies ``fraction`` (0..1) of the span above black."""
    return black_raw + fraction * (white_raw - black_raw)


class Normaliser:
    """Precomputed normalisation for the hot loop: one multiply-add per reading."""

    __slots__ = ("black_raw", "white_raw", "_scale")

    def __init__(self, black_raw: float, white_raw: float) -> None:
        check_calibration(black_raw, white_raw)
        self.black_raw = float(black_raw)
        self.white_raw = float(white_raw)
        self._scale = 1.0 / (self.white_raw - self.black_raw)

    def __call__(self, raw: float) -> float:
        return (raw - self.black_raw) * self._scale
