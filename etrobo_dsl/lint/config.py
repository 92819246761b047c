"""Lint configuration: ``[tool.etrobo-dsl]`` in the nearest pyproject.toml.

```toml
[tool.etrobo-dsl]
select = ["E", "W"]          # code prefixes, codes or rule names; empty = all
ignore = ["W110"]
severity = { unreachable-state = "error", W211 = "info" }
requirements = "strategies/requirements.yaml"   # relative to this file
```
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

from etrobo_dsl.errors import UsageError

SEVERITIES = ("error", "warning", "info")
TABLE = "etrobo-dsl"


@dataclass(frozen=True)
class LintConfig:
    select: tuple[str, ...] = ()
    ignore: tuple[str, ...] = ()
    severity: Mapping[str, str] = field(default_factory=dict)
    requirements: str | None = None
    #: the pyproject.toml this came from (findings about the config point there)
    path: str | None = None
    #: problems found while reading it, reported as E902 bad-config
    problems: tuple[str, ...] = ()

    def merged(self, *, select: Iterable[str] = (), ignore: Iterable[str] = (),
               requirements: str | None = None) -> LintConfig:
        """Command-line options on top: --select replaces, --ignore adds."""
        sel = tuple(select)
        return LintConfig(sel or self.select, self.ignore + tuple(ignore), self.severity,
                          requirements or self.requirements, self.path, self.problems)


def _toml_load(text: str) -> dict[str, Any]:
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # Python 3.10
        import tomli as tomllib
    return tomllib.loads(text)


def find_pyproject(start: str | Path) -> Path | None:
    """The nearest pyproject.toml at or above ``start`` that has ``[tool.etrobo-dsl]``."""
    here = Path(start).resolve()
    if here.is_file() or not here.exists():
        here = here.parent
    for folder in (here, *here.parents):
        candidate = folder / "pyproject.toml"
        if candidate.is_file():
            try:
                text = candidate.read_text(encoding="utf-8")
            except OSError:
                continue
            if f"[tool.{TABLE}]" in text or f'[tool."{TABLE}"]' in text:
                return candidate
    return None


def load_config(start_dir: str | Path) -> LintConfig:
    """Read the configuration that applies to files under ``start_dir``."""
    path = find_pyproject(start_dir)
    if path is None:
        return LintConfig()
    try:
        data = _toml_load(path.read_text(encoding="utf-8"))
    except Exception as exc:  # noqa: BLE001 - tomllib.TOMLDecodeError and I/O errors
        raise UsageError(f"{path}: cannot read the configuration: {exc}") from None
    table = data.get("tool", {}).get(TABLE, {})
    problems: list[str] = []

    def strings(key: str) -> tuple[str, ...]:
        value = table.get(key, [])
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            problems.append(f"'{key}' must be a list of strings")
            return ()
        return tuple(value)

    known = {"select", "ignore", "severity", "requirements"}
    for key in table:
        if key not in known:
            problems.append(f"unknown setting '{key}' (settings: {', '.join(sorted(known))})")
    severity = table.get("severity", {})
    if not isinstance(severity, dict):
        problems.append("'severity' must be a table of code = \"error|warning|info\"")
        severity = {}
    for key, value in severity.items():
        if value not in SEVERITIES:
            problems.append(f"severity of '{key}' must be error, warning or info; got {value!r}")
    severity = {k: v for k, v in severity.items() if v in SEVERITIES}
    req = table.get("requirements")
    if req is not None and not isinstance(req, str):
        problems.append("'requirements' must be a path string")
        req = None
    if req:
        req = str((path.parent / req))
    return LintConfig(strings("select"), strings("ignore"), severity, req, str(path),
                      tuple(problems))


def matches(code: str, name: str, patterns: Iterable[str]) -> bool:
    """ruff-style: a pattern is a code prefix (``E2``), a code, a rule name or ``ALL``."""
    for pat in patterns:
        p = pat.strip()
        if p == "ALL" or p == name or (p and code.upper().startswith(p.upper())):
            return True
    return False


def pattern_is_known(pattern: str, rules: Iterable[tuple[str, str]]) -> bool:
    p = pattern.strip()
    return p == "ALL" or any(p == name or code.upper().startswith(p.upper())
                             for code, name in rules)


def severity_for(code: str, name: str, overrides: Mapping[str, str]) -> str | None:
    """The configured severity: a rule name or the longest matching code prefix wins."""
    if name in overrides:
        return overrides[name]
    best: tuple[int, str] | None = None
    for key, value in overrides.items():
        if code.upper().startswith(key.upper()) and (best is None or len(key) > best[0]):
            best = (len(key), value)
    return best[1] if best else None
