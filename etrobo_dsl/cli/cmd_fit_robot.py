"""``etrobo-dsl fit-robot TRACE... --robot ROBOT -o my_robot.yaml``: fit a robot profile's
motor, steering and sensor values to recorded runs: traces and etrobo-python run logs
(:mod:`etrobo_dsl.fit_robot`, :mod:`etrobo_dsl.runlog`, SciPy)."""

from __future__ import annotations

import argparse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("traces", nargs="+", metavar="TRACE",
                        help="trace files written by 'etrobo-dsl sim --trace' or 'etrobo-dsl run --trace', "
                             "or etrobo-python run logs ('run --etrobo-log', dispatch(logfile=...)): "
                             "told apart by content")
    parser.add_argument("--robot", required=True, metavar="ROBOT",
                        help="the profile the runs were made with (shipped name or .yaml file): "
                             "the start of the fit and the values not fitted")
    parser.add_argument("-o", "--output", default=None, metavar="FILE.yaml",
                        help="write the profile with the fitted values replaced (comments kept)")


def _profile_text(name_or_path: str) -> str:
    from importlib import resources
    from pathlib import Path

    from etrobo_dsl.locate import is_path

    if is_path(name_or_path):
        return Path(name_or_path).read_text(encoding="utf-8")
    return (resources.files("etrobo_dsl") / "data" / "robots" / f"{name_or_path}.yaml").read_text(encoding="utf-8")


def run(args: argparse.Namespace) -> int:
    import yaml

    from etrobo_dsl.errors import UsageError
    from etrobo_dsl.fileio import check_output_path, refuse_same_file, write_text_atomic
    from etrobo_dsl.fit_robot import fit_profile, not_fitted, rewrite_profile
    from etrobo_dsl.robot import RobotProfile, load_robot
    from etrobo_dsl.textsafe import escape_controls
    from etrobo_dsl.runlog import load_recording

    if args.output:
        check_output_path(args.output, "fitted profile")
        refuse_same_file(args.output, *args.traces)
    robot = load_robot(args.robot)  # a missing or malformed profile: its own clear error
    traces = [load_recording(p, robot) for p in args.traces]
    notes: list[str] = []
    fitted = fit_profile(robot, traces, notes)
    logs = sum(1 for tr in traces if not tr.meta.get("commands", True))
    runs = f"{len(traces) - logs} trace(s)" + (f" and {logs} run log(s)" if logs else "")
    print(f"fitted {len(fitted)} values of {escape_controls(robot.name)} to {runs}")
    print(f"  {'value':<26} {'profile':>9} {'fitted':>10} {'± stderr':>10} {'residual':>10} {'rows':>6}")
    for f in fitted:
        old = "-" if f.old is None else f"{f.old:.4g}"
        se = "-" if f.stderr != f.stderr else f"{f.stderr:.2g}"  # one sample: no spread
        print(f"  {f.name:<26} {old:>9} {f.value:>10.4g} {se:>10} {f.residual:>10.2g} {f.rows:>6}  {f.unit}")
    for note in notes:
        print(f"  {note}")
    for names, why in not_fitted(robot, traces, fitted):
        print(f"  not fitted: {names}: {why}")
    if args.output:
        text = rewrite_profile(_profile_text(args.robot), fitted)
        data = yaml.safe_load(text)
        check = RobotProfile(str(data["name"]), data)
        for f in fitted:  # the rewritten text must carry every fitted value
            got = check.section(f.section).get(f.key)
            if not isinstance(got, (int, float)) or abs(float(got) - f.value) > 1e-3 * max(1.0, abs(f.value)):
                raise UsageError(f"could not write {f.name} into the profile text (read back {got!r})")
        path = write_text_atomic(args.output, text, "fitted profile")
        print(f"wrote {path}")
    return 0
