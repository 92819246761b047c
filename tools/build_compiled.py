"""Compile the closed loop's hot modules with mypyc, in place (see ``etrobo_dsl/compiled.py``).

    python tools/build_compiled.py              # this checkout: .so files beside the .py files
    python tools/build_compiled.py --clean      # remove them: pure Python again
    python tools/build_compiled.py --root DIR   # the package copy under DIR (the tests use this)

Needs mypy (the ``[test]`` extra) and a C compiler; mypyc type-checks with the mypy
settings of ``ROOT/pyproject.toml`` (copy it beside a package copy). The sources stay as they are; Python
loads a module's extension in preference to its ``.py`` file, so removing the extensions
(``--clean``) restores the pure build. Rebuild after editing a compiled module: a stale
extension would run the old code. Exit 0 on success, 1 when the build fails, 2 when mypy
or the compiler is missing.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.machinery
import io
import os
import runpy
import shutil
import sys
import sysconfig
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]


def _listing(root: Path) -> dict[str, Any]:
    """``root``'s ``etrobo_dsl/compiled.py``, run by path (without importing the package):
    its ``MODULES`` and ``extensions()``."""
    return runpy.run_path(str(root / "etrobo_dsl" / "compiled.py"))


def extensions(root: Path) -> list[Path]:
    """The compiled extensions under ``root``'s package."""
    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    return sorted(p for p in (root / "etrobo_dsl").rglob("*") if p.name.endswith(suffixes))


def compiler() -> str | None:
    """The C compiler Python's build uses, when it is installed."""
    cc = (sysconfig.get_config_var("CC") or "cc").split()[0]
    return shutil.which(cc)


def build(root: Path, quiet: bool = True) -> int:
    try:
        import mypyc.build  # noqa: F401 - compiled.extensions() uses it
        from setuptools import setup
    except ImportError as exc:
        print(f"build_compiled: needs mypy and setuptools ({exc}): pip install -e '.[test]'", file=sys.stderr)
        return 2
    if compiler() is None:
        print("build_compiled: no C compiler found (sysconfig CC); the pure build is unaffected",
              file=sys.stderr)
        return 2
    listing = _listing(root)
    here = os.getcwd()
    out = io.StringIO()
    with tempfile.TemporaryDirectory(prefix="etrobo-mypyc-") as tmp:
        os.chdir(root)  # mypyc names the modules by their paths from here
        try:
            with contextlib.redirect_stdout(out) if quiet else contextlib.nullcontext():
                exts = listing["extensions"](target_dir=str(Path(tmp) / "c"))  # the generated C
                setup(name="etrobo-dsl-compiled", ext_modules=exts, script_args=[
                    "-q", "build_ext", "--inplace", "-b", str(Path(tmp) / "lib"),
                    "-t", str(Path(tmp) / "tmp")])
        except (SystemExit, Exception) as exc:  # mypy's type errors end in SystemExit
            print(out.getvalue(), end="")
            print(f"build_compiled: the build failed: {exc}", file=sys.stderr)
            return 1
        finally:
            os.chdir(here)
    print(f"build_compiled: {len(listing['MODULES'])} modules compiled under {root / 'etrobo_dsl'} "
          f"({len(extensions(root))} extensions)")
    return 0


def clean(root: Path) -> int:
    found = extensions(root)
    for p in found:
        p.unlink()
    print(f"build_compiled: removed {len(found)} extensions; {root / 'etrobo_dsl'} is pure Python")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="the directory holding etrobo_dsl/")
    ap.add_argument("--clean", action="store_true", help="remove the compiled extensions")
    ap.add_argument("--verbose", action="store_true", help="show mypyc's and the compiler's output")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    if not (root / "etrobo_dsl" / "compiled.py").is_file():
        print(f"build_compiled: {root} holds no etrobo_dsl/compiled.py", file=sys.stderr)
        return 2
    return clean(root) if args.clean else build(root, quiet=not args.verbose)


if __name__ == "__main__":
    sys.exit(main())
