"""Seeded run conditions: what trials randomise, each switchable on its own.

Every value is drawn from one ``random.Random(seed)`` in a fixed order whether or not
its key is enabled, so switching one key on never changes the values of another. The
ranges are assumptions (docs/facts.md gives the battery range and the train's speed range).
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from typing import Iterable

from etrobo_dsl.errors import UsageError

RANDOMIZE_KEYS: tuple[str, ...] = ("battery", "light", "noise", "motor", "pose", "train", "layout")


@dataclass(frozen=True)
class Conditions:
    """The conditions of one run."""

    battery_v: float = 9.0          # docs/facts.md: 9.0 V new .. 7.2 V worn; nominal runs use new batteries
    ambient_raw: float = 0.0        # added light lowers the raw value (NXT: darker = larger)
    contrast: float = 1.0           # scale of the black/white span
    noise_raw: float = 1.5          # light noise std-dev (robot profile)
    flicker_raw: float = 0.0        # 100 Hz mains flicker amplitude (off unless randomised)
    gain_left: float = 1.0          # motor-to-motor variation
    gain_right: float = 1.0
    start_ahead_mm: float = 0.0     # start pose offset from the course's start
    start_left_mm: float = 0.0
    start_heading_deg: float = 0.0
    train_speed_mm_s: float | None = None   # None: the course's nominal value
    train_phase_mm: float | None = None
    layout: tuple[int, ...] | None = None   # None: the course's layout


def parse_keys(randomize: str | Iterable[str] | None) -> frozenset[str]:
    """``"all"``, a comma-separated string, or an iterable of keys → the enabled set."""
    if randomize is None or randomize == ():
        return frozenset()
    if isinstance(randomize, str):
        if randomize.strip() == "all":
            return frozenset(RANDOMIZE_KEYS)
        items = [k.strip() for k in randomize.split(",") if k.strip()]
    else:
        items = list(randomize)
    if "all" in items:
        return frozenset(RANDOMIZE_KEYS)
    bad = [k for k in items if k not in RANDOMIZE_KEYS]
    if bad:
        raise UsageError(f"unknown randomize key(s) {', '.join(map(repr, bad))}",
                         hint=f"known: {', '.join(RANDOMIZE_KEYS)} or 'all'")
    return frozenset(items)


def draw(seed: int, keys: frozenset[str], noise_raw: float, battery: tuple[float, float],
         train_range: tuple[float, float] | None, perimeter_mm: float, grid_size: int) -> Conditions:
    """Draw the conditions of run ``seed`` with the keys in ``keys`` randomised."""
    rng = random.Random(seed)
    battery_v = rng.uniform(battery[1], battery[0])
    ambient = rng.uniform(-12.0, 12.0)
    contrast = rng.uniform(0.8, 1.15)
    noise = noise_raw * rng.uniform(0.7, 2.0)
    flicker = rng.uniform(0.0, 3.0)
    gl, gr = rng.gauss(1.0, 0.02), rng.gauss(1.0, 0.02)
    ahead, left, head = rng.uniform(-10, 10), rng.uniform(-5, 5), rng.uniform(-2.0, 2.0)
    t_speed = rng.uniform(*train_range) if train_range else None
    t_phase = rng.uniform(0.0, perimeter_mm) if perimeter_mm > 0 else None
    layout = tuple(rng.randrange(grid_size) for _ in range(grid_size)) if grid_size else None
    c = Conditions()
    return Conditions(
        battery_v=battery_v if "battery" in keys else battery[0],
        ambient_raw=ambient if "light" in keys else c.ambient_raw,
        contrast=contrast if "light" in keys else c.contrast,
        noise_raw=noise if "noise" in keys else noise_raw,
        flicker_raw=flicker if "noise" in keys else 0.0,
        gain_left=gl if "motor" in keys else 1.0,
        gain_right=gr if "motor" in keys else 1.0,
        start_ahead_mm=ahead if "pose" in keys else 0.0,
        start_left_mm=left if "pose" in keys else 0.0,
        start_heading_deg=head if "pose" in keys else 0.0,
        train_speed_mm_s=t_speed if "train" in keys else None,
        train_phase_mm=t_phase if "train" in keys else None,
        layout=layout if "layout" in keys else None,
    )
