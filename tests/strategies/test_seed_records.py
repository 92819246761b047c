"""The seed strategies' records are pinned: every event, section time and score of
six runs (R and L, nominal and randomized). A speed-up must leave them bit-identical;
a fix that changes them on purpose re-pins with ``python tools/pin_seed_records.py
--write`` in the same commit and says why in the commit message."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("pymunk")

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("pin_seed_records", ROOT / "tools" / "pin_seed_records.py")
assert _spec and _spec.loader
pin = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pin)

PINNED: dict[str, Any] = pin.portable(json.loads(pin.PINNED.read_text(encoding="utf-8")))


@pytest.mark.parametrize("run", pin.RUNS, ids=[pin.key(*r) for r in pin.RUNS])
def test_seed_record_is_as_pinned(run: tuple[str, int, str]) -> None:
    now = json.loads(json.dumps(pin.record(*run)))
    want = PINNED[pin.key(*run)]
    for field in sorted(set(now) | set(want)):
        if field != "events":
            assert now.get(field) == want.get(field), field
    events_now, events_want = now["events"], want["events"]
    for i, (a, b) in enumerate(zip(events_now, events_want)):
        assert a == b, f"event {i} differs"
    assert len(events_now) == len(events_want)


def test_every_pinned_run_is_checked() -> None:
    assert sorted(PINNED) == sorted(pin.key(*r) for r in pin.RUNS)
