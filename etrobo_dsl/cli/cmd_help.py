"""``etrobo-dsl help [TOPIC]``: the reference pages shipped in the package.

The pages of ``docs/`` (language, rules, cli, runtime, mechanisms, courses,
experiments, devices, facts, ...) are installed with etrobo-dsl, so ``--help`` can
name them wherever the package is: ``etrobo-dsl help language`` prints one.
"""

from __future__ import annotations

import argparse
import sys
from importlib import resources


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("topic", nargs="?", metavar="TOPIC",
                        help="a page: language, rules, cli, runtime, mechanisms, courses, "
                        "experiments, devices, facts, guide, lang-internals (none: list them)")
    parser.add_argument("--path", action="store_true", help="print where the page is installed")


def _pages() -> dict[str, object]:
    root = resources.files("etrobo_dsl") / "docs"
    try:
        return {p.name[:-3]: p for p in root.iterdir() if p.name.endswith(".md")}
    except (FileNotFoundError, NotADirectoryError):
        return {}


def _title(page: object) -> str:
    for line in page.read_text(encoding="utf-8").splitlines():  # type: ignore[attr-defined]
        if line.startswith("# "):
            return line[2:].strip()
    return ""


def run(args: argparse.Namespace) -> int:
    from etrobo_dsl.errors import UsageError

    pages = _pages()
    if not pages:
        raise UsageError("the documentation pages are not installed with this copy of etrobo-dsl")
    if not args.topic:
        width = max(len(n) for n in pages)
        print("etrobo-dsl help TOPIC prints one of these pages:")
        for name in sorted(pages):
            print(f"  {name:<{width}}  {_title(pages[name])}")
        return 0
    page = pages.get(args.topic.removesuffix(".md"))
    if page is None:
        import difflib

        close = difflib.get_close_matches(args.topic, list(pages), n=1)
        raise UsageError(f"no help topic '{args.topic}'",
                         hint=f"did you mean '{close[0]}'?" if close else "etrobo-dsl help lists them")
    if args.path:
        print(page)
        return 0
    sys.stdout.write(page.read_text(encoding="utf-8"))  # type: ignore[attr-defined]
    return 0
