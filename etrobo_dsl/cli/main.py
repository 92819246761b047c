"""``etrobo-dsl`` entry point.

Each command is a module ``etrobo_dsl.cli.cmd_<name>`` with ``add_arguments(parser)``
and ``run(args) -> int``; its one-line help lives only in ``COMMANDS`` below, so
``etrobo-dsl --help`` imports no command module. Modules are imported only when
their command runs, so ``etrobo-dsl lint`` never imports the simulator.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from typing import Sequence

from etrobo_dsl import __version__

#: command name -> (module, one-line help). Order is the order in --help.
COMMANDS: dict[str, tuple[str, str]] = {
    "lint": ("cmd_lint", "check strategy files: every problem at once"),
    "rule": ("cmd_rule", "print the documentation of a lint rule"),
    "fmt": ("cmd_fmt", "print or rewrite the canonical text form"),
    "convert": ("cmd_convert", "convert a strategy between YAML and .etr"),
    "schema": ("cmd_schema", "print the JSON Schema of the YAML syntax"),
    "graph": ("cmd_graph", "draw state machines as mermaid or dot"),
    "primitives": ("cmd_primitives", "list the primitive catalog"),
    "sim": ("cmd_sim", "simulate a strategy and print its score"),
    "score": ("cmd_score", "simulate the L and R strategies and print the combined score"),
    "plot": ("cmd_plot", "draw a run from its trace file"),
    "replay": ("cmd_replay", "write a self-contained HTML page that replays traces"),
    "diff": ("cmd_diff", "compare two runs: where they part, event and duration differences"),
    "trials": ("cmd_trials", "run many randomized trials and summarise success rates"),
    "sweep": ("cmd_sweep", "run trials over a parameter grid"),
    "robustness": ("cmd_robustness", "find each param's and literal's window in which the sections still clear"),
    "tune": ("cmd_tune", "search params' ranges (Optuna) for the fastest setting that completes reliably"),
    "trace": ("cmd_trace", "print the requirements traceability matrix"),
    "run": ("cmd_run", "run a strategy on a robot through a device backend"),
    "sim-server": ("cmd_sim_server", "stand in for the official simulator (UDP) on loopback"),
    "fit-robot": ("cmd_fit_robot", "fit a robot profile's motor, steering and sensor values to recorded runs and etrobo-python run logs"),
    "courses": ("cmd_courses", "list the shipped courses and robot profiles"),
    "lsp": ("cmd_lsp", "serve the Language Server Protocol for editors (stdio)"),
    "help": ("cmd_help", "print a reference page shipped with etrobo-dsl (language, rules, cli, ...)"),
}

EXIT_INTERNAL = 3


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="etrobo-dsl",
        description="Strategy language, linter, simulator and runtime for line-tracing robots.",
        epilog="Run 'etrobo-dsl COMMAND --help' for a command's options, 'etrobo-dsl help cli' for "
               "all of them and 'etrobo-dsl help' for the reference pages installed with it. "
               "Exit codes: 0 ok, 1 findings or a refused strategy, 2 usage error or unreadable "
               "input, 3 internal error (please report it), 130 interrupted.",
    )
    parser.add_argument("-V", "--version", action="version", version=f"etrobo-dsl {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (_module, help_text) in COMMANDS.items():
        sub.add_parser(name, help=help_text, add_help=False)
    return parser


def _command_parser(name: str) -> tuple[argparse.ArgumentParser, object]:
    module_name, help_text = COMMANDS[name]
    module = importlib.import_module(f"etrobo_dsl.cli.{module_name}")
    parser = argparse.ArgumentParser(prog=f"etrobo-dsl {name}", description=help_text)
    module.add_arguments(parser)  # type: ignore[attr-defined]
    if parser.epilog is None:  # trials and sweep write their own
        from etrobo_dsl.cli.exitcodes import epilog

        parser.epilog = epilog(name)
    return parser, module


def main(argv: Sequence[str] | None = None) -> int:
    from etrobo_dsl.errors import EtroboError
    from etrobo_dsl.textsafe import escape_controls

    args_list = list(sys.argv[1:] if argv is None else argv)
    top = build_parser()
    if not args_list or args_list[0] in ("-h", "--help"):
        top.print_help()
        return 0 if args_list else 2
    if args_list[0] in ("-V", "--version"):
        top.parse_args(args_list)
    name = args_list[0]
    if name not in COMMANDS:
        import difflib

        close = difflib.get_close_matches(name, COMMANDS, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        print(f"etrobo-dsl: unknown command '{name}'{hint}", file=sys.stderr)
        return 2
    try:
        parser, module = _command_parser(name)
        try:
            args = parser.parse_args(args_list[1:])
        except SystemExit as exc:  # argparse: --help (0) or usage error (2)
            return int(exc.code or 0)
        return int(module.run(args))  # type: ignore[attr-defined]
    except EtroboError as exc:  # the message may quote user text: no terminal controls
        print(f"etrobo-dsl: error: {escape_controls(str(exc), keep=chr(10))}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("etrobo-dsl: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except Exception as exc:  # noqa: BLE001 - last line of defence: no bare traceback
        print(
            f"etrobo-dsl: internal error: {type(exc).__name__}: {escape_controls(str(exc))}\n"
            "  This is a bug in etrobo-dsl; please report it with the command you ran "
            "(set ETROBO_DSL_DEBUG=1 for the traceback).",
            file=sys.stderr,
        )
        import os

        if os.environ.get("ETROBO_DSL_DEBUG"):
            import traceback

            traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
