"""Fuzz the commands with mutated strategies (both syntaxes) and course files.

    python tools/fuzz.py                      # 10,000 inputs of each kind, seed 0
    python tools/fuzz.py -n 200 --kind course # fewer, one kind
    python tools/fuzz.py --keep fuzz-found    # save every input that gave exit 3

Each input is a seed file (the test strategy ``tests/lang/data/full.*``, the shipped
strategies, the shipped courses) with one to four random edits: a span deleted,
duplicated or replaced, a piece inserted (characters that matter to the grammars, and
hostile values: ``1e400``, 400 digits, ``.nan``, CR and U+2028 line breaks, deep
brackets, a division by a value minus itself), or a number swapped for a hostile one.
The same seed gives the same inputs. Every input runs through the CLI's in-process
entry point (:func:`etrobo_dsl.cli.main.main`): strategies with ``lint``, ``convert``
to the other syntax, and (``.etr``) ``fmt``; courses with ``sim`` of a short strategy
on them. Exit 3 (an internal error) or an exception out of ``main`` is a failure: the
summary counts them, the exit status is 1 when there is one.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import random
import re
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Callable, Iterator

ROOT = Path(__file__).resolve().parents[1]
KINDS = ("etr", "yaml", "course")

#: what an edit inserts: characters and words of both grammars (as tests/lang/test_property.py
#: uses) and the hostile values of issue 18
PIECES = (list("{}()[],:=-><!#\"'&*|%.\n\t ") +
          ["on", "yes", "state", "req", "mm", "->", "..", "!!python/object", "&a", "*a", "- ", ": ",
           "1e999", "not", "final", "1e400", "1e-400", "1e308 m", "1e300 mm * 1e300", "9" * 400,
           "0x" + "F" * 300, ".nan", ".inf", "-.inf", "\r", "\r\n", "\u2028", "\x85", "\u2029", "\x00",
           "\x1b[2J", "(" * 120, "[" * 80, "{" * 80, " + 1" * 120, " or x" * 60,
           "distance / (distance - distance)", "/ 0", "[[step]]", "0.5", "-5", "1e9"])
#: numbers a value is swapped for
NUMBERS = ["0", "-1", "0.5", "1e9", "1e10", "-1e9", "1e400", "1e-400", ".nan", ".inf", "-.inf", "9" * 400,
           "0x" + "F" * 300, "99999999999", "1e308", "4.9e-324", "[1, 2]", "'7'", "null", "true"]
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?![\w.])")


def seeds(kind: str) -> list[tuple[str, str]]:
    """(file name, text) of the files the inputs of ``kind`` are made from."""
    if kind == "course":
        paths = sorted((ROOT / "etrobo_dsl" / "data" / "courses").glob("*.yaml"))
    else:
        paths = [ROOT / "tests" / "lang" / "data" / f"full.{kind}",
                 *sorted((ROOT / "strategies").glob(f"*_course.{kind}"))]
    return [(p.name, p.read_text(encoding="utf-8")) for p in paths]


def mutate(text: str, rng: random.Random) -> str:
    """``text`` with one to four random edits (the edits of tests/lang/test_property.py,
    plus repeated spans and swapped numbers)."""
    for _ in range(rng.randint(1, 4)):
        i = rng.randint(0, len(text))
        j = rng.randint(i, min(len(text), i + 40))
        piece = "".join(rng.choice(PIECES) for _ in range(rng.randint(1, 3)))
        head, span, tail = text[:i], text[i:j], text[j:]
        edit = rng.choice(("delete", "insert", "replace", "duplicate", "number", "number"))
        if edit == "number":
            text = _swap_number(text, rng)
        else:
            middle = {"delete": "", "insert": piece + span, "replace": piece,
                      "duplicate": span * (rng.randint(1, 3) + 1)}[edit]
            text = head + middle + tail
    return text


def _swap_number(text: str, rng: random.Random) -> str:
    found = list(_NUMBER.finditer(text))
    if not found:
        return text
    m = rng.choice(found)
    return text[:m.start()] + rng.choice(NUMBERS) + text[m.end():]


def inputs(kind: str, count: int, seed: int) -> Iterator[tuple[str, str]]:
    """``count`` mutated inputs of ``kind``: (seed file name, text)."""
    rng = random.Random(f"{seed}-{kind}")
    pool = seeds(kind)
    for _ in range(count):
        name, text = rng.choice(pool)
        yield name, mutate(text, rng)


def commands(kind: str, path: Path, out: Path) -> list[list[str]]:
    """The command lines one input of ``kind`` at ``path`` runs through."""
    if kind == "course":
        return [["sim", str(ROOT / "tests" / "cli" / "data" / "short.etr"), "--course", str(path)]]
    other = "yaml" if kind == "etr" else "etr"
    runs = [["lint", str(path)], ["convert", str(path), "--to", other, "-o", str(out / f"x.{other}")]]
    if kind == "etr":
        runs.append(["fmt", str(path)])
    return runs


def run_cli(args: list[str]) -> tuple[int, str]:
    """Exit code and output of ``etrobo-dsl ARGS`` in this process (an exception: 3)."""
    from etrobo_dsl.cli.main import main

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            code = main(args)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 2
        except Exception as exc:  # noqa: BLE001 - the fuzzer reports whatever escapes
            buf.write(f"exception out of main: {type(exc).__name__}: {exc}")
            code = 3
    return code, buf.getvalue()


def fuzz(kind: str, count: int, seed: int, keep: Path | None = None,
         report: Callable[[str], None] = print, progress: int = 0) -> Counter[int]:
    """Run ``count`` inputs of ``kind``; returns how many command runs ended with each exit code."""
    codes: Counter[int] = Counter()
    with tempfile.TemporaryDirectory(prefix=f"fuzz-{kind}-") as tmp:
        folder = Path(tmp)
        ext = "yaml" if kind == "course" else kind
        for number, (name, text) in enumerate(inputs(kind, count, seed)):
            path = folder / f"input.{ext}"
            path.write_text(text, encoding="utf-8", errors="surrogatepass", newline="")
            for args in commands(kind, path, folder):
                code, output = run_cli(args)
                codes[code] += 1
                if code == 3:
                    why = [ln for ln in output.splitlines() if "internal error" in ln or "exception out" in ln]
                    report(f"exit 3: {kind} input {number} (from {name}), {args[0]}: {(why or [''])[0][:200]}")
                    sys.stdout.flush()
                    if keep is not None:
                        keep.mkdir(parents=True, exist_ok=True)
                        (keep / f"{kind}-{seed}-{number}.{ext}").write_text(
                            text, encoding="utf-8", errors="surrogatepass", newline="")
            for leftover in folder.glob("x.*"):
                leftover.unlink()
            if progress and (number + 1) % progress == 0:
                print(f"{kind}: {number + 1} inputs, exit codes {dict(sorted(codes.items()))}",
                      file=sys.stderr, flush=True)
    return codes


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=10_000, help="inputs of each kind (10000)")
    ap.add_argument("--kind", choices=(*KINDS, "all"), default="all")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--keep", type=Path, help="save the inputs that gave exit 3 in this folder")
    ap.add_argument("--progress", type=int, default=0, metavar="N",
                    help="report the exit codes so far every N inputs (on stderr)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="fuzz-cache-") as cache:
        # the course runs draw rasters: keep their disk cache out of the user's
        os.environ["XDG_CACHE_HOME"] = cache
        return _run_all(args)


def _run_all(args: argparse.Namespace) -> int:
    failed = 0
    print(f"{'kind':7} {'inputs':>7} {'runs':>7}  exit codes (runs)               seconds")
    for kind in (KINDS if args.kind == "all" else (args.kind,)):
        t0 = time.perf_counter()
        codes = fuzz(kind, args.n, args.seed, args.keep, progress=args.progress)
        seconds = time.perf_counter() - t0
        failed += codes[3]
        shown = ", ".join(f"{code}: {codes[code]}" for code in sorted(codes))
        print(f"{kind:7} {args.n:7} {sum(codes.values()):7}  {shown:32} {seconds:7.0f}")
    print("no exit 3" if not failed else f"{failed} runs ended with exit 3 (an internal error)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
