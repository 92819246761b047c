"""``etrobo-dsl sweep``: the trials of every point of a parameter grid, as a table."""

from __future__ import annotations

import argparse
import json
import math
import sys

from etrobo_dsl.cli.cmd_trials import (EXIT_CODES_TEXT, add_common_arguments, check_course, execute_all,
                                       start_options, with_options,
                                       exit_status, lint_or_report, prepare)
from etrobo_dsl.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_common_arguments(parser)
    parser.add_argument("--grid", action="append", default=[], metavar="NAME=START..STOP:STEP",
                        help="a swept param: a range with units (back_up=0mm..40mm:5mm) or a "
                             "list (wait=0s,0.5s,1s); several --grid give every combination")
    parser.add_argument("--section", metavar="NAME",
                        help="show this difficult section's success (default: all, and completion)")
    parser.add_argument("--plot", metavar="FILE", help="draw success rate against the parameter (.png/.svg)")
    parser.epilog = (EXIT_CODES_TEXT.replace("the trials ran", "the sweep ran")
                     .replace("a --set value", "a --set or --grid value"))


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.trials.spec import check_trial_count, make_trials
    from etrobo_dsl.trials.sweep import (PointTallies, format_sweep, grid_points, parse_grid,
                                         shown_sections, sweep_json)

    if not args.grid:
        raise UsageError("sweep needs at least one --grid", hint="e.g. --grid back_up=0mm..40mm:5mm")
    path, sets, randomize = prepare(args)
    grids = [parse_grid(spec) for spec in args.grid]
    check_trial_count(args.trials, math.prod(len(g.values) for g in grids))
    clash = {g.name for g in grids} & {k for k, _ in sets}
    if clash:
        raise UsageError(f"'{sorted(clash)[0]}' is both --set and --grid", hint="drop one of them")
    # every value is checked by the linter before the first trial (unknown param,
    # wrong unit, out of range), with the --set values beside it
    lint = lint_or_report(path, sets)
    if lint is None:
        return 1
    for grid in grids:
        for value in grid.values:
            if lint_or_report(path, [*sets, (grid.name, value)]) is None:
                return 1
    check_course(path, lint, args.course)
    points = grid_points(grids)
    trials = [t for point in points for t in
              with_options(make_trials(path, args.trials, base_seed=args.seed, course=args.course,
                                       overrides=[*sets, *point], randomize=randomize),
                           start_options(args))]
    tallies = PointTallies(points)
    report = execute_all(args, trials, f"sweep {path.name} ({len(points)} settings)", tally=tallies)
    rows = tallies.rows()
    names = shown_sections(rows, args.section)
    if args.plot:
        from etrobo_dsl.trials.plot import plot_sweep

        out = plot_sweep(args.plot, grids, rows, names, title=path.stem)
        print(f"etrobo-dsl: wrote {out}", file=sys.stderr)
    if args.json:
        print(json.dumps(sweep_json(rows, names), indent=2))
    else:
        print(format_sweep(rows, names))
    return exit_status(report)
