"""The lint verdict of an unchanged strategy, kept between ``sim`` runs.

``etrobo-dsl sim`` (and ``run``, and each trials worker) lints a strategy before it
binds it: what it needs from the linter is "no error-level finding", the strategy's
IR and the other findings. For a file that has not changed that answer is the same
every time, so :func:`etrobo_dsl.simulate.load_checked` keeps it in the user's cache
folder, ``$XDG_CACHE_HOME/etrobo-dsl/lint/`` (``ETROBO_DSL_NO_CACHE=1`` turns it off,
as for the course images and the parser tables), and a later run with the same
inputs reads it instead of loading the file and running the rules.

What the answer depends on, all of it in the key or checked on every read:

- the strategy file's bytes, the path it was named by, the working directory and
  ``$HOME`` (relative and ``~`` paths), the ``--set`` overrides and the
  ``--robot``/``--course`` the command line gave;
- every ``pyproject.toml`` the configuration search could read (the strategy's folder
  and each folder above it), so a changed or new ``[tool.etrobo-dsl]`` table is seen;
- the package's own files (code, grammar, shipped robots and courses: each file's
  path, size and modification time) and version, and the Python version;
- the primitives installed packages register (entry points);
- the files the strategy and its configuration name (a robot or course file given by
  path, the requirements file): their SHA-256 is stored in the entry and compared
  with the files as they are now before the entry is used.

Only a clean verdict (a strategy and no error-level finding) is stored; a strategy
with errors is linted every time, so its findings print as ``lint`` prints them. A
stored entry is a checked JSON file (:mod:`etrobo_dsl.cachefile`: header with the
format, key, size and SHA-256 of the body) whose IR and findings are rebuilt field by
field (:mod:`etrobo_dsl.ircodec`); anything damaged, foreign or out of date is ignored
and rewritten, never trusted. The folder is bounded (:data:`MAX_ENTRIES`,
:data:`MAX_CACHE_BYTES`): each write removes the least recently used entries beyond
that (:mod:`etrobo_dsl.cacheprune`). This module imports neither the linter nor the
simulator.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from pathlib import Path
from typing import Any, Sequence

from etrobo_dsl import __version__, cachefile, cacheprune, ircodec
from etrobo_dsl.diagnostics import LintReport
from etrobo_dsl.fileio import cache_dir, input_problem, read_input_bytes
from etrobo_dsl.locate import is_path, strategy_course, strategy_robot

#: bump when what is stored, or what the key covers, changes
FORMAT = 1
#: an entry larger than this is neither written nor read (r_course.etr's is ~60 KB)
MAX_ENTRY_BYTES = 32 << 20
#: a file the strategy names is hashed only up to this size (larger: not cached)
MAX_DEP_BYTES = 16 << 20
#: the robot a strategy without ``robot`` is checked against (the linter's default)
DEFAULT_ROBOT = "nxtrike"
#: strategy files the loader reads (others are refused by the linter, never cached)
SUFFIXES = (".etr", ".yaml", ".yml")
#: the folder keeps at most this many entries (~50 KB each for the seed strategies),
#: in at most this many bytes: after each write the least recently used go
MAX_ENTRIES = 256
MAX_CACHE_BYTES = 64 << 20

def _plugins() -> list[str]:
    """The primitives installed packages register, as text (the built-in ones are part
    of the package digest)."""
    from etrobo_dsl.catalog import default_catalog
    from etrobo_dsl.catalog.builtin import BUILTIN

    builtin = {id(p) for p in BUILTIN}
    return sorted(repr(p) for p in default_catalog() if id(p) not in builtin)


def file_digest(path: str | os.PathLike[str]) -> str | None:
    """SHA-256 of a regular file's bytes; ``None`` when it is not one that can be read
    (absent, a FIFO, unreadable) or is larger than :data:`MAX_DEP_BYTES`."""
    if input_problem(path) is not None:
        return None
    try:
        data = read_input_bytes(path, MAX_DEP_BYTES)
    except Exception:  # noqa: BLE001 - UsageError: gone or unreadable since the check
        return None
    return None if len(data) > MAX_DEP_BYTES else hashlib.sha256(data).hexdigest()


def _config_files(path: str) -> list[list[Any]]:
    """Each ``pyproject.toml`` the configuration search of ``path``'s folder looks at
    (:func:`etrobo_dsl.lint.config.find_pyproject`), with its digest or ``None``."""
    here = Path(path).parent.resolve()
    if here.is_file() or not here.exists():
        here = here.parent
    return [[str(c), file_digest(c) if c.is_file() else None]
            for c in (folder / "pyproject.toml" for folder in (here, *here.parents))]


class Probe:
    """The cache entry for one lint of one file: :meth:`load` it, or :meth:`save` the
    linter's report into it."""

    def __init__(self, folder: Path, path: str, data: bytes, overrides: Sequence[str],
                 robot: str | None, course: str | None) -> None:
        self.path, self.data = path, data
        self.robot, self.course = robot, course
        material = {
            "format": FORMAT, "ir": ircodec.FORMAT, "version": __version__,
            "python": list(sys.version_info[:3]), "package": cachefile.package_digest(),
            "cwd": os.getcwd(), "home": os.path.expanduser("~"), "path": path,
            "abspath": os.path.abspath(path), "sha256": hashlib.sha256(data).hexdigest(),
            "overrides": list(overrides), "robot": robot, "course": course,
            "config": _config_files(path), "plugins": _plugins(),
        }
        self.key = hashlib.sha256(json.dumps(material, sort_keys=True).encode("utf-8")).hexdigest()[:32]
        self.file = folder / f"{self.key}.json"

    def load(self) -> LintReport | None:
        """The stored report, or ``None``: no entry, a damaged or foreign one, or one
        whose named files have changed since."""
        body = cachefile.load(self.file, FORMAT, self.key, MAX_ENTRY_BYTES)
        if not isinstance(body, dict) or sorted(body) != ["deps", "diagnostics", "strategy"]:
            return None
        deps = body["deps"]
        if not (isinstance(deps, list) and all(
                isinstance(d, list) and len(d) == 2 and all(isinstance(x, str) for x in d)
                for d in deps)):
            return None
        if any(file_digest(dep) != digest for dep, digest in deps):
            return None  # a robot, course or requirements file changed
        try:
            strategy = ircodec.decode_strategy(body["strategy"])
            diagnostics = ircodec.decode_diagnostics(body["diagnostics"])
        except (ValueError, RecursionError):
            return None
        if any(d.is_error for d in diagnostics):
            return None  # never stored so: not this module's entry
        return LintReport(self.path, self.data.decode("utf-8-sig"), diagnostics, strategy)

    def _deps(self, strategy: Any) -> list[str]:
        """The files besides the strategy and the configuration that the verdict read."""
        from etrobo_dsl.lint.config import load_config

        out = []
        requirements = load_config(str(Path(self.path).parent)).requirements
        if requirements:
            out.append(requirements)
        robot = strategy_robot(strategy, self.path, self.robot, DEFAULT_ROBOT)
        course = strategy_course(strategy, self.path, self.course)
        out += [ref for ref in (robot, course) if ref and is_path(ref)]
        return out

    def save(self, report: LintReport) -> bool:
        """Store a clean report (a strategy, no error-level finding); ``False`` if not
        stored (not clean, a named file unreadable, too large, an unwritable folder)."""
        if report.strategy is None or report.has_errors:
            return False
        try:
            deps = [[dep, file_digest(dep)] for dep in self._deps(report.strategy)]
        except Exception:  # noqa: BLE001 - the configuration could not be read again
            return False
        if any(digest is None for _dep, digest in deps):
            return False
        body = {"deps": deps, "strategy": ircodec.encode_strategy(report.strategy),
                "diagnostics": ircodec.encode_diagnostics(report.diagnostics)}
        if len(json.dumps(body)) > MAX_ENTRY_BYTES:
            return False
        if not cachefile.save(self.file, FORMAT, self.key, body):
            return False
        cacheprune.prune(self.file.parent, self.file, "*.json", MAX_ENTRIES, MAX_CACHE_BYTES)
        return True


def probe(path: str, overrides: Sequence[str] = (), *, robot: str | None = None,
          course: str | None = None) -> Probe | None:
    """The cache entry for linting ``path`` so, or ``None``: caching is off, or the
    file is not a readable strategy file the loader would take as it is (the linter
    then says what is wrong with it)."""
    folder = cache_dir("lint")
    if folder is None or not path.lower().endswith(SUFFIXES) or input_problem(path) is not None:
        return None
    from etrobo_dsl.lang.limits import MAX_INPUT_BYTES

    try:
        data = read_input_bytes(path, MAX_INPUT_BYTES)
        data.decode("utf-8-sig")
    except Exception:  # noqa: BLE001 - UsageError, UnicodeDecodeError: the linter reports it
        return None
    if len(data) > MAX_INPUT_BYTES:
        return None
    return Probe(folder, path, data, overrides, robot, course)
