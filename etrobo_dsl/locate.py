"""Finding the course and the robot profile a strategy names.

``course R`` and ``robot nxtrike`` name shipped files (``etrobo_dsl/data/courses/``,
``etrobo_dsl/data/robots/``); ``course "../mine/R_x.yaml"`` is a path to the user's own
file, resolved relative to the strategy file (an absolute path stays as it is). A
command-line ``--course``/``--robot`` is a name or a path relative to the working
directory. The linter uses this too: it checks a course file's YAML here without the simulator;
``sim`` and the other commands then build the course (:func:`etrobo_dsl.sim.load_course`).
"""

from __future__ import annotations

import os
import re
from functools import lru_cache
from pathlib import Path
from typing import Any

from etrobo_dsl.fileio import input_problem

__all__ = ["course_file_problem", "course_file_time_limit", "is_path", "resolve",
           "strategy_course", "strategy_robot"]

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def is_path(ref: str) -> bool:
    """True when ``ref`` is a file path rather than the short name of a shipped file."""
    return not _NAME.match(ref)


def resolve(ref: str | None, strategy_path: str | os.PathLike[str] | None) -> str | None:
    """``ref`` as the simulator and the linter load it: a shipped name unchanged, a
    relative path joined to the strategy file's directory."""
    if ref is None or not is_path(ref):
        return ref
    path = Path(ref).expanduser()
    if not path.is_absolute() and strategy_path:
        path = Path(strategy_path).parent / path
    return os.path.normpath(path)


def strategy_course(strategy: object, strategy_path: str | os.PathLike[str] | None,
                    override: str | None = None) -> str | None:
    """The course a run uses: ``override`` (from the command line) or the strategy's
    own ``course``, resolved against its file."""
    return override or resolve(getattr(strategy, "course", None), strategy_path)


def strategy_robot(strategy: object, strategy_path: str | os.PathLike[str] | None,
                   override: str | None = None, default: str = "nxtrike") -> str:
    """The robot profile a run uses: ``override``, the strategy's ``robot`` (resolved
    against its file) or ``default``."""
    return override or resolve(getattr(strategy, "robot", None), strategy_path) or default


def _read_course_yaml(path: str) -> tuple[Any, str | None]:
    """The YAML of a course file and ``None``, or ``None`` and what is wrong with it."""
    p = Path(path)
    problem = input_problem(p, missing="not found")
    if problem == "not found":
        return None, f"course file {path!r} not found"
    if problem is not None:  # a FIFO would hang the read: named, never opened
        return None, f"course file {path!r} is not a file: {problem}"
    import yaml

    try:
        data = yaml.safe_load(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as exc:
        return None, f"malformed course file {path!r}: cannot read it as UTF-8 text ({exc})"
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        at = f" (line {mark.line + 1})" if mark is not None else ""
        return None, f"malformed course file {path!r}: not valid YAML{at}"
    if not isinstance(data, dict) or "line" not in data:
        return None, f"malformed course file {path!r}: it must be a mapping with a 'line'"
    return data, None


@lru_cache(maxsize=32)
def _course_yaml(path: str, mtime_ns: int) -> tuple[Any, str | None]:
    return _read_course_yaml(path)


def _cached_course_yaml(path: str) -> tuple[Any, str | None]:
    try:
        mtime = Path(path).stat().st_mtime_ns
    except OSError:
        return _read_course_yaml(path)
    return _course_yaml(path, mtime)


def course_file_problem(path: str) -> str | None:
    """Why the course file at ``path`` cannot be a course (missing, or malformed), or
    ``None``. The whole format is checked when a command builds the course."""
    return _cached_course_yaml(path)[1]


def course_file_time_limit(path: str) -> float | None:
    """The course file's top-level ``time_limit_s`` (``None`` if absent or unreadable)."""
    data = _cached_course_yaml(path)[0]
    raw = data.get("time_limit_s") if isinstance(data, dict) else None
    if isinstance(raw, (int, float)) and not isinstance(raw, bool):
        return float(raw)
    return None
