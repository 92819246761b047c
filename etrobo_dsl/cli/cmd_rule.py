"""``etrobo-dsl rule CODE``: print a lint rule's documentation (by code or name)."""

from __future__ import annotations

import argparse
import sys


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("rule", nargs="?", metavar="CODE", help="rule code (E205) or name")
    parser.add_argument("--list", action="store_true", help="list every rule")
    parser.add_argument("--markdown", action="store_true",
                        help="print all rules as markdown (docs/rules.md; also etrobo-dsl help rules)")


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.lint.engine import all_rules, get_rule
    from etrobo_dsl.lint.ruledoc import markdown, rule_list, rule_text
    from etrobo_dsl.lint.util import suggest
    from etrobo_dsl.textsafe import escape_controls

    if args.markdown:
        sys.stdout.write(markdown())
        return 0
    if args.list:
        sys.stdout.write(rule_list())
        return 0
    if not args.rule:
        # the usage and what to type next, not 80 lines of list that scroll the usage away
        usage = argparse.ArgumentParser(prog="etrobo-dsl rule")
        add_arguments(usage)
        sys.stderr.write(usage.format_usage())
        print("etrobo-dsl rule: give a rule code or name, e.g. 'etrobo-dsl rule E101'\n"
              "  hint: 'etrobo-dsl rule --list' lists every rule", file=sys.stderr)
        return 2
    rule = get_rule(args.rule)
    if rule is None:
        names = [r.code for r in all_rules()] + [r.name for r in all_rules()]
        best = suggest(args.rule, names) or suggest(args.rule.upper(), names)
        hint = f" (did you mean '{best}'?)" if best else " (see `etrobo-dsl rule --list`)"
        print(f"etrobo-dsl: unknown rule '{escape_controls(args.rule)}'{escape_controls(hint)}",
              file=sys.stderr)
        return 2
    # W903's failing examples hold bidirectional controls: shown as escapes on a terminal
    sys.stdout.write(escape_controls(rule_text(rule), keep="\n\t"))
    return 0
