"""Language layer speed: load, write and format a generated 2,000-state strategy.

    python benchmarks/bench_lang.py [--states 2000] [--repeat 5]

Prints best-of-N CPU seconds for: loading the .etr and the .yaml form, lark's own
parser on the same .etr text (what `etrobo_dsl.lang.parser` replaces), both writers
and `fmt` (with comments). The lint target (issue 2) is 2,000 states linted in
< 0.5 s, so loading must stay well under that.
"""

from __future__ import annotations

import argparse
import time
from typing import Callable


def generate(states: int) -> str:
    lines = ["# generated benchmark strategy", "strategy bench", "robot nxtrike", "course R",
             "param back_up = 15 mm range 0 mm .. 30 mm", "plan {", "  run m0", "}",
             "machine m0 {", "  initial s0"]
    for i in range(states):
        nxt = (i + 1) % states
        lines += [f"  state s{i} {{  # state {i}",
                  "    do line_trace(edge=left, speed=50 %)",
                  f"    on distance >= 300 mm and not line_lost -> s{nxt} / stop()",
                  f"    on wheel_stall(for=200 ms) -> s{i}",
                  "    timeout 8 s -> s0",
                  "  }"]
    lines.append("}")
    return "\n".join(lines) + "\n"


def best(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.process_time()
        fn()
        times.append(time.process_time() - start)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    from etrobo_dsl.lang import format_source, load_text, to_etr, to_yaml
    from etrobo_dsl.lang.parser import lark_parser

    etr = generate(args.states)
    strategy = load_text(etr, "bench.etr").strategy
    yaml_text = to_yaml(strategy)
    assert load_text(yaml_text, "bench.yaml").strategy == strategy
    lark = lark_parser()
    rows = [
        ("load .etr", lambda: load_text(etr, "bench.etr")),
        ("load .yaml", lambda: load_text(yaml_text, "bench.yaml")),
        ("lark's own parser, .etr", lambda: lark.parse(etr, start="start")),
        ("to_etr", lambda: to_etr(strategy)),
        ("to_yaml", lambda: to_yaml(strategy)),
        ("fmt (comments kept)", lambda: format_source(etr, "bench.etr")),
    ]
    print(f"{args.states} states: etr {len(etr) / 1024:.0f} KiB, yaml {len(yaml_text) / 1024:.0f} KiB; "
          f"best of {args.repeat}, CPU seconds")
    for name, fn in rows:
        print(f"  {name:26s} {best(fn, 1 if 'lark' in name else args.repeat):7.3f}")


if __name__ == "__main__":
    main()
