"""Traces for the replay tests: synthetic ones of any length, and real simulator runs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from etrobo_dsl.tracefile import Trace, TraceRecorder

ROOT = Path(__file__).resolve().parents[2]


def synthetic_trace(ticks: int = 15_000, *, period_s: float = 0.004, seed: int = 0, fail_at: float | None = None,
                    offset_after: tuple[float, float] | None = None, extra_kind: str = "") -> Trace:
    """A run round a 1.5 m circle on course L's mat, with noisy channels, label changes
    every 5 s (sections and a machine's states) and their events. ``fail_at`` ends it
    with a fall there; ``offset_after=(t, mm)`` shifts the path sideways from ``t``."""
    rng = np.random.default_rng(seed)
    rec = TraceRecorder({"course": "L", "course_source": "L.yaml", "robot": "nxtrike", "seed": seed,
                         "period_s": period_s, "layout": [1, 3, 0, 2]})
    label = ""
    for i in range(ticks):
        t = i * period_s
        if fail_at is not None and t > fail_at:
            rec.mark(t, "fall", "front wheel fell off bridge", "sim")
            break
        block = int(t // 5)
        want = f"part_{block // 2}" if block % 2 == 0 else f"m_{block // 2}/st_{block}"
        if want != label:
            if block % 2 == 0:
                if block:
                    rec.mark(t, "item_end", f"part_{block // 2 - 1}", "x.etr:9:3")
                rec.mark(t, "section", f"part_{block // 2} section", f"x.etr:{10 + block}:3")
            else:
                rec.mark(t, "state", f"m_{block // 2}/st_{block}", f"x.etr:{100 + block}:3")
            rec.set_label(want)
            label = want
        a = t / 20.0 * 2 * math.pi
        r = 1500.0 + (offset_after[1] if offset_after and t >= offset_after[0] else 0.0)
        rec.row(t, 2500 + r * math.cos(a), 1800 + r * math.sin(a), math.degrees(a) + 90,
                560 + 20 * math.sin(7 * t) + rng.normal(0, 2), 255.0, 50 + rng.normal(0, 3),
                50 + rng.normal(0, 3), 5 * math.sin(t), 470.0)
        rec.extra("gyro_dps", 18.0 + rng.normal(0, 0.5))  # as the simulator records it
        if i % 250 == 0 and i:
            rec.mark(t, "gate", f"gate g{i // 250}", "sim")
        if extra_kind and i == ticks // 2:
            rec.mark(t, extra_kind, "something new </script><b>x</b>", "sim")
    if fail_at is None:
        rec.mark(rec.columns()["t_s"][-1], "run_end", "synthetic plan_complete", "")
    return rec.to_trace()


@pytest.fixture(scope="session")
def sim_traces(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Real runs of the seed L strategy: nominal, a randomized one that completes, and
    a randomized one that fails (trial 1 of ``trials -n 30``: a layout with no route, stalled
    against an obstacle until the time limit)."""
    from etrobo_dsl.sim import RANDOMIZE_KEYS
    from etrobo_dsl.simulate import simulate
    from etrobo_dsl.trials.spec import trial_seed

    folder = tmp_path_factory.mktemp("sim_traces")
    out = {}
    for name, seed, rand in (("nominal", 0, ()), ("good", trial_seed(0, 0), tuple(RANDOMIZE_KEYS)),
                             ("failed", trial_seed(0, 1), tuple(RANDOMIZE_KEYS))):
        path = folder / f"{name}.npz"
        simulate(ROOT / "strategies" / "l_course.etr", seed=seed, randomize=rand, trace_path=str(path))
        out[name] = path
    return out
