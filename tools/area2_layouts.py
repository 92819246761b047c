"""Every obstacle layout of area II through ``plan_route``: which pass inside the grid,
which beside it, which have no route and why.

    python tools/area2_layouts.py                 # the L strategy's plan_route call
    python tools/area2_layouts.py --room-left 0   # without the mat beside the grid
    python tools/area2_layouts.py --back-out 0    # without the back-out manoeuvre
    python tools/area2_layouts.py --sim listed    # and simulate the L strategy on the
                                                  # layouts listed (or: --sim all)

The defaults are ``strategies/l_course.etr``'s call: the barcode board 300 mm wide,
its far end 150 mm before the grid, 400 mm of mat beside the grid's left side, a
back-out of up to 200 mm where no forward route exists, the robot ``nxtrike``. A layout with no route is explained from the search itself: the
last column some route gets past, and why every way past the next one is refused.
``--sim`` runs the strategy on each layout (the course's layout replaced), under
nominal conditions or, with ``--seeds N --randomize KEYS``, at seeds 0..N-1 with those
keys randomized (never the layout), on ``--workers`` processes, and prints area II's
and the parking's outcome.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from etrobo_dsl.mechanisms.running.route import (  # noqa: E402
    BEND_ANGLE_DEG, CELL_MM, EXIT_BEND_ANGLE_DEG, Board, PlanRoute, _Plan, plan_route)

LAYOUTS = list(itertools.product(range(4), repeat=4))
STRATEGY = ROOT / "strategies" / "l_course.etr"
COURSE = ROOT / "etrobo_dsl" / "data" / "courses" / "L.yaml"


def planner(args: argparse.Namespace) -> PlanRoute:
    from etrobo_dsl.mechanisms.sensing import robot_constants
    from etrobo_dsl.robot import load_robot

    call = {"layout": (1, 3, 0, 2), "board_width": args.board_width, "board_gap": args.board_gap,
            "room_left": args.room_left, "room_right": args.room_right, "back_out": args.back_out}
    return PlanRoute(call, robot_constants(load_robot(args.robot).data))


def _reasons(why: list[tuple[object, ...]], target: str) -> str:
    """The refusals ``_Plan.moves`` noted, grouped into a sentence each."""
    out: dict[str, None] = {}
    steps: dict[object, list[object]] = {}
    blocked: dict[object, list[object]] = {}
    for reason in why:
        kind = reason[0]
        if kind == "beside":
            out[f"passing {target}'s obstacle on its {reason[1]} needs mat beside the grid"] = None
        elif kind == "between":
            out[f"passing between the obstacles of columns {reason[1]} and {reason[2]}: "
                "closer than sqrt(5)"] = None
        elif kind == "blocked":
            what = "the board's side" if reason[2] is None else f"column {reason[2]}'s obstacle"
            blocked.setdefault(what, []).append(reason[1])
        elif kind == "side-step":
            steps.setdefault(reason[1], []).append(reason[2])
        else:
            out["the exit line is reached too late" if kind == "exit late"
                else "the exit line's end is blocked"] = None
    for what, lanes in blocked.items():
        out[f"straight on lane {', '.join(f'{v:g}' for v in dict.fromkeys(lanes))}: {what}"] = None
    for y, to in steps.items():
        out[f"side-steps {y:g} -> {', '.join(f'{v:g}' for v in dict.fromkeys(to))}: an obstacle, "
            "the board's side or the end of the mat declared beside the grid"] = None
    return "; ".join(out)


def why_not(layout: tuple[int, ...], act: PlanRoute, room: tuple[float, float] | None) -> str:
    """The last column some route gets past and why every way on is refused."""
    angle = EXIT_BEND_ANGLE_DEG if room is not None else BEND_ANGLE_DEG
    plan = _Plan(layout, act.overhang_mm / CELL_MM, act.approach_mm / CELL_MM, act.board,
                 act.rear_mm / CELL_MM, room, angle)
    exit_y = plan.n / 2.0 + (1.0 if act.exit_side == "right" else -1.0)
    level = {(plan.n / 2.0, round(-plan.approach, 6)): -plan.approach}
    for k in range(plan.n + 1):
        why: list[tuple[object, ...]] = []
        nxt: dict[tuple[float, float], float] = {}
        for (y, _), earliest in level.items():
            for y1, x1, _ in plan.moves(k, y, earliest, exit_y, why):
                nxt[(y1, round(x1, 6))] = x1
        if not nxt:
            lanes = ", ".join(f"{y:g}" for y in sorted({y for y, _ in level}))
            past = f"past column {k - 1} on lanes {lanes}" if k else f"to the entry on lane {lanes}"
            target = f"column {k}" if k < plan.n else "the exit line"
            return f"gets {past}; at {target}: {_reasons(why, target)}"
        level = nxt
    return "a route exists"


def why_no_back_out(layout: tuple[int, ...], act: PlanRoute, room: tuple[float, float] | None) -> str:
    """How many back-out manoeuvres were refused, and why."""
    from etrobo_dsl.mechanisms.running import route_backout

    angle = EXIT_BEND_ANGLE_DEG if room is not None else BEND_ANGLE_DEG
    plan = _Plan(layout, act.overhang_mm / CELL_MM, act.approach_mm / CELL_MM, act.board,
                 act.rear_mm / CELL_MM, room, angle)
    why: dict[str, int] = {}
    exit_y = plan.n / 2.0 + (1.0 if act.exit_side == "right" else -1.0)
    if route_backout.back_out(plan, exit_y, act.back_out_mm / CELL_MM, why) is not None:
        return "a back-out exists"
    text = {"obstacle": "touch an obstacle", "mat": "leave the mat declared beside the grid",
            "board": "back a wheel onto the board", "no way on": "end where no forward route goes on"}
    return "; ".join(f"{n} {text[k]}" for k, n in sorted(why.items())) or "no lane to back out from"


def classify(act: PlanRoute) -> dict[tuple[int, ...], str]:
    out = {}
    for layout in LAYOUTS:
        route = plan_route(layout, act.exit_side, act.overhang_mm, act.approach_mm, act.board,
                           act.rear_mm, *act.room_mm, act.back_out_mm)
        out[layout] = ("no route" if route.corrected
                       else "back-out" if any(leg.kind == "back_arc" for leg in route.legs)
                       else "beside" if route.beside else "inside")
    return out


def simulate_layout(job: tuple[tuple[int, ...], int, str]) -> dict[str, object]:
    from etrobo_dsl.simulate import simulate

    layout, seed, randomize = job
    text = COURSE.read_text(encoding="utf-8").replace(
        "layout: [1, 3, 0, 2]", f"layout: [{', '.join(map(str, layout))}]", 1)
    with tempfile.TemporaryDirectory() as tmp:
        course = Path(tmp) / "L.yaml"
        course.write_text(text, encoding="utf-8")
        return simulate(STRATEGY, course=str(course), seed=seed, randomize=randomize)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--board-width", type=float, default=300.0, help="mm (0: no board)")
    ap.add_argument("--board-gap", type=float, default=150.0, help="mm")
    ap.add_argument("--room-left", type=float, default=400.0, help="mm beside the grid's left side")
    ap.add_argument("--room-right", type=float, default=0.0, help="mm beside its right side")
    ap.add_argument("--back-out", type=float, default=200.0,
                    help="mm the robot may reverse where no forward route exists (0: never)")
    ap.add_argument("--robot", default="nxtrike")
    ap.add_argument("--sim", choices=("listed", "all"), help="simulate the L strategy on these layouts")
    ap.add_argument("--seeds", type=int, default=1, help="runs per layout (seeds 0..N-1)")
    ap.add_argument("--randomize", default="",
                    help="keys to randomize in those runs (battery,light,noise,motor,pose); not layout")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    act = planner(args)
    t0 = time.perf_counter()
    kinds = classify(act)
    board = (f"board {args.board_width:g} mm wide, {args.board_gap:g} mm before the grid"
             if args.board_width > 0 else "no board")
    print(f"plan_route over all {len(LAYOUTS)} layouts ({board}; mat beside the grid: "
          f"left {args.room_left:g} mm, right {args.room_right:g} mm; back-out {args.back_out:g} mm; "
          f"robot {args.robot}):")
    for kind in ("inside", "beside", "back-out", "no route"):
        print(f"  {kind:<9} {sum(v == kind for v in kinds.values()):>3}/{len(LAYOUTS)}")
    print(f"  routable  {sum(v != 'no route' for v in kinds.values()):>3}/{len(LAYOUTS)}"
          f"  ({time.perf_counter() - t0:.1f} s)")
    listed = [lay for lay, kind in kinds.items() if kind != "inside"]
    room = tuple(v / CELL_MM for v in act.room_mm)
    for layout in listed:
        inside = why_not(layout, act, None)
        print(f"  {layout}  {kinds[layout]}\n      inside the grid: {inside}")
        if kinds[layout] != "beside" and max(room) > 0:
            beside = why_not(layout, act, room)
            print(f"      beside it: {'the same' if beside == inside else beside}")
        if kinds[layout] == "no route" and act.back_out_mm > 0:
            print(f"      backing out, inside the grid: {why_no_back_out(layout, act, None)}")
            if max(room) > 0:
                print(f"      backing out, beside it: {why_no_back_out(layout, act, room)}")
    if args.sim:
        keys = ",".join(k for k in args.randomize.split(",") if k.strip() and k.strip() != "layout")
        todo = LAYOUTS if args.sim == "all" else listed
        jobs = [(layout, seed, keys) for layout in todo for seed in range(max(1, args.seeds))]
        t0 = time.perf_counter()
        with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
            runs = list(pool.map(simulate_layout, jobs))
        names = ("area_2", "right_angle_parking")
        cleared = dict.fromkeys(names, 0)
        how = f"seeds 0..{args.seeds - 1}, randomized {keys}" if keys else "nominal conditions"
        print(f"simulated {STRATEGY.relative_to(ROOT)} on {len(todo)} layouts, {len(jobs)} runs ({how}):")
        for (layout, seed, _), out in zip(jobs, runs):
            secs = {s["name"]: s for s in out["sections"] if s.get("kind") == "difficult"}
            ok = {name: bool(secs.get(name, {}).get("cleared")) for name in names}
            for name in names:
                cleared[name] += ok[name]
            if args.sim == "listed" or not all(ok.values()):
                print(f"  {layout} seed {seed}  {kinds[layout]:<8}  " + "; ".join(
                    f"{name} {'cleared' if ok[name] else secs.get(name, {}).get('why', '-')}" for name in names))
        for name, n in cleared.items():
            print(f"  {name:<20} {n:>3}/{len(jobs)}")
        print(f"  ({time.perf_counter() - t0:.0f} s on {args.workers} workers)")
    return 0


if __name__ == "__main__":
    try:
        raise SystemExit(main())
    except BrokenPipeError:  # the reader (head, less) stopped early: nothing to say
        sys.stderr.close()
        raise SystemExit(0)
