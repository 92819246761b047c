"""Benchmark: what the robustness report of the R strategy costs.

    python benchmarks/bench_robustness.py [--whole] [--items ITEM ...] [-n 10] [--workers 2]
                                          [--root DIR ...] [--bare 10]

Runs ``etrobo-dsl robustness strategies/r_course.etr -n N --workers W --out FILE
--format json`` in a child process (of each ``--root``, one after the other: a copy of
the project such as ``main`` or a compiled clone, to compare in one session), and
prints its items, settings probed, trials run and judged (the trials its probes were
judged on: the rest were handed out before their probe was decided), the client's CPU
time and its workers', the wall time, and the CPU time per trial beside a bare trial's
(``--bare`` nominal trials of the same strategy in this process, same session).

Without ``--whole`` it runs a stated subset of 8 items (a param, literals of the plan
and the machines, robot values); its figures are extrapolated to the whole report by
CPU time per trial, and printed as an extrapolation. Only ``--whole`` runs the whole
default report (all 97 items; about 15-20 minutes of both cores) and prints the target
line of issue 16: "whole R report <= 15 min on 2 cores". With several roots it says
whether their reports are the same (the JSON, with the temporary folder's path left
out).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the subset: a param, literals of the plan and the machines (a re-anchor, a turn, a
#: back-up, a wait), two robot values
SUBSET = ["back_up", "180:59", "206:36", "157:26", "133:53", "273:13",
          "robot:motor.time_constant_s", "robot:light.noise_raw"]
#: trials of the whole default R report (-n 10, seed 0), as its last whole run printed
#: them (docs/experiments.md): the base of the extrapolation
WHOLE_TRIALS = 8317
TARGET_S = 15 * 60

CHILD = """
import json, resource, sys, time
root, report = sys.argv[1], sys.argv[2]
sys.path.insert(0, root)
import etrobo_dsl
assert etrobo_dsl.__file__.startswith(root), etrobo_dsl.__file__
from etrobo_dsl.cli.main import main
start = time.perf_counter()
code = main(sys.argv[3:])
wall = time.perf_counter() - start
me, kids = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
with open(report, "w") as fh:
    json.dump({"code": code, "wall_s": wall, "client_s": me.ru_utime + me.ru_stime,
               "workers_s": kids.ru_utime + kids.ru_stime}, fh)
"""

BARE = """
import json, sys, time
root, strategy, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.path.insert(0, root)
from etrobo_dsl.compiled import describe
from etrobo_dsl.trials.spec import make_trials, simulate_trial
trials = make_trials(strategy, n + 1, randomize=["all"])
simulate_trial(trials[0])  # warm: imports, lint, course raster
start = time.process_time()
for t in trials[1:]:
    simulate_trial(t)
