"""Write docs/cli.md, the reference of every ``etrobo-dsl`` command, from the argparse parsers.

    python tools/gen_cli_doc.py            # print the reference
    python tools/gen_cli_doc.py --write    # rewrite docs/cli.md
    python tools/gen_cli_doc.py --check    # exit 1 when docs/cli.md is out of date

The options come from each command's own ``add_arguments`` (so the page cannot drift
from ``--help``); the one example of each command is written here, its exit codes come
from ``etrobo_dsl/cli/exitcodes.py`` (which ``--help`` prints too), and ``tests/cli/test_cli_doc.py`` checks that every example parses with its command's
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
    "robustness": "etrobo-dsl robustness examples/01_line_trace.etr -n 3 --items 22:30",
    "sweep": "etrobo-dsl sweep strategies/r_course.etr --grid back_up=0mm..30mm:5mm -n 30 --section figure_l",
    "tune": "etrobo-dsl tune strategies/r_course.etr --param back_up -n 40 --storage study.db --write-strategy tuned.etr",
    "trace": "etrobo-dsl trace strategies/r_course.etr strategies/l_course.etr -r strategies/requirements.yaml",
    "run": "etrobo-dsl run strategies/r_course.etr --device nxt --address usb --trace robot.npz",
    "fit-robot": "etrobo-dsl fit-robot run.trace --robot nxtrike -o my_robot.yaml",
    "courses": "etrobo-dsl courses",
    "help": "etrobo-dsl help language",
    "lsp": "etrobo-dsl lsp --stdio",
    "sim-server": "etrobo-dsl sim-server --course oval --robot hackev --once",
}

from etrobo_dsl.cli.exitcodes import EXIT_CODES  # noqa: E402 - the one table, shared with --help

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
