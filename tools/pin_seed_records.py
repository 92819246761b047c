"""Write or check the pinned records of the seed strategies.

    python tools/pin_seed_records.py            # compare with the pinned file, exit 1 on a difference
    python tools/pin_seed_records.py --write    # re-pin (say why in the commit message)

A record is the whole ``sim --json --events`` object of one run minus its wall-clock
timings: every event with its time, every section time, the score. The runs are each
seed strategy on its course at seed 0 under nominal conditions and at two seeds with
every randomization on. ``tests/strategies/test_seed_records.py`` checks them, so a
speed-up that changes the model, or a fix that changes a run, shows up as a failure.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
PINNED = ROOT / "tests" / "strategies" / "data" / "seed_records.json"
WALL_KEYS = ("wall_time_s", "setup_s", "course_s", "run_wall_s", "raster", "path")
#: (strategy file, seed, randomize): nominal, then two fully randomized runs
RUNS = [(name, seed, rand) for name in ("r_course.etr", "l_course.etr")
        for seed, rand in ((0, ""), (1, "all"), (2, "all"))]


#: an absolute path to a seed strategy inside a record ("where" of events and sections)
_SEED_PATH = re.compile(r"[^\s:]*/(strategies/[^/\s:]+\.etr)")


def portable(value: Any) -> Any:
    """``value`` with every absolute path to a seed strategy made relative to the checkout,
    so that a record compares equal in any clone or worktree."""
    if isinstance(value, str):
        return _SEED_PATH.sub(r"\1", value)
    if isinstance(value, list):
        return [portable(v) for v in value]
    if isinstance(value, dict):
        return {k: portable(v) for k, v in value.items()}
    return value


def record(strategy: str, seed: int, randomize: str) -> dict[str, Any]:
    """One run, from the repository root with a relative path: the source locations in
    the events then read ``strategies/r_course.etr:152`` in every checkout."""
    from etrobo_dsl.simulate import simulate

    here = os.getcwd()
    os.chdir(ROOT)
    try:
        out = simulate(f"strategies/{strategy}", seed=seed, randomize=randomize or (), events=True)
    finally:
        os.chdir(here)
    return portable({k: v for k, v in out.items() if k not in WALL_KEYS})


def key(strategy: str, seed: int, randomize: str) -> str:
    return f"{strategy} seed={seed} randomize={randomize or 'none'}"


def records() -> dict[str, Any]:
    # through JSON, so that tuples and lists compare as the pinned file holds them
    return json.loads(json.dumps({key(*run): record(*run) for run in RUNS}))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="re-pin the records")
    args = ap.parse_args(argv)
    now = records()
    if args.write:
        PINNED.write_text(json.dumps(now, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        print(f"pinned {len(now)} runs in {PINNED.relative_to(ROOT)}")
        return 0
    pinned = portable(json.loads(PINNED.read_text(encoding="utf-8")))
    bad = [k for k in sorted(set(now) | set(pinned)) if now.get(k) != pinned.get(k)]
    for k in bad:
        print(f"differs: {k}")
    print("all records as pinned" if not bad else f"{len(bad)} of {len(now)} runs differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