print(json.dumps({"per_trial_s": (time.process_time() - start) / n, "build": describe()}))
"""


def bare_trial_s(root: Path, strategy: Path, n: int) -> tuple[float, str]:
    out = subprocess.run([sys.executable, "-c", BARE, str(root), str(strategy), str(n)],
                         check=True, capture_output=True, text=True, cwd=root).stdout
    got = json.loads(out)
    return got["per_trial_s"], got["build"]


def report_run(root: Path, args: argparse.Namespace, folder: Path, tag: str) -> dict:
    strategy = root / "strategies" / "r_course.etr"
    out, stats = folder / f"{tag}.jsonl", folder / f"{tag}.stats.json"
    argv = ["robustness", str(strategy), "-n", str(args.n), "--workers", str(args.workers),
            "--out", str(out), "--format", "json"]
    if not args.whole:
        argv += ["--items", *args.items]
    env = dict(os.environ, PYTHONHASHSEED="0")
    done = subprocess.run([sys.executable, "-c", CHILD, str(root), str(stats), *argv],
                          capture_output=True, text=True, cwd=root, env=env)
    if done.returncode != 0:
        sys.exit(f"bench_robustness: the report failed ({done.returncode}):\n{done.stderr[-2000:]}")
    got = json.loads(stats.read_text())
    tail = re.search(r"(\d+) items, (\d+) settings probed, (\d+) trials run", done.stderr)
    assert tail, done.stderr[-500:]
    got["items"], got["settings"], got["trials"] = (int(x) for x in tail.groups())
    report = json.loads(done.stdout)
    got["judged"] = _judged(report)
    got["report"] = re.sub(r'"[^"]*etrobo-robustness-[^"]*"', '"TMP"',
                           json.dumps(report["items"], sort_keys=True).replace(str(root), "ROOT"))
    return got


def _judged(report: dict) -> int:
    """Trials the probes were judged on, each setting once (the nominal one is every
    item's current value)."""
    seen: set[tuple] = set()
    total = 0
    for row in report["items"]:
        probes = [("now", row["trials_now"])] + [((row["item"], p["value"]), p["trials"])
                                                  for p in row["probes"]]
        for key, trials in probes:
            if key not in seen:
                seen.add(key)
                total += trials
    return total


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--whole", action="store_true", help="the whole default report (all items)")
    ap.add_argument("--items", nargs="+", default=SUBSET, help="the subset's items")
    ap.add_argument("-n", type=int, default=10, help="trials a probe (default 10, the report's)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--root", type=Path, action="append", default=[],
                    help="a project copy to measure (repeatable; default this one)")
    ap.add_argument("--bare", type=int, default=10, help="bare trials for the per-trial figure")
    args = ap.parse_args(argv)
    roots = [r.resolve() for r in args.root] or [ROOT]
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    what = "the whole default report" if args.whole else f"a subset of {len(args.items)} items: " \
        + " ".join(args.items)
    print(f"bench_robustness: R, {what}, -n {args.n}, --workers {args.workers}; "
          f"{os.cpu_count()} cores, load average {load}")
    results = []
    with tempfile.TemporaryDirectory(prefix="bench-robustness-") as tmp:
        for i, root in enumerate(roots):
            bare, build = bare_trial_s(root, root / "strategies" / "r_course.etr", args.bare)
            r = report_run(root, args, Path(tmp), f"run{i}")
            r["bare_s"], r["build"] = bare, build
            results.append(r)
            cpu = r["client_s"] + r["workers_s"]
            per = cpu / max(1, r["trials"])
            print(f"\n{root} ({build})")
            print(f"  {r['items']} items, {r['settings']} settings probed, {r['trials']} trials run, "
                  f"{r['judged']} judged ({r['trials'] - r['judged']} handed out after their probe "
                  f"was decided)")
            print(f"  CPU {cpu:.1f} s (client {r['client_s']:.1f} s, workers {r['workers_s']:.1f} s), "
                  f"wall {r['wall_s']:.1f} s, {cpu / max(1e-9, r['wall_s']):.2f} cores busy")
            print(f"  CPU per trial run {1000 * per:.0f} ms; a bare trial {1000 * bare:.0f} ms "
                  f"(report / bare {per / bare:.2f})")
            if args.whole:
                print(f"  whole R report <= 15 min on 2 cores: "
                      f"{'met' if r['wall_s'] <= TARGET_S else 'NOT met'} (wall {r['wall_s'] / 60:.1f} min; "
                      f"CPU / 2 = {cpu / 2 / 60:.1f} min)")
            else:
                whole = per * WHOLE_TRIALS
                print(f"  extrapolation, not a whole run: {WHOLE_TRIALS} trials at this CPU per "
                      f"trial = {whole:.0f} s CPU, {whole / 2 / 60:.1f} min on 2 free cores")
    if len(results) > 1:
        base = results[0]
        for root, r in zip(roots[1:], results[1:]):
            ratio = (r["client_s"] + r["workers_s"]) / (base["client_s"] + base["workers_s"])
            print(f"\n{root} / {roots[0]}: CPU {ratio:.2f}, trials {r['trials']} / {base['trials']}, "
                  f"same report: {'yes' if r['report'] == base['report'] else 'NO'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
