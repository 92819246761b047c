"""``etrobo-dsl tune``: search declared params' ranges with Optuna for the fastest
setting that still completes the course at the target rate (the ``[tune]`` extra)."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import Any

from etrobo_dsl.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from etrobo_dsl.cli.cmd_sim import add_color, seed_value
    from etrobo_dsl.cli.cmd_trials import add_engine_arguments

    parser.add_argument("strategy", metavar="STRATEGY", help="strategy file (.etr or .yaml)")
    parser.add_argument("--param", dest="params", action="append", default=[], metavar="NAME",
                        help="a param to tune over its declared range (repeatable; at least one)")
    parser.add_argument("-n", "--trials", type=int, default=10, metavar="N",
                        help="randomized runs per point searched (default 10)")
    parser.add_argument("--trials-budget", type=int, default=20, metavar="K",
                        help="Optuna trials (points) to search in this run (default 20)")
    parser.add_argument("--holdout", type=int, default=30, metavar="N",
                        help="runs re-checking the best point on seeds the search never used "
                             "(default 30)")
    parser.add_argument("--target-rate", type=float, default=0.9, metavar="RATE",
                        help="the completion rate's lower 95%% Wilson bound a point must reach "
                             "(default 0.9)")
    parser.add_argument("--storage", metavar="FILE",
                        help="keep the study in this SQLite file; a later run resumes it")
    parser.add_argument("--study-name", metavar="NAME", help="study name in --storage (default: the strategy's)")
    parser.add_argument("--seed", type=seed_value, default=0, metavar="N",
                        help="base seed of the runs and of the sampler, 0 or more (default 0)")
    parser.add_argument("--course", metavar="COURSE", help="course to run on (default: the strategy's)")
    parser.add_argument("--randomize", default="all", metavar="KEYS",
                        help="comma-separated disturbances, or all (default) or none")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="NAME=VALUE",
                        help="fix another param, e.g. --set lap=6100mm (repeatable)")
    add_engine_arguments(parser)
    parser.add_argument("--write-strategy", metavar="OUT",
                        help="write the strategy with the tuned defaults to OUT (comments kept)")
    parser.add_argument("--plot", metavar="PREFIX",
                        help="write PREFIX-history.png and PREFIX-importance.png")
    parser.add_argument("--json", action="store_true", help="print the result as one JSON object")
    add_color(parser)


def _optuna() -> Any:
    try:
        import optuna
    except ImportError:
        raise UsageError("tune needs Optuna, which is not installed",
                         hint="pip install 'etrobo-dsl[tune]'") from None
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    return optuna


def _check(args: argparse.Namespace) -> None:
    from etrobo_dsl.fileio import check_output_path, refuse_same_file
    from etrobo_dsl.trials.executor import check_scheduler_address, check_workers
    from etrobo_dsl.trials.spec import check_trial_count

    if not args.params:
        raise UsageError("tune needs at least one --param NAME", hint="e.g. --param back_up")
    check_trial_count(args.trials, max(args.trials_budget, 1))
    check_trial_count(args.holdout)
    if args.trials_budget < 1:
        raise UsageError(f"--trials-budget must be at least 1, got {args.trials_budget}")
    if not 0.0 < args.target_rate <= 1.0:
        raise UsageError(f"--target-rate must be above 0 and at most 1, got {args.target_rate}")
    if args.workers is not None:
        check_workers(args.workers)
    if args.scheduler:
        check_scheduler_address(args.scheduler)
    if args.write_strategy:
        check_output_path(args.write_strategy, "--write-strategy")
        refuse_same_file(args.write_strategy, args.strategy)
    if args.storage:
        check_output_path(args.storage, "--storage")


def _open_study(optuna: Any, args: argparse.Namespace, path: Path, spaces: list[Any]) -> Any:
    storage = f"sqlite:///{Path(args.storage).resolve()}" if args.storage else None
    name = args.study_name or path.stem
    setting = {"params": [s.name for s in spaces], "n": args.trials, "seed": args.seed,
               "course": args.course, "randomize": args.randomize, "sets": sorted(args.sets)}
    try:
        study = optuna.create_study(study_name=name, storage=storage, load_if_exists=True,
                                    direction="minimize")
    except Exception as exc:  # noqa: BLE001 - a file that is not a study database
        raise UsageError(f"--storage {args.storage}: cannot open the study: "
                         f"{str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None
    stored = study.user_attrs.get("setting")
    if stored is None:
        study.set_user_attr("setting", setting)
    elif stored != setting:
        raise UsageError(f"--storage {args.storage}: study '{name}' was searched with another setting "
                         f"({json.dumps(stored)})", hint="give the same options, or another --study-name")
    return study


def _best(study: Any) -> Any:
    done = [t for t in study.trials if t.state.name == "COMPLETE"]
    feasible = [t for t in done if t.user_attrs.get("constraint", 1.0) <= 0.0]
    if feasible:
        return min(feasible, key=lambda t: t.value), True
    return min(done, key=lambda t: (t.user_attrs.get("constraint", 1.0), t.value)), False


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.cli.cmd_trials import check_course, lint_or_report, parse_randomize, parse_sets
    from etrobo_dsl.fileio import input_problem

    optuna = _optuna()
    path = Path(args.strategy)
    problem = input_problem(path, missing="no such strategy file")
    if problem is not None:
        raise UsageError(f"{path}: {problem}")
    _check(args)
    sets, randomize = parse_sets(args.sets), parse_randomize(args.randomize)
    lint = lint_or_report(path, sets)
    if lint is None:
        return 1
    check_course(path, lint, args.course)
    from etrobo_dsl.trials.tune import search_space

    spaces = search_space(lint.strategy, args.params, str(path))
    clash = {s.name for s in spaces} & {k for k, _ in sets}
    if clash:
        raise UsageError(f"'{sorted(clash)[0]}' is both --set and --param", hint="drop one of them")
    study = _open_study(optuna, args, path, spaces)
    return _search(optuna, study, args, path, lint, spaces, sets, randomize)


def _search(optuna: Any, study: Any, args: argparse.Namespace, path: Path, lint: Any,
            spaces: list[Any], sets: list[tuple[str, str]], randomize: tuple[str, ...]) -> int:
    from etrobo_dsl.cli.cmd_trials import load_trial_fn
    from etrobo_dsl.trials.executor import make_executor
    from etrobo_dsl.trials.interrupt import stop_on_signals
    from etrobo_dsl.trials.runner import run_trials
    from etrobo_dsl.trials.spec import make_trials
    from etrobo_dsl.trials.summary import wilson_interval
    from etrobo_dsl.trials.tune import HOLDOUT_FIRST, score, value_text

    fn = load_trial_fn(None)
    seeds: dict[bool, set[int]] = {False: set(), True: set()}  # held out?

    def measure(engine: Any, point: list[tuple[str, str]], n: int, first: int) -> dict[str, Any]:
        trials = make_trials(path, n, base_seed=args.seed, course=args.course,
                             overrides=[*sets, *point], randomize=randomize, first_index=first)
        seeds[first == HOLDOUT_FIRST].update(t.seed for t in trials)
        return run_trials(trials, fn=fn, executor=engine).summary()

    def point_of(params: dict[str, float]) -> list[tuple[str, str]]:
        return [(s.name, value_text(params[s.name], s.unit)) for s in spaces]

    def objective(trial: Any) -> float:
        params = {s.name: trial.suggest_float(s.name, s.low, s.high) for s in spaces}
        summary = measure(engine, point_of(params), args.trials, 0)
        median, low = score(summary)
        trial.set_user_attr("constraint", args.target_rate - low)
        trial.set_constraint("completion", args.target_rate - low)  # feasible when <= 0
        trial.set_user_attr("completion", [summary["completion"]["successes"], summary["n"]])
        print(f"etrobo-dsl: tune trial {trial.number}: "
              + " ".join(f"{k}={v}" for k, v in point_of(params))
              + f": {summary['completion']['successes']}/{summary['n']} completed, "
              f"median {median:.3f} s, bound {low:.2f}", file=sys.stderr)
        return median

    # a resumed study draws new points; the constraints come from trial.set_constraint
    study.sampler = optuna.samplers.TPESampler(seed=args.seed + len(study.trials))
    reach = wilson_interval(args.trials, args.trials)[0]
    if reach < args.target_rate:
        print(f"etrobo-dsl: warning: with -n {args.trials} even {args.trials}/{args.trials} "
              f"completed gives a lower bound of {reach:.2f}, below --target-rate "
              f"{args.target_rate:g}; raise -n", file=sys.stderr)
    with stop_on_signals():
        with make_executor(args.engine, workers=args.workers, scheduler=args.scheduler) as engine:
            study.optimize(objective, n_trials=args.trials_budget, catch=())
            best, feasible = _best(study)
            point = point_of(best.params)
            held = measure(engine, point, args.holdout, HOLDOUT_FIRST)
            # the declared defaults on the same held-out runs: what the tuning changed
            held["baseline"] = measure(engine, [], args.holdout, HOLDOUT_FIRST)
    if seeds[True] & seeds[False]:  # 31-bit hashes: never seen, but never trusted either
        raise UsageError("the held-out seeds overlap the search's; try another --seed")
    held["seeds"] = {"search": sorted(seeds[False]), "holdout": sorted(seeds[True])}
    return _report(args, path, lint, study, best, feasible, point, held, spaces)


def _report(args: argparse.Namespace, path: Path, lint: Any, study: Any, best: Any, feasible: bool,
            point: list[tuple[str, str]], held: dict[str, Any], spaces: list[Any]) -> int:
    from etrobo_dsl.textsafe import escape_controls
    from etrobo_dsl.trials.tune import score

    median, low = score(held)
    comp = held["completion"]
    if not feasible:
        print(f"etrobo-dsl: warning: no point searched reached a completion bound of "
              f"{args.target_rate:g} with -n {args.trials}; the best bound is shown", file=sys.stderr)
    if args.write_strategy:
        _write(args, path, lint, best, spaces)
    if args.plot:
        _plots(args.plot, study)
    if args.json:
        print(json.dumps({"set": dict(point), "search_trials": len(study.trials),
                          "feasible": feasible, "holdout": _figures(held),
                          "baseline": _figures(held["baseline"]), "seeds": held["seeds"]}, indent=2))
        return 0
    print(f"{escape_controls(str(path))}: {len(study.trials)} points searched, best of them "
          f"re-checked on {held['n']} held-out runs:")
    print(f"  completed {comp['successes']}/{held['n']} (95% lower bound {low:.2f}), "
          f"median result time {median:.3f} s")
    base = held["baseline"]
    print(f"  (the declared defaults on the same runs: completed {base['completion']['successes']}/"
          f"{base['n']}, median result time {score(base)[0]:.3f} s)")
    for name, value in point:
        print(f"--set {name}={value}")
    return 0


def _figures(summary: dict[str, Any]) -> dict[str, Any]:
    comp = summary["completion"]
    return {"n": summary["n"], "completed": comp["successes"], "ci_low": comp["ci_low"],
            "median_result_time_s": summary["result_time_s"]["median"]}


def _write(args: argparse.Namespace, path: Path, lint: Any, best: Any, spaces: list[Any]) -> None:
    from etrobo_dsl.fileio import write_text_atomic
    from etrobo_dsl.trials.tune import rewrite_defaults, value_text

    values = {s.name: value_text(best.params[s.name], s.unit, sep=" ") for s in spaces}
    text = rewrite_defaults(path, lint.strategy, values)
    out = write_text_atomic(args.write_strategy, text, what="--write-strategy")
    print(f"etrobo-dsl: wrote {out}", file=sys.stderr)


def _plots(prefix: str, study: Any) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from optuna.visualization import matplotlib as ovm

    from etrobo_dsl.fileio import atomic_output

    done = [t for t in study.trials if t.state.name == "COMPLETE"]
    kinds = [("history", ovm.plot_optimization_history)]
    if len(done) >= 2 and len(done[0].params) >= 1:
        kinds.append(("importance", ovm.plot_param_importances))
    for kind, draw in kinds:
        ax = draw(study)
        out = f"{prefix}-{kind}.png"
        with atomic_output(out, "--plot") as tmp:
            ax.figure.savefig(tmp, format="png", bbox_inches="tight")
        plt.close(ax.figure)
        print(f"etrobo-dsl: wrote {out}", file=sys.stderr)
