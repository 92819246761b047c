"""``etrobo-dsl trials``: many randomized runs of one strategy, summarised.

Options shared with ``sweep`` live here (``add_common_arguments``, ``prepare``).
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path
from typing import Any, Callable, Sequence

from etrobo_dsl.errors import StrategyError, UsageError
from etrobo_dsl.trials.executor import MAX_WORKERS
from etrobo_dsl.trials.spec import MAX_TRIALS

#: the exit codes, shown by ``--help`` (``sweep`` shares them)
EXIT_CODES_TEXT = (
    "Exit codes: 0 the trials ran (a trial that raised is recorded with its cause, left out "
    "of the rates and counted in a warning); 1 the strategy or a --set value has lint "
    "errors (no trial ran), or every trial raised (nothing was measured); 2 usage error: a "
    "missing file, a directory, an unknown course or robot, a bad option, an unwritable --out, "
    "an --out another run is writing (no trial ran), or --out stopped taking records (a full "
    "disk: the run stops, the file keeps every whole record: --resume); 130 interrupted by "
    "Ctrl-C or SIGTERM: every worker ends at once and --out keeps the finished trials "
    f"(--resume). Limits: -n times the settings of a sweep at most {MAX_TRIALS} trials a run, "
    f"--workers 1 to {MAX_WORKERS}, --seed 0 or more."
)

def add_common_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("strategy", metavar="STRATEGY", help="strategy file (.etr or .yaml)")
    parser.add_argument("-n", "--trials", type=int, default=30, metavar="N",
                        help=f"trials per setting (default 30, as the seed measured); at most "
                             f"{MAX_TRIALS} in one run, every setting together")
    parser.add_argument("--course", metavar="COURSE", help="course to run on (default: the strategy's)")
    from etrobo_dsl.cli.cmd_sim import add_color, add_start_arguments, seed_value

    parser.add_argument("--seed", type=seed_value, default=0, metavar="N",
                        help="base seed, 0 or more; trial seeds derive from it (default 0)")
    parser.add_argument("--randomize", default="all", metavar="KEYS",
                        help="comma-separated: battery,light,noise,motor,pose,train,layout; "
                             "or all (default) or none")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                        help="override a param, e.g. --set back_up=20mm (repeatable)")
    add_engine_arguments(parser)
    parser.add_argument("--out", metavar="FILE", help="stream every trial's record to this JSONL file")
    parser.add_argument("--resume", action="store_true", help="skip the trials already in --out")
    parser.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    parser.add_argument("--trial-fn", metavar="MODULE:FUNCTION",
                        help="advanced: run this function (Trial -> result dict) instead of the simulator")
    add_start_arguments(parser)
    add_color(parser)


def add_engine_arguments(parser: argparse.ArgumentParser) -> None:
    """``--workers``, ``--engine`` and ``--scheduler`` (trials, sweep, tune)."""
    parser.add_argument("--workers", type=int, metavar="N",
                        help=f"parallel trials, 1 to {MAX_WORKERS} (default: all cores)")
    parser.add_argument("--engine", choices=("local", "dask"), default="local",
                        help="local process pool (default) or a Dask distributed cluster")
    parser.add_argument("--scheduler", metavar="ADDR",
                        help="Dask scheduler, e.g. tcp://HOST:8786 (default: a local cluster)")


def start_options(args: argparse.Namespace) -> tuple[tuple[str, str], ...]:
    """``--start``/``--from-item`` as trial options (passed to the simulator); checked now."""
    from etrobo_dsl.startpoint import parse_start

    if args.start:
        parse_start(args.start)
    return tuple((k, v) for k, v in (("start", args.start), ("from_item", args.from_item)) if v)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_common_arguments(parser)
    parser.add_argument("--rerun", type=int, metavar="K",
                        help="replay trial K of the --out results file (its seed, randomization "
                        "and settings) and write its trace; runs nothing else")
    parser.add_argument("--trace", metavar="FILE",
                        help="with --rerun: the trace file (default: OUT.trialK.npz beside --out)")
    parser.add_argument("--traces", metavar="DIR",
                        help="write every trial's trace to DIR/STRATEGY-NNN.npz (for 'etrobo-dsl replay')")
    parser.epilog = EXIT_CODES_TEXT


def parse_randomize(text: str) -> tuple[str, ...]:
    """``battery,light`` / ``all`` / ``none`` → the keys, checked against the simulator's."""
    from etrobo_dsl.trials.spec import resolve_randomize

    return resolve_randomize([w for w in text.split(",") if w.strip()])


def parse_sets(sets: Sequence[str]) -> list[tuple[str, str]]:
    pairs = []
    for item in sets:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise UsageError(f"--set '{item}': expected NAME=VALUE", hint="e.g. --set back_up=20mm")
        pairs.append((name.strip(), value.strip()))
    return pairs


def load_trial_fn(spec: str | None) -> Callable[..., Any]:
    from etrobo_dsl.trials.spec import simulate_trial

    if not spec:
        return simulate_trial
    module_name, sep, attr = spec.partition(":")
    if not sep:
        raise UsageError(f"--trial-fn '{spec}': expected MODULE:FUNCTION")
    try:
        fn = getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as exc:
        raise UsageError(f"--trial-fn '{spec}': {exc}") from None
    if not callable(fn):
        raise UsageError(f"--trial-fn '{spec}' is not a function")
    return fn  # type: ignore[no-any-return]


