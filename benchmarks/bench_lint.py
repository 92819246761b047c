"""Lint speed: a generated 2,000-state strategy in both syntaxes, against yamllint.

    python benchmarks/bench_lint.py [--states 2000] [--repeat 5] [--profile]

Prints the best-of-N seconds of: loading only, the whole lint_file (load + rules) for
.etr and .yaml, yamllint (default config) on the same YAML text, and a whole small-file
`etrobo-dsl lint` process. Targets (issue 2): 2,000 states linted in < 0.5 s; a small
file's process < 0.3 s wall.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "01_line_trace.etr"


def generate_etr(states: int) -> str:
    """A strategy whose machines hold ``states`` states in total (chains of 200, each a
    mix of actions, detectors, guards, effects and timeouts)."""
    per = 200
    lines = ["strategy bench", "robot nxtrike", "target 100 s",
             "param back_up = 15 mm range 0 mm .. 30 mm",
             "profile curve = advanced_pid(kp=1.4, ki=0.05, kd=0.4, max=80 %, high=80 %, low=32 %)",
             "plan {",
             "  section start { do line_trace(edge=left, profile=curve) "
             "until course_distance >= 3900 mm budget 20 s }"]
    machines = max(1, states // per)
    lines += [f"  run m{k}(back=back_up) budget 1 s" for k in range(machines)]
    lines.append("}")
    for k in range(machines):
        lines += [f"machine m{k}(back = 15 mm) {{", "  initial s0",
                  "  on wheel_stall(for=2 s) -> finish"]
        count = per if k < machines - 1 else states - per * (machines - 1)
        for i in range(count - 1):
            nxt = f"s{i + 1}" if i + 1 < count - 1 else "finish"
            if i % 3 == 0:
                body = (f"do line_trace(edge=right, profile=curve) "
                        f"on t_junction if distance > 100 mm -> {nxt} / stop() "
                        f"timeout 8 s -> {nxt}")
            elif i % 3 == 1:
                body = f"do drive(steer=0 deg, left=-30 %, right=-30 %, distance=back) on done -> {nxt}"
            else:
                body = f"do turn(angle=55 deg, speed=40 %) on done or elapsed >= 3 s -> {nxt}"
            lines.append(f"  state s{i} {{ {body} }}")
        lines += ["  final finish", "}"]
    return "\n".join(lines) + "\n"


def best(fn: Callable[[], object], repeat: int, clock: Callable[[], float] = time.perf_counter
         ) -> float:
    """Best of ``repeat`` runs: the machine is shared, so the minimum is the fair figure."""
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--profile", action="store_true", help="pyinstrument profile of lint_file")
    args = ap.parse_args()

    from etrobo_dsl.lang import load_file, load_text, to_yaml
    from etrobo_dsl.lint import LintConfig, lint_file

    tmp = Path(tempfile.mkdtemp(prefix="bench_lint_"))
    etr = tmp / "bench.etr"
    etr.write_text(generate_etr(args.states), encoding="utf-8")
    loaded = load_text(etr.read_text(encoding="utf-8"), str(etr))
    if loaded.strategy is None:
        print(loaded.diagnostics[:3])
        return 1
    yml = tmp / "bench.yaml"
    yml.write_text(to_yaml(loaded.strategy), encoding="utf-8")
    n_states = sum(len(m.states) for m in loaded.strategy.machines)
    config = LintConfig()
    report = lint_file(str(etr), config=config)
    print(f"generated: {n_states} states, {len(loaded.strategy.machines)} machines; "
          f"etr {etr.stat().st_size // 1024} KiB, yaml {yml.stat().st_size // 1024} KiB; "
          f"{len(report.diagnostics)} findings")

    if args.profile:
        from pyinstrument import Profiler

        prof = Profiler()
        prof.start()
        lint_file(str(etr), config=config)
        lint_file(str(yml), config=config)
        prof.stop()
        print(prof.output_text(unicode=False, color=False))

    from etrobo_dsl.lint import check_strategy

    rows: dict[str, float] = {}
    cpu: dict[str, float] = {}

    def measure(name: str, fn: Callable[[], object]) -> None:
        rows[name] = best(fn, args.repeat)
        cpu[name] = best(fn, args.repeat, time.process_time)

    for name, path in (("etr", etr), ("yaml", yml)):
        result = load_file(str(path))
        measure(f"load {name}", lambda p=path: load_file(str(p)))
        measure(f"rules {name}", lambda r=result: check_strategy(
            r.strategy, source=r.source, path=r.path, config=config))
        measure(f"lint_file {name}", lambda p=path: lint_file(str(p), config=config))

    from yamllint import linter
    from yamllint.config import YamlLintConfig

    ycfg = YamlLintConfig("extends: default")
    text = yml.read_text(encoding="utf-8")
    measure("yamllint yaml", lambda: list(linter.run(text, ycfg)))

    env = dict(os.environ)
    cmd = [sys.executable, "-m", "etrobo_dsl", "lint", str(SMALL)]
    rows["process small file"] = best(lambda: subprocess.run(cmd, capture_output=True, env=env),
                                      args.repeat)
    rows["process python -c pass"] = best(
        lambda: subprocess.run([sys.executable, "-c", "pass"], capture_output=True), args.repeat)

    y = rows["yamllint yaml"]
    print(f"{'measurement':<24}{'wall s':>10}{'cpu s':>10}{'x yamllint':>12}")
    for name, secs in rows.items():
        ratio = f"{secs / y:>12.2f}" if not name.startswith("process") else ""
        used = f"{cpu[name]:>10.4f}" if name in cpu else " " * 10
        print(f"{name:<24}{secs:>10.4f}{used}{ratio}")
    big_wall = max(rows["lint_file etr"], rows["lint_file yaml"])
    big_cpu = max(cpu["lint_file etr"], cpu["lint_file yaml"])
    # on a shared machine wall time includes waiting for a core; CPU time does not
    print(f"target 2,000 states < 0.5 s: wall {'met' if big_wall < 0.5 else 'MISSED'}, "
          f"cpu {'met' if big_cpu < 0.5 else 'MISSED'}; small-file process < 0.3 s: "
          f"{'met' if rows['process small file'] < 0.3 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
