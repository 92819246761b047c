"""What every experiment script shares: options, the sweep, the table beside the seed's.

An experiment is one strategy, one swept parameter (or none), one section whose
success is counted, and the seed team's reported result for comparison
(docs/facts.md, "The seed's own experiment tables").  Results go to
``examples/experiments/results/``: the records (``NAME.jsonl``, resumable), the
summary (``NAME.json``), the table (``NAME.md``) and the plot (``NAME.png``).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT))

from etrobo_dsl.errors import EtroboError  # noqa: E402
from etrobo_dsl.trials import (Trial, check_strategy, make_executor, make_trials, run_trials,  # noqa: E402
                               simulate_trial)
from etrobo_dsl.trials.progress import progress_bar  # noqa: E402
from etrobo_dsl.trials.summary import format_rate  # noqa: E402
from etrobo_dsl.trials.sweep import grid_points, parse_grid, point_label, row_rate, sweep_json, sweep_rows  # noqa: E402


@dataclass
class Experiment:
    """One of the seed's experiments, as our simulator is asked to repeat it."""

    name: str
    title: str
    strategy: Path
    #: the section whose ``cleared`` counts as a success
    section: str
    #: ``--grid`` specs; empty: one setting
    grid: Sequence[str] = ()
    course: str | None = None
    sets: Sequence[tuple[str, str]] = ()
    randomize: Sequence[str] = ("all",)
    #: value of the swept param (as the grid writes it) -> the seed's result there
    seed_result: dict[str, str] = field(default_factory=dict)
    #: what the seed reported, in one sentence (docs/facts.md)
    seed_summary: str = ""
    #: the trial function (default: the simulator; see _checks.py for judged ones)
    trial_fn: Callable[[Trial], Mapping[str, Any]] = simulate_trial


def _options(exp: Experiment, argv: Sequence[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=exp.title)
    ap.add_argument("--n", type=int, default=30, help="trials per setting (default 30, as the seed)")
    ap.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    ap.add_argument("--workers", type=int, help="parallel trials (default: all cores)")
    ap.add_argument("--engine", choices=("local", "dask"), default="local")
    ap.add_argument("--scheduler", help="Dask scheduler address (implies --engine dask)")
    ap.add_argument("--out-dir", type=Path, default=HERE / "results", help="where results go")
    ap.add_argument("--fresh", action="store_true", help="start over instead of resuming NAME.jsonl")
    return ap.parse_args(argv)


def run_experiment(exp: Experiment, argv: Sequence[str] | None = None) -> int:
    """Run the experiment, print and save the table beside the seed's; exit status."""
    args = _options(exp, argv)
    try:
        return _run(exp, args)
    except EtroboError as exc:
        print(f"{exp.name}: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print(f"{exp.name}: interrupted; run again to resume", file=sys.stderr)
        return 130


def _run(exp: Experiment, args: argparse.Namespace) -> int:
    grids = [parse_grid(g) for g in exp.grid]
    points = grid_points(grids) if grids else [()]
    for point in points:  # the linter checks every setting before the first trial
        check_strategy(exp.strategy, [f"{k}={v}" for k, v in (*exp.sets, *point)])
    trials = [t for p in points for t in make_trials(
        exp.strategy, args.n, base_seed=args.seed, course=exp.course,
        overrides=[*exp.sets, *p], randomize=exp.randomize)]
    args.out_dir.mkdir(parents=True, exist_ok=True)
    out = args.out_dir / f"{exp.name}.jsonl"
    if args.fresh and out.exists():
        out.unlink()
    start = time.perf_counter()
    with make_executor(args.engine, workers=args.workers, scheduler=args.scheduler) as engine:
        with progress_bar(exp.name) as progress:
            report = run_trials(trials, fn=exp.trial_fn, executor=engine, out=out, resume=True,
                                progress=progress, keep_records=True)
    wall = time.perf_counter() - start
    for bad in report.bad_lines:
        print(f"warning: {bad}", file=sys.stderr)
    rows = sweep_rows(points, report.records)
    names = [exp.section, "completed"]
    table = format_table(exp, grids, rows, args.n)
    print(table)
    print(f"\n{len(trials)} trials ({report.ran} run now, {report.skipped} from {out.name}) "
          f"in {wall:.1f} s with {engine.workers} workers")
    (args.out_dir / f"{exp.name}.md").write_text(table + "\n", encoding="utf-8")
    doc = sweep_json(rows, names)
    doc.update(experiment=exp.name, title=exp.title, strategy=str(exp.strategy.relative_to(ROOT)),
               n=args.n, seed=args.seed, randomize=list(exp.randomize), seed_summary=exp.seed_summary)
    (args.out_dir / f"{exp.name}.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    if grids:
        from etrobo_dsl.trials.plot import plot_sweep

        plot_sweep(args.out_dir / f"{exp.name}.png", grids, rows, [exp.section], title=exp.title)
    return 0


def format_table(exp: Experiment, grids: Sequence[Any], rows: Sequence[dict[str, Any]], n: int) -> str:
    """A markdown table: setting | our successes [95 % CI] | completed | median | seed."""
    lines = [f"### {exp.title}", "",
             f"`{exp.strategy.relative_to(ROOT)}`, {n} trials per setting, randomized "
             f"({', '.join(exp.randomize)}); success = section `{exp.section}` cleared.", "",
             "| setting | ours: cleared [95 % CI] | run completed | median result time | seed |",
             "|---|---|---|---|---|"]
    for row in rows:
        label = point_label(tuple(row["setting"].items())) or "(as written)"
        value = next(iter(row["setting"].values()), "")
        med = row["summary"]["result_time_s"]["median"]
        errors = row["summary"]["errors"]
        ours = format_rate(row_rate(row, exp.section)) + (f" ({errors} errored)" if errors else "")
        seed = exp.seed_result.get(value, exp.seed_result.get("*", ""))
        lines.append(f"| {label} | {ours} | {format_rate(row_rate(row, 'completed'))} | "
                     f"{'-' if med is None else f'{med:.1f} s'} | {seed} |")
    if exp.seed_summary:
        lines += ["", f"Seed: {exp.seed_summary}"]
    failures: dict[str, int] = {}
    for row in rows:
        for f in row["summary"]["failures"]:
            failures[f"{f['kind']} at {f['where']}"] = failures.get(f"{f['kind']} at {f['where']}", 0) + f["count"]
    if failures:
        lines += ["", "Failures over all settings: " + "; ".join(
            f"{k}: {v}" for k, v in sorted(failures.items(), key=lambda i: -i[1]))]
    return "\n".join(lines)