def prepare(args: argparse.Namespace) -> tuple[Path, list[tuple[str, str]], tuple[str, ...]]:
    """Checks every run does before any trial: the file, the options, ``--set``."""
    from etrobo_dsl.fileio import input_problem
    from etrobo_dsl.trials.executor import check_scheduler_address, check_workers
    from etrobo_dsl.trials.spec import check_trial_count
    from etrobo_dsl.trials.store import check_results_path

    path = Path(args.strategy)
    if path.is_dir():
        raise UsageError(f"{path}: is a directory, not a strategy file",
                         hint="give one .etr or .yaml file (`etrobo-dsl lint DIR` checks a whole folder)")
    problem = input_problem(path, missing="no such strategy file")
    if problem is not None:  # a FIFO, a device, a symlink loop: named, never read
        raise UsageError(f"{path}: {problem}")
    check_trial_count(args.trials)
    if args.workers is not None:
        check_workers(args.workers)
    if args.scheduler:
        check_scheduler_address(args.scheduler)
    if args.resume and not args.out:
        raise UsageError("--resume needs --out FILE (the results file to continue)")
    if args.out:
        check_results_path(args.out)
    return path, parse_sets(args.sets), parse_randomize(args.randomize)


def lint_or_report(path: Path, sets: Sequence[tuple[str, str]]) -> Any:
    """Lint with the overrides: the lint report, or (the linter's findings printed) None."""
    from etrobo_dsl.trials.runner import check_strategy

    try:
        return check_strategy(path, [f"{k}={v}" for k, v in sets])
    except StrategyError as exc:
        print(exc.message, file=sys.stderr)
        print(f"etrobo-dsl: {path}: not run: fix the errors above first", file=sys.stderr)
        return None


def check_course(path: Path, report: Any, course: str | None) -> None:
    """The course and robot every trial will load, loaded once now: an unknown course
    is one usage error (exit 2), not N error records and a summary of nothing."""
    from etrobo_dsl.trials.runner import check_setting

    check_setting(report.strategy, course, where=path)


def exit_status(report: Any) -> int:
    """0 when at least one trial ran; 1 when every trial raised (nothing was measured)."""
    tally = report.tally
    if tally.total and tally.errors == tally.total:
        first = tally.first_error[1] if tally.first_error else {}
        print(f"etrobo-dsl: error: every trial raised an error; nothing was measured "
              f"(first: {first.get('type', '?')}: {first.get('message', '')})", file=sys.stderr)
        return 1
    return 0


def execute_all(args: argparse.Namespace, trials: list[Any], label: str, *,
                tally: Any = None) -> Any:
    """Run the trials with the chosen engine, progress bar and results file; the
    report's tally (``tally``, or a new one) summarizes the records as they arrive."""
    from etrobo_dsl.trials.executor import make_executor
    from etrobo_dsl.trials.interrupt import stop_on_signals
    from etrobo_dsl.trials.progress import progress_bar
    from etrobo_dsl.trials.runner import run_trials

    fn = load_trial_fn(args.trial_fn)
    # Ctrl-C or SIGTERM: every worker ends now, the finished records stay (exit 130)
    with stop_on_signals():
        try:
            with make_executor(args.engine, workers=args.workers, scheduler=args.scheduler) as engine:
                with progress_bar(label, color=getattr(args, "color", "auto")) as progress:
                    report = run_trials(trials, fn=fn, executor=engine, out=args.out,
                                        resume=args.resume, progress=progress, tally=tally)
        except KeyboardInterrupt:
            if args.out:
                print(f"etrobo-dsl: the finished trials are in {args.out}; "
                      "run again with --resume to finish", file=sys.stderr)
            raise
    for bad in report.bad_lines:
        print(f"etrobo-dsl: warning: {bad}", file=sys.stderr)
    errored = report.tally.errors
    if errored:
        print(f"etrobo-dsl: warning: {errored} trials raised an error (recorded with their "
              "cause; left out of the rates)", file=sys.stderr)
    if report.skipped:
        print(f"etrobo-dsl: resumed: {report.skipped} trials already in {args.out}, "
              f"{report.ran} run now", file=sys.stderr)
    return report


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.trials.spec import make_trials, with_traces
    from etrobo_dsl.trials.summary import format_summary

    if args.rerun is not None:
        return rerun(args)
    path, sets, randomize = prepare(args)
    lint = lint_or_report(path, sets)
    if lint is None:
        return 1
    check_course(path, lint, args.course)
    trials = with_options(make_trials(path, args.trials, base_seed=args.seed, course=args.course,
                                      overrides=sets, randomize=randomize), start_options(args))
    if args.traces:
        trials = with_traces(trials, args.traces)
    from etrobo_dsl.textsafe import escape_controls

    report = execute_all(args, trials, f"trials {escape_controls(path.name)}")
    summary = report.summary()
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        setting = " ".join(f"{k}={v}" for k, v in sets)
        title = f"{path} (seed {args.seed}, randomize {','.join(randomize) or 'none'}" \
                f"{', ' + setting if setting else ''})"
        print(format_summary(summary, title=escape_controls(title)))  # the path is user text
    return exit_status(report)


def rerun(args: argparse.Namespace) -> int:
    """``trials STRATEGY --out FILE --rerun K``: one trial again, with its trace."""
    from etrobo_dsl.cli.cmd_sim import COLOR, replay_trial
    from etrobo_dsl.errors import UsageError

    COLOR["mode"] = args.color
    if not args.out:
        raise UsageError("--rerun needs the results file: --out FILE.jsonl")
    return replay_trial(args.out, args.rerun, strategy=args.strategy, trace=args.trace,
                        as_json=args.json)


def with_options(trials: list[Any], options: tuple[tuple[str, str], ...]) -> list[Any]:
    """The trials with ``options`` for the trial function (``--start``, ``--from-item``)."""
    import dataclasses

    return [dataclasses.replace(t, options=t.options + options) for t in trials] if options else trials
