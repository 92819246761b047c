"""How many of a strategy's literals sit in states no nominal trial enters.

    python benchmarks/robustness_coverage.py [STRATEGY] [-n 10] [--seed 0]

Runs the ``-n`` nominal trials of the robustness report (the same trial seeds, every
disturbance randomized) and prints, per machine state, whether any of them entered it
(the ``state_enter`` events), and how many of the report's literal items lie inside
states never entered. Such a literal would be one a report could skip exactly (its
trials would never evaluate it); this measures what that skip could save.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from etrobo_dsl.lang import load_text  # noqa: E402
from etrobo_dsl.simulate import simulate  # noqa: E402
from etrobo_dsl.trials.robustness import collect_items  # noqa: E402
from etrobo_dsl.trials.spec import trial_seed  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("strategy", nargs="?", default=str(ROOT / "strategies" / "r_course.etr"))
    ap.add_argument("-n", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    path = args.strategy
    strategy = load_text(Path(path).read_text(encoding="utf-8"), path).strategy
    entered: set[str] = set()
    for i in range(args.n):
        run = simulate(path, seed=trial_seed(args.seed, i), randomize=["all"], events=True)
        entered.update(e["where"] for e in run["events"] if e["kind"] == "state_enter")
    never = []
    for machine in strategy.machines:
        for k, state in enumerate(machine.states):
            here = f"{path}:{state.span.line}:{state.span.column}"
            end = machine.states[k + 1].span.line if k + 1 < len(machine.states) else machine.span.end_line
            if here not in entered:
                never.append((state.span.line, end))
            print(f"{machine.name}.{state.name} (line {state.span.line}): "
                  f"{'entered' if here in entered else 'never entered'}")
    literals = [it for it in collect_items(strategy, path) if it.kind == "literal"]
    inside = [it for it in literals if it.span and any(a <= it.span.line < b for a, b in never)]
    print(f"{len(never)} states never entered in {args.n} nominal trials; "
          f"{len(inside)} of {len(literals)} literals inside them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
