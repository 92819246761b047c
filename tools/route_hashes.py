"""Hash every route ``plan_route`` plans over a grid of its settings: 256 layouts x both
exits x without and with the L course's barcode board x four room settings (none,
400 mm left, right, both) x the ``nxtrike`` and ``ev3`` bodies, 8,192 routes.

    python tools/route_hashes.py --root ../main --out before.json   # another checkout's planner
    python tools/route_hashes.py --compare before.json               # this one's: what changed
    python tools/route_hashes.py --back-out 200 --compare before.json

Prints the count and one digest over all routes; ``--out`` writes each route's hash
(and whether it is a misread correction), ``--compare`` lists the routes whose hash
differs from such a file and whether the earlier one was a correction. Takes minutes.
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def hashes(back_out_mm: float) -> tuple[dict[str, str], str]:
    from etrobo_dsl.mechanisms.running.route import PlanRoute, plan_route
    from etrobo_dsl.mechanisms.sensing import robot_constants
    from etrobo_dsl.robot import load_robot

    out: dict[str, str] = {}
    total = hashlib.sha256()
    for robot in ("nxtrike", "ev3"):
        constants = robot_constants(load_robot(robot).data)
        for exit_side, (width, gap), (left, right) in itertools.product(
                ("right", "left"), ((0.0, 0.0), (300.0, 150.0)),
                ((0.0, 0.0), (400.0, 0.0), (0.0, 400.0), (400.0, 400.0))):
            act = PlanRoute({"layout": (1, 3, 0, 2), "exit_side": exit_side, "board_width": width,
                             "board_gap": gap, "room_left": left, "room_right": right,
                             "back_out": back_out_mm}, constants)
            for layout in itertools.product(range(4), repeat=4):
                extra = (back_out_mm,) if back_out_mm else ()  # a planner before back_out has none
                r = plan_route(layout, act.exit_side, act.overhang_mm, act.approach_mm, act.board,
                               act.rear_mm, *act.room_mm, *extra)
                text = repr((r.legs, r.lanes, r.layout, r.corrected, r.cell_mm)).encode()
                key = f"{robot} {exit_side} board {width:g}/{gap:g} room {left:g}/{right:g} {layout}"
                out[key] = hashlib.sha256(text).hexdigest()[:16] + (" corrected" if r.corrected else "")
                total.update(text)
    return out, total.hexdigest()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--back-out", type=float, default=0.0, help="plan_route's back_out, mm")
    ap.add_argument("--root", default=str(ROOT), help="the checkout whose planner to hash")
    ap.add_argument("--out", help="write each route's hash to this JSON file")
    ap.add_argument("--compare", help="list the routes whose hash differs from this JSON file")
    args = ap.parse_args()
    sys.path.insert(0, str(Path(args.root).resolve()))
    got, digest = hashes(args.back_out)
    from etrobo_dsl.fileio import write_text_atomic

    print(f"{len(got)} routes (back_out {args.back_out:g} mm): sha256 {digest}")
    if args.out:
        write_text_atomic(args.out, json.dumps(got, indent=0) + "\n", "route hashes")
    if args.compare:
        before = json.loads(Path(args.compare).read_text(encoding="utf-8"))
        changed = [k for k in got if before.get(k) != got[k]]
        routed = [k for k in changed if not str(before.get(k, "")).endswith("corrected")]
        print(f"  {len(got) - len(changed)} hash-equal, {len(changed)} differ, "
              f"{len(routed)} of them routed before")
        for k in changed:
            print(f"    {k}: {before.get(k)} -> {got[k]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
