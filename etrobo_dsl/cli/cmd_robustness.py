"""``etrobo-dsl robustness``: the window of each param and numeric literal in which
the strategy still clears its sections (see :mod:`etrobo_dsl.trials.robustness`)."""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path
from typing import Any

from etrobo_dsl.errors import StrategyError, UsageError
from etrobo_dsl.textsafe import escape_controls


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from etrobo_dsl.cli.cmd_sim import add_color, seed_value
    from etrobo_dsl.cli.cmd_trials import add_engine_arguments

    parser.add_argument("strategy", metavar="STRATEGY", help="strategy file (.etr or YAML)")
    parser.add_argument("-n", "--trials", type=int, default=10, metavar="N",
                        help="randomized trials per probed value (default 10)")
    parser.add_argument("--target", type=float, default=0.9, metavar="RATE",
                        help="a value passes when the run completes and every difficult section "
                             "clears in at least this share of the trials (default 0.9)")
    parser.add_argument("--items", nargs="+", default=[], metavar="ITEM",
                        help="only these: param names, literal locations LINE:COL or FILE:LINE:COL, "
                             "robot values robot:SECTION.KEY (robot:motor.time_constant_s)")
    parser.add_argument("--no-literals", action="store_true",
                        help="leave out the numeric literals (params and robot values only)")
    parser.add_argument("--no-robot", action="store_true",
                        help="leave out the robot profile's assumptions (robot:KEY items)")
    parser.add_argument("--robot-span", type=float, default=0.5, metavar="SHARE",
                        help="how far a robot value is searched on each side, as a share of "
                             "its value (default 0.5: ±50 %%)")
    parser.add_argument("--knife-edge", action="append", default=[], metavar="DIM=VALUE",
                        help="knife-edge margins: distance=10 (mm), angle=3 (deg), relative=0.1 "
                             "(of the value: times, powers, the rest); these are the defaults")
    parser.add_argument("--search-limit", type=float, default=16.0, metavar="K",
                        help="move an item at most K knife-edge thresholds from its current value "
                             "(steps 1, 2, 4 ... K; default 16: 160 mm, 48 deg, 160 %%)")
    parser.add_argument("--strict", action="store_true",
                        help="exit 1 when an item is knife-edge (a narrow window its "
                             "'# etrobo: narrow[NAME] REASON' comment explains is not)")
    parser.add_argument("--course", metavar="COURSE", help="course to run on (default: the strategy's)")
    parser.add_argument("--seed", type=seed_value, default=0, metavar="N",
                        help="base seed, 0 or more; every probe uses the same trial seeds (default 0)")
    parser.add_argument("--randomize", default="all", metavar="KEYS",
                        help="comma-separated randomization keys, all (default) or none")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                        help="override a param for every probe (repeatable)")
    add_engine_arguments(parser)
    parser.add_argument("--out", metavar="FILE", help="stream every trial's record to this JSONL file")
    parser.add_argument("--resume", action="store_true", help="reuse the trials already in --out")
    parser.add_argument("--format", choices=("text", "json"), default="text", help="output format")
    parser.add_argument("--plot", metavar="FILE",
                        help="also draw each item's window to FILE (.png, .svg or .pdf)")
    add_color(parser)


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


def check_plot_path(plot: str) -> None:
    """Refuse a ``--plot`` file that cannot be written before any trial runs."""
    from etrobo_dsl.fileio import check_output_path
    from etrobo_dsl.trials.robustness_plot import FORMATS

    if Path(plot).suffix.lower() not in FORMATS:
        raise UsageError(f"--plot {escape_controls(plot)}: expected a {', '.join(FORMATS)} file",
                         hint="e.g. --plot windows.png")
    check_output_path(plot, "plot")


