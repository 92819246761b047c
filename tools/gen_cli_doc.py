"""Write docs/cli.md, the reference of every ``etrobo-dsl`` command, from the argparse parsers.

    python tools/gen_cli_doc.py            # print the reference
    python tools/gen_cli_doc.py --write    # rewrite docs/cli.md
    python tools/gen_cli_doc.py --check    # exit 1 when docs/cli.md is out of date

The options come from each command's own ``add_arguments`` (so the page cannot drift
from ``--help``); the one example and the exit codes of each command are written here,
and ``tests/cli/test_cli_doc.py`` checks that every example parses with its command's
parser and that the page is current.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "cli.md"

#: one example per command: what a user would type first (run from the repository root)
EXAMPLES: dict[str, str] = {
    "lint": "etrobo-dsl lint strategies/ --format github",
    "rule": "etrobo-dsl rule E401",
    "fmt": "etrobo-dsl fmt --check strategies/r_course.etr",
    "convert": "etrobo-dsl convert examples/02_sections.etr --to yaml -o sections.yaml",
    "schema": "etrobo-dsl schema -o strategy.schema.json",
    "graph": "etrobo-dsl graph strategies/r_course.etr --machine figure_l --format dot",
    "primitives": "etrobo-dsl primitives --kind condition",
    "sim": "etrobo-dsl sim strategies/r_course.etr --set back_up=20mm --trace r.npz --plot r.png",
    "score": "etrobo-dsl score strategies/l_course.etr strategies/r_course.etr --detail",
    "plot": "etrobo-dsl plot r.npz -o r.png --title 'R course, back_up 20 mm'",
    "replay": "etrobo-dsl replay runs/*.npz -o l.html",
    "diff": "etrobo-dsl diff runs/l_course-000.npz runs/l_course-006.npz --format json",
    "trials": "etrobo-dsl trials strategies/r_course.etr -n 100 --randomize battery,light --out r.jsonl",
    "sweep": "etrobo-dsl sweep strategies/r_course.etr --grid back_up=0mm..30mm:5mm -n 30 --section figure_l",
    "trace": "etrobo-dsl trace strategies/r_course.etr strategies/l_course.etr -r strategies/requirements.yaml",
    "run": "etrobo-dsl run strategies/r_course.etr --device nxt --address usb --trace robot.npz",
    "courses": "etrobo-dsl courses",
}

#: the exit codes each command uses besides 0 (ok); 3 and 130 are common to all
EXIT_CODES: dict[str, dict[int, str]] = {
    "lint": {0: "no error-level finding (warnings alone exit 0)", 1: "an error-level finding",
             2: "a path is missing or unreadable, no strategy file found, unknown --select/--ignore code"},
    "rule": {0: "the rule was printed", 2: "unknown rule, or no CODE given (the list is printed)"},
    "fmt": {0: "printed / rewritten / already formatted", 1: "--check: a file would change; or a file has errors",
            2: "a file is missing or not .etr"},
    "convert": {0: "converted", 1: "the input has errors (they are printed)",
                2: "the input is missing, or -o cannot be written or is the input"},
    "schema": {0: "printed or written", 2: "-o cannot be written"},
    "graph": {0: "drawn", 1: "the strategy has errors", 2: "missing file, unknown --machine, no machines"},
    "primitives": {0: "listed", 2: "no primitive of that name"},
    "sim": {0: "simulated (whether or not the run completed the course)",
            1: "the strategy (with --set) has lint errors: refused, the findings are printed",
            2: "missing file, unknown course or robot, unwritable --trace/--plot, bad option"},
    "score": {0: "simulated", 1: "a strategy has lint errors: refused",
              2: "missing file, unknown course, bad option"},
    "plot": {0: "the picture was written",
             2: "the trace is missing or not a trace, unknown --course, -o cannot be written"},
    "replay": {0: "the page was written",
               2: "a trace is missing or not a trace, -o cannot be written or does not end in .html, "
                  "the traces do not fit --max-size"},
    "diff": {0: "the runs do not part (within --threshold, the same events)", 1: "the runs differ; or, "
             "given strategies, one has lint errors", 2: "a file is missing or not a trace, a bad option"},
    "trials": {0: "the trials ran (the summary says how many succeeded; trials that raised are a warning)",
               1: "the strategy (with --set) has lint errors: no trial ran; or every trial raised: "
                  "nothing was measured",
               2: "missing file or a directory, -n < 1, bad --set/--randomize/--workers, unknown "
                  "course or robot, unwritable --out (a directory, or below a file): no trial ran"},
    "sweep": {0: "the sweep ran", 1: "a grid value or --set fails lint: no trial ran; or every "
              "trial raised: nothing was measured",
              2: "no --grid, malformed --grid, the options of trials"},
    "trace": {0: "the matrix was printed", 1: "--strict: a spec is uncovered or an id is unknown",
              2: "a strategy or the requirements file is missing or unreadable"},
    "run": {0: "the run ended normally", 1: "lint errors, or sensors the robot does not have: nothing moved",
            2: "the device is absent or failed, unknown robot profile, bad option"},
    "courses": {0: "listed"},
}

COMMON_CODES = (
    "| code | meaning |\n|---|---|\n"
    "| 0 | ok |\n"
    "| 1 | findings (lint errors, a file `fmt --check` would change) or a refused strategy |\n"
    "| 2 | usage error or unreadable input (missing file, bad option, unwritable output) |\n"
    "| 3 | internal error: a bug in etrobo-dsl; the message asks you to report it "
    "(set `ETROBO_DSL_DEBUG=1` for the traceback) |\n"
    "| 130 | interrupted (Ctrl-C); nothing is left half-written |\n"
)


def command_parser(name: str) -> argparse.ArgumentParser:
    """The parser ``etrobo-dsl NAME`` uses (built as the CLI builds it)."""
    from etrobo_dsl.cli.main import _command_parser

    parser, _module = _command_parser(name)
    return parser


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _help(action: argparse.Action, parser: argparse.ArgumentParser) -> str:
    text = action.help or ""
    if "%(" in text:
        text = text % {**vars(action), "prog": parser.prog}
    return _cell(text)


def _flags(action: argparse.Action) -> str:
    if not action.option_strings:
        return f"`{action.metavar or action.dest}`"
    takes = action.nargs != 0
    value = ""
    if takes:
        if action.choices:
            value = " {" + ",".join(map(str, action.choices)) + "}"
        else:
            value = " " + str(action.metavar or action.dest.upper())
    return ", ".join(f"`{flag}{value}`" for flag in action.option_strings)


def _usage(parser: argparse.ArgumentParser) -> str:
    # a fixed width: the page must not depend on the terminal that generated it
    formatter = argparse.HelpFormatter(parser.prog, width=88)
    formatter.add_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups)
    lines = formatter.format_help().strip("\n").split("\n")
    pad = len("usage: ")  # the continuation lines are indented under the prefix
    return "\n".join([lines[0].removeprefix("usage: ")] + [line[pad:] for line in lines[1:]])


def render() -> str:
    """The whole docs/cli.md text."""
    from etrobo_dsl.cli.main import COMMANDS

    missing = set(COMMANDS) ^ set(EXAMPLES) | set(COMMANDS) ^ set(EXIT_CODES)
    if missing:
        raise SystemExit(f"gen_cli_doc: no example or exit codes for {sorted(missing)}")
    out = ["# Command-line reference", "",
           "<!-- generated by tools/gen_cli_doc.py from the argparse parsers: do not edit; "
           "run `python tools/gen_cli_doc.py --write` -->", "",
           "Every command is `etrobo-dsl COMMAND ...` (or `python -m etrobo_dsl COMMAND ...`); "
           "`etrobo-dsl COMMAND --help` prints the same options. Errors name the file, line and "
           "column where there is one, and carry a hint; no input makes a command print a Python "
           "traceback.", "", "## Exit codes", "", COMMON_CODES, "## Commands", ""]
    out += [f"- [`{name}`](#etrobo-dsl-{name}): {help_text}" for name, (_m, help_text) in COMMANDS.items()]
    out.append("")
    for name, (_module, help_text) in COMMANDS.items():
        parser = command_parser(name)
        out += [f"## etrobo-dsl {name}", "", help_text[0].upper() + help_text[1:] + ".", "",
                "```text", _usage(parser), "```", ""]
        actions = [a for a in parser._actions if not isinstance(a, argparse._HelpAction)]
        if actions:
            out += ["| argument | meaning | default |", "|---|---|---|"]
            for action in actions:
                default = action.default
                empty = default is None or default is False or default == [] or default == ""
                shown = "" if empty or default is argparse.SUPPRESS else f"`{default}`"
                required = " (required)" if action.required and action.option_strings else ""
                out.append(f"| {_flags(action)}{required} | {_help(action, parser)} | {shown} |")
            out.append("")
        out += ["Example:", "", "```sh", EXAMPLES[name], "```", "", "Exit codes:", ""]
        out += [f"- {code}: {what}" for code, what in sorted(EXIT_CODES[name].items())]
        out.append("")
    return "\n".join(out).rstrip("\n") + "\n"


def example_args(name: str) -> list[str]:
    """The example of ``name`` as the argument list its parser receives."""
    words = shlex.split(EXAMPLES[name])
    assert words[:2] == ["etrobo-dsl", name], EXAMPLES[name]
    return words[2:]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--write", action="store_true", help=f"rewrite {DOC.relative_to(ROOT)}")
    mode.add_argument("--check", action="store_true", help="exit 1 if the page is out of date")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = DOC.read_text(encoding="utf-8") if DOC.is_file() else ""
        if current != text:
            print(f"{DOC.relative_to(ROOT)} is out of date: run python tools/gen_cli_doc.py --write",
                  file=sys.stderr)
            return 1
        return 0
    if args.write:
        fd, tmp = tempfile.mkstemp(dir=DOC.parent, prefix=".cli.md.", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, DOC)
        print(f"wrote {DOC.relative_to(ROOT)}")
        return 0
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
