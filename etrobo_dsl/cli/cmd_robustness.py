"""``etrobo-dsl robustness``: the window of each param and numeric literal in which
the strategy still clears its sections (see :mod:`etrobo_dsl.trials.robustness`)."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from etrobo_dsl.errors import StrategyError, UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from etrobo_dsl.cli.cmd_sim import add_color, seed_value
    from etrobo_dsl.trials.executor import MAX_WORKERS

    parser.add_argument("strategy", metavar="STRATEGY", help="strategy file (.etr; YAML: params only)")
    parser.add_argument("-n", "--trials", type=int, default=10, metavar="N",
                        help="randomized trials per probed value (default 10)")
    parser.add_argument("--target", type=float, default=0.9, metavar="RATE",
                        help="a value passes when the run completes and every difficult section "
                             "clears in at least this share of the trials (default 0.9)")
    parser.add_argument("--items", nargs="+", default=[], metavar="ITEM",
                        help="only these: param names or literal locations LINE:COL or FILE:LINE:COL")
    parser.add_argument("--no-literals", action="store_true", help="params only")
    parser.add_argument("--knife-edge", action="append", default=[], metavar="DIM=VALUE",
                        help="knife-edge margins: distance=10 (mm), angle=3 (deg), relative=0.1 "
                             "(of the value: times, powers, the rest); these are the defaults")
    parser.add_argument("--strict", action="store_true", help="exit 1 when an item is knife-edge")
    parser.add_argument("--course", metavar="COURSE", help="course to run on (default: the strategy's)")
    parser.add_argument("--seed", type=seed_value, default=0, metavar="N",
                        help="base seed, 0 or more; every probe uses the same trial seeds (default 0)")
    parser.add_argument("--randomize", default="all", metavar="KEYS",
                        help="comma-separated randomization keys, all (default) or none")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                        help="override a param for every probe (repeatable)")
    parser.add_argument("--workers", type=int, metavar="N",
                        help=f"parallel trials, 1 to {MAX_WORKERS} (default: all cores)")
    parser.add_argument("--out", metavar="FILE", help="stream every trial's record to this JSONL file")
    parser.add_argument("--resume", action="store_true", help="reuse the trials already in --out")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")
    add_color(parser)
    # the common trials checks expect these
    parser.set_defaults(scheduler=None, engine="local")


def parse_knife(specs: list[str]) -> dict[str, float]:
    from etrobo_dsl.trials.robustness import KNIFE_EDGE

    knife = dict(KNIFE_EDGE)
    for spec in specs:
        name, _, text = spec.partition("=")
        if name not in knife:
            raise UsageError(f"--knife-edge '{spec}': expected distance=, angle= or relative=",
                             hint="e.g. --knife-edge distance=5")
        try:
            value = float(text)
        except ValueError:
            raise UsageError(f"--knife-edge '{spec}': '{text}' is not a number") from None
        if not value > 0 or value == float("inf"):
            raise UsageError(f"--knife-edge '{spec}': must be a positive number")
        knife[name] = value
    return knife


class Prober:
    """Runs the trials of one probe (one item at one value) and judges them."""

    def __init__(self, args: argparse.Namespace, path: Path, sets: list[tuple[str, str]],
                 randomize: tuple[str, ...], engine: Any, tmp: Path) -> None:
        self.args, self.path, self.sets, self.randomize = args, path, sets, randomize
        self.engine, self.tmp = engine, tmp
        self.source = path.read_text(encoding="utf-8")
        self.resume = bool(args.resume)
        self.seen: dict[tuple[str, float], Any] = {}

    def __call__(self, item: Any, value: float) -> Any:
        from etrobo_dsl.trials.robustness import Probe, format_value

        key = (item.name, value)
        if key not in self.seen:
            self.seen[key] = self._run(item, value)
            p = self.seen[key]
            print(f"etrobo-dsl: {item.name} = {format_value(value, item.unit)}: "
                  f"{'pass' if p.passed else 'fail'} ({p.rate:.0%})", file=sys.stderr)
        p = self.seen[key]
        return Probe(value, p.passed, p.rate, p.reason)

    def _run(self, item: Any, value: float) -> Any:
        from etrobo_dsl.trials.robustness import Probe, check_rewrite, format_value, judge, rewrite_literal
        from etrobo_dsl.trials.runner import check_strategy, run_trials
        from etrobo_dsl.trials.spec import make_trials

        text = format_value(value, item.unit)
        sets, strategy = list(self.sets), self.path
        if item.kind == "param":
            sets = [*[s for s in sets if s[0] != item.name], (item.name, text.replace(" ", ""))]
        elif value != item.value:
            new = rewrite_literal(self.source, item.span, text)
            strategy = self.tmp / self.path.name
            problem = check_rewrite(new, str(self.path), item, value)
            if problem is not None:
                return Probe(value, False, 0.0, f"not a valid strategy: {problem}")
            strategy.write_text(new, encoding="utf-8")
        try:
            check_strategy(strategy, [f"{k}={v}" for k, v in sets])
        except StrategyError as exc:
            return Probe(value, False, 0.0, "lint: " + exc.message.splitlines()[0])
        trials = make_trials(strategy, self.args.trials, base_seed=self.args.seed,
                             course=self.args.course, overrides=sets, randomize=self.randomize)
        report = run_trials(trials, executor=self.engine, out=self.args.out, resume=self.resume,
                            keep_records=True)
        self.resume = True  # later probes append to the same --out
        passed, worst, reason = judge(report.records, self.args.target)
        return Probe(value, passed, worst, reason)


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_trials import check_course, lint_or_report, prepare
    from etrobo_dsl.trials.executor import make_executor
    from etrobo_dsl.trials.interrupt import stop_on_signals
    from etrobo_dsl.trials.robustness import collect_items, find_window, format_report, select, window_json

    if not 0 < args.target <= 1:
        raise UsageError(f"--target {args.target}: expected a rate above 0 and at most 1")
    knife = parse_knife(args.knife_edge)
    path, sets, randomize = prepare(args)
    lint = lint_or_report(path, sets)
    if lint is None:
        return 1
    check_course(path, lint, args.course)
    items = collect_items(lint.strategy, str(path))
    if args.no_literals:
        items = [it for it in items if it.kind == "param"]
    items = select(items, args.items)
    if not items:
        raise UsageError(f"{path}: no param or numeric literal to probe",
                         hint="literals are probed in .etr files; convert a YAML strategy with "
                              "'etrobo-dsl convert' to probe its literals")
    rows = []
    with stop_on_signals(), tempfile.TemporaryDirectory(prefix="etrobo-robustness-") as tmp:
        try:
            with make_executor("local", workers=args.workers) as engine:
                prober = Prober(args, path, sets, randomize, engine, Path(tmp))
                for item in items:
                    rows.append(window_json(find_window(item, prober, knife), knife))
        except KeyboardInterrupt:
            if args.out:
                print(f"etrobo-dsl: the finished trials are in {args.out}; "
                      "run again with --resume to reuse them", file=sys.stderr)
            raise
    if args.format == "json":
        print(json.dumps({"strategy": str(path), "trials": args.trials, "target": args.target,
                          "knife_edge": knife, "items": rows}, indent=2))
    else:
        print(format_report(rows, f"robustness of {path} ({args.trials} trials a probe, "
                                  f"target {args.target:.0%}, seed {args.seed})"))
    return 1 if args.strict and any(r["knife_edge"] for r in rows) else 0