class Prober:
    """Runs the trials of probes (an item at a value each) and judges them.

    A probe is remembered by what it runs (the strategy's text, the overrides, the
    robot values): every item's probe at its current value is the one nominal run, and
    no setting runs twice. :meth:`many` runs the probes of a round side by side on the
    engine (:class:`etrobo_dsl.trials.probes.ProbeRunner`); a probe's trials stop as
    soon as its first trials decide the verdict
    (:func:`etrobo_dsl.trials.robustness.verdict`)."""

    def __init__(self, args: argparse.Namespace, path: Path, sets: list[tuple[str, str]],
                 randomize: tuple[str, ...], engine: Any, tmp: Path, runner: Any = None) -> None:
        self.args, self.path, self.sets, self.randomize = args, path, sets, randomize
        self.engine, self.tmp, self.runner = engine, tmp, runner
        self.source = path.read_text(encoding="utf-8")
        self.seen: dict[tuple[Any, ...], Any] = {}

    @property
    def trials_run(self) -> int:
        return self.runner.ran if self.runner is not None else 0

    def __call__(self, item: Any, value: float) -> Any:
        return self.many([(item, value)])[0]

    def many(self, asks: Any) -> list[Any]:
        """The probes of ``asks`` ((item, value) pairs), in their order; the settings
        not seen before run together."""
        from etrobo_dsl.trials.robustness import Probe, decisive, judge, verdict

        keys, new, planned, fresh = [], [], [], set()
        for item, value in asks:
            setting = self._setting(item, value)
            key = (hashlib.sha256(setting[0].encode()).hexdigest(), tuple(setting[1]), setting[2])
            keys.append(key)
            if key in self.seen or key in new:
                continue
            ready = self._prepare(item, value, *setting)
            fresh.add(key)
            if isinstance(ready, Probe):
                self.seen[key] = ready
            else:
                new.append(key)
                planned.append((item, value, ready))
        if planned:
            n, target = self.args.trials, self.args.target
            for key, (item, value, trials), first in zip(
                    new, planned, self.runner.run([t for _i, _v, t in planned])):
                k = decisive(first, n, target)
                passed, worst, reason = judge(first[:k], target)
                decided = verdict(first[:k], n, target)
                self.seen[key] = Probe(value, passed if decided is None else decided, worst, reason, k)
        for (item, value), key in zip(asks, keys):
            if key in fresh:
                fresh.discard(key)
                self._say(item, value, self.seen[key])
        return [Probe(value, self.seen[key].passed, self.seen[key].rate, self.seen[key].reason,
                      self.seen[key].trials, self.seen[key].out_of_range)
                for (_item, value), key in zip(asks, keys)]

    def _say(self, item: Any, value: float, p: Any) -> None:
        from etrobo_dsl.trials.robustness import format_value

        verdict = "out of the argument's range" if p.out_of_range else (
            f"{'pass' if p.passed else 'fail'} ({p.rate:.0%} of {p.trials})")
        print(f"etrobo-dsl: {escape_controls(item.name)} = {format_value(value, item.unit)}: "
              f"{verdict}", file=sys.stderr)

    def _setting(self, item: Any, value: float) -> tuple[str, list[tuple[str, str]], tuple[Any, ...]]:
        """(the strategy text, the overrides, the robot values) of ``item`` at ``value``."""
        from etrobo_dsl.trials.robustness import format_value, rewrite_literal

        text = format_value(value, item.unit)
        source, sets, robot = self.source, list(self.sets), ()
        if value == item.value and not any(name == item.name for name, _ in sets):
            return source, sets, robot  # the nominal run, whatever the item
        if item.kind == "param":
            sets = [*[s for s in sets if s[0] != item.name], (item.name, text.replace(" ", ""))]
        elif item.kind == "robot":
            robot = ((item.name.split(":", 1)[1], value),)
        else:
            source = rewrite_literal(self.source, item.span, text)
        return source, sets, robot

    def _prepare(self, item: Any, value: float, source: str, sets: list[tuple[str, str]],
                 robot: tuple[Any, ...]) -> Any:
        """The setting's trials, or its probe when the linter refuses the setting."""
        from etrobo_dsl.trials.robustness import Probe, check_rewrite
        from etrobo_dsl.trials.runner import check_strategy
        from etrobo_dsl.trials.spec import keep_lint, make_trials

        strategy = self.path
        if source != self.source:
            problem = check_rewrite(source, str(self.path), item, value)
            if problem is not None:
                return Probe(value, False, 0.0, f"not a valid strategy: {problem}")
            # a folder per text: the settings of a round are on disk side by side
            folder = self.tmp / hashlib.sha256(source.encode()).hexdigest()[:16]
            folder.mkdir(exist_ok=True)
            strategy = folder / self.path.name
            strategy.write_text(source, encoding="utf-8")
        try:
            report = check_strategy(strategy, [f"{k}={v}" for k, v in sets])
        except StrategyError as exc:
            from etrobo_dsl.diagnostics import Diagnostic

            errors = [d for d in exc.diagnostics if isinstance(d, Diagnostic) and d.is_error]
            if item.kind == "literal" and errors and all(d.code == "E305" for d in errors):
                # the catalog's range for this argument ends here: the edge of what may be
                # written, like a param's declared range, not a failure of the strategy
                return Probe(value, False, 0.0, "lint: " + exc.message.splitlines()[0],
                             out_of_range=True)
            return Probe(value, False, 0.0, "lint: " + exc.message.splitlines()[0])
        trials = make_trials(strategy, self.args.trials, base_seed=self.args.seed,
                             course=self.args.course, overrides=sets, randomize=self.randomize,
                             robot_values=robot)
        if self.args.course is None:  # the trials' own lint would be this one again
            keep_lint(str(strategy), trials[0], report)
        return trials


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_trials import check_course, lint_or_report, prepare
    from etrobo_dsl.lang.narrow import explain
    from etrobo_dsl.trials.executor import make_executor
    from etrobo_dsl.trials.interrupt import stop_on_signals
    from etrobo_dsl.trials.robot_items import robot_items
    from etrobo_dsl.trials.probes import ProbeRunner
    from etrobo_dsl.trials.robustness import collect_items, find_windows, format_report, select, window_json

    if not 0 < args.target <= 1:
        raise UsageError(f"--target {args.target}: expected a rate above 0 and at most 1")
    if not 0 < args.search_limit <= 1024:
        raise UsageError(f"--search-limit {args.search_limit}: expected a number of thresholds "
                         "above 0 and at most 1024", hint="e.g. --search-limit 16")
    if not 0 < args.robot_span < 1:
        raise UsageError(f"--robot-span {args.robot_span}: expected a share above 0 and below 1",
                         hint="e.g. --robot-span 0.5: robot values are searched within ±50 %")
    knife = parse_knife(args.knife_edge)
    if args.plot:
        check_plot_path(args.plot)
    path, sets, randomize = prepare(args)
    lint = lint_or_report(path, sets)
    if lint is None:
        return 1
    check_course(path, lint, args.course)
    items = collect_items(lint.strategy, str(path))
    if args.no_literals:
        items = [it for it in items if it.kind != "literal"]
    if not args.no_robot:
        items += robot_items(lint.strategy, str(path), span=args.robot_span)
    items = select(items, args.items)
    if not items:
        raise UsageError(f"{path}: no param, numeric literal or robot value to probe",
                         hint="drop --no-literals or --no-robot")
    explained, warnings = explain(lint.strategy, path.read_text(encoding="utf-8"), items, str(path))
    if any(it.kind == "robot" for it in items):  # the profile's own narrow comments
        from etrobo_dsl.locate import strategy_robot
        from etrobo_dsl.trials.robot_items import explain_robot, profile_path, profile_text

        robot = strategy_robot(lint.strategy, str(path), None)
        by_robot, robot_warnings = explain_robot(profile_text(robot), items, profile_path(robot))
        explained.update(by_robot)
        warnings += robot_warnings
    with stop_on_signals(), tempfile.TemporaryDirectory(prefix="etrobo-robustness-") as tmp:
        try:
            with make_executor(args.engine, workers=args.workers, scheduler=args.scheduler) as engine:
                with ProbeRunner(engine, args.trials, args.target, args.out, args.resume) as runner:
                    prober = Prober(args, path, sets, randomize, engine, Path(tmp), runner)
                    # a round probes every edge under way: items side by side keep the
                    # workers busy while a probe's last trials run
                    windows = find_windows(items, prober.many, knife, args.search_limit,
                                           width=2 * engine.workers)
                rows = [window_json(w, knife, explained.get(w.item.name)) for w in windows]
                print(f"etrobo-dsl: {len(items)} items, {len(prober.seen)} settings probed, "
                      f"{prober.trials_run} trials run", file=sys.stderr)
        except KeyboardInterrupt:
            if args.out:
                print(f"etrobo-dsl: the finished trials are in {args.out}; "
                      "run again with --resume to reuse them", file=sys.stderr)
            raise
    title = f"robustness of {path} ({args.trials} trials a probe, target {args.target:.0%}, seed {args.seed})"
    if args.plot:
        from etrobo_dsl.trials.robustness_plot import plot_windows

        plot_windows(args.plot, rows, title)
    if args.format == "json":
        print(json.dumps({"strategy": str(path), "trials": args.trials, "target": args.target,
                          "knife_edge": knife, "items": rows, "warnings": warnings}, indent=2))
    else:
        print(format_report(rows, title, warnings))
    return 1 if args.strict and any(r["knife_edge"] for r in rows) else 0
