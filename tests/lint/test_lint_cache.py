"""The lint result cache of ``sim`` (etrobo_dsl.lintcache): a hit gives what a new lint
gives; a damaged, foreign or out-of-date entry is ignored and rewritten."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import etrobo_dsl.lint
from etrobo_dsl import cachefile, ircodec, lintcache
from etrobo_dsl.errors import StrategyError
from etrobo_dsl.simulate import load_checked, simulate

ROOT = Path(__file__).resolve().parents[2]
OVAL = ROOT / "etrobo_dsl" / "data" / "courses" / "oval.yaml"

# an unused param is a warning, so the cached findings are not empty
STRATEGY = """\
strategy cached
robot nxtrike
course "my_oval.yaml"
param spare = 10 mm
calibration { black = sample  white = sample  threshold = 50 % }
profile steady = pid(kp=1, ki=0, kd=0.05, speed=50 %)
plan {
  section lap {
    do line_trace(edge=left, profile=steady)
    until course_distance >= 1500 mm
  }
}
"""


@pytest.fixture()
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    return tmp_path / "cache" / "etrobo-dsl" / "lint"


@pytest.fixture()
def strategy(tmp_path: Path) -> str:
    shutil.copy(OVAL, tmp_path / "my_oval.yaml")
    path = tmp_path / "s.etr"
    path.write_text(STRATEGY)
    return str(path)


class Spy:
    """Counts the real lints (cache misses)."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls = 0
        real = etrobo_dsl.lint.lint_file

        def lint_file(*a: Any, **kw: Any) -> Any:
            self.calls += 1
            return real(*a, **kw)

        monkeypatch.setattr(etrobo_dsl.lint, "lint_file", lint_file)


def _same(a: Any, b: Any) -> None:
    """Equal reports, spans included (the IR's equality leaves spans out)."""
    assert a.path == b.path and a.source == b.source
    assert a.diagnostics == b.diagnostics and a.strategy == b.strategy
    assert json.dumps(ircodec.encode_strategy(a.strategy)) == json.dumps(ircodec.encode_strategy(b.strategy))
    assert ircodec.encode_diagnostics(a.diagnostics) == ircodec.encode_diagnostics(b.diagnostics)


def _entries(cache: Path) -> list[Path]:
    return sorted(cache.glob("*.json")) if cache.is_dir() else []


def test_a_hit_equals_a_new_lint(cache: Path, strategy: str, monkeypatch: pytest.MonkeyPatch) -> None:
    spy = Spy(monkeypatch)
    fresh = load_checked(strategy, ["spare=12mm"])
    assert spy.calls == 1 and len(_entries(cache)) == 1
    assert fresh.diagnostics and not fresh.has_errors  # a warning is kept with the verdict
    hit = load_checked(strategy, ["spare=12mm"])
    assert spy.calls == 1  # read from the cache
    _same(hit, fresh)
    _same(hit, etrobo_dsl.lint.lint_file(strategy, overrides=["spare=12mm"]))
    load_checked(strategy)  # other overrides: another entry
    assert spy.calls == 3 and len(_entries(cache)) == 2


def test_a_hit_gives_the_same_run(cache: Path, strategy: str, monkeypatch: pytest.MonkeyPatch) -> None:
    def record(run: dict[str, Any]) -> dict[str, Any]:
        timing = ("wall_time_s", "setup_s", "course_s", "run_wall_s", "raster")
        return {k: v for k, v in run.items() if k not in timing}

    monkeypatch.setenv("ETROBO_DSL_NO_CACHE", "1")
    uncached = simulate(strategy, events=True)
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE")
    spy = Spy(monkeypatch)
    first, second = simulate(strategy, events=True), simulate(strategy, events=True)
    assert spy.calls == 1
    assert record(uncached) == record(first) == record(second)
    assert uncached["sim_time_s"] == second["sim_time_s"] > 0 and uncached["ticks"] == second["ticks"]


def _damage(path: Path, how: str) -> None:
    raw = path.read_bytes()
    head, _, body = raw.partition(b"\n")
    if how == "truncated":
        path.write_bytes(raw[: len(raw) // 2])
    elif how == "garbage":
        path.write_bytes(b"\x00\xff" * 100)
    elif how == "foreign-format":
        header = json.loads(head)
        header["format"] = lintcache.FORMAT + 1
        path.write_bytes(json.dumps(header).encode() + b"\n" + body)
    elif how == "wrong-key":  # a valid entry of another strategy copied over this one
        data = json.loads(body)
        cachefile.save(path, lintcache.FORMAT, "0" * 32, data)
    elif how == "hostile-ir":  # a sound header over an IR naming a class it may not
        data = json.loads(body)
        data["strategy"]["t"] = "Path"
        cachefile.save(path, lintcache.FORMAT, path.stem, data)
    elif how == "error-verdict":  # an entry saying "clean" with an error finding in it
        data = json.loads(body)
        data["diagnostics"].append(["E201", "x", "error", "m", None, None, []])
        cachefile.save(path, lintcache.FORMAT, path.stem, data)
    elif how == "fifo":
        path.unlink()
        os.mkfifo(path)
    else:
        raise AssertionError(how)


@pytest.mark.parametrize("how", ["truncated", "garbage", "foreign-format", "wrong-key",
                                 "hostile-ir", "error-verdict", "fifo"])
def test_a_bad_entry_is_ignored_and_repaired(cache: Path, strategy: str, how: str,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    fresh = load_checked(strategy)
    (entry,) = _entries(cache)
    _damage(entry, how)
    spy = Spy(monkeypatch)
    again = load_checked(strategy)  # not a hang on the FIFO, not a traceback
    assert spy.calls == 1
    _same(again, fresh)
    assert entry.is_file() and not entry.is_symlink()
    load_checked(strategy)
    assert spy.calls == 1  # the rewritten entry is read


def test_a_changed_course_file_is_linted_again(cache: Path, strategy: str,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    load_checked(strategy)
    spy = Spy(monkeypatch)
    course = Path(strategy).with_name("my_oval.yaml")
    course.write_text("not_a_course: true\n")
    with pytest.raises(StrategyError) as err:
        load_checked(strategy)
    assert spy.calls == 1 and "course" in str(err.value.diagnostics[0].message)
    shutil.copy(OVAL, course)
    load_checked(strategy)
    assert spy.calls == 1  # the original content again: the first entry fits


def test_changed_inputs_are_linted_again(cache: Path, strategy: str, tmp_path: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    first = load_checked(strategy)
    spy = Spy(monkeypatch)
    Path(strategy).write_text(STRATEGY.replace("10 mm", "11 mm"))  # the file itself
    assert load_checked(strategy).strategy != first.strategy and spy.calls == 1
    # a configuration appears above the file: its findings' severities change
    code = first.diagnostics[0].code
    (tmp_path / "pyproject.toml").write_text(f'[tool.etrobo-dsl]\nignore = ["{code}"]\n')
    assert not load_checked(strategy).diagnostics and spy.calls == 2
    monkeypatch.setattr(cachefile, "_package_digest", "another build of the package")
    load_checked(strategy)
    assert spy.calls == 3


def test_an_unwritable_cache_folder_still_lints(cache: Path, strategy: str,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    from etrobo_dsl.errors import UsageError

    def refuse(*_a: Any, **_kw: Any) -> Any:
        raise UsageError("cannot write the cache file: Read-only file system")

    monkeypatch.setattr(cachefile, "atomic_output", refuse)
    spy = Spy(monkeypatch)
    one, two = load_checked(strategy), load_checked(strategy)
    assert spy.calls == 2 and not _entries(cache)
    _same(one, two)


def test_a_hit_imports_no_rules(cache: Path, strategy: str) -> None:
    """What the cache saves: the second process never imports the linter's rules."""
    code = ("import sys; from etrobo_dsl.simulate import load_checked; load_checked(sys.argv[1]);"
            "print(sorted(m for m in sys.modules if m.startswith(('etrobo_dsl.lint.', 'etrobo_dsl.lang.parser'))))")
    env = {**os.environ, "XDG_CACHE_HOME": str(cache.parents[1])}
    runs = [subprocess.run([sys.executable, "-c", code, strategy], env=env, capture_output=True,
                           text=True, timeout=60, check=True).stdout for _ in range(2)]
    assert "etrobo_dsl.lint.engine" in runs[0]
    assert runs[1].strip() == "[]", runs[1]


def test_the_schema_names_every_field_of_every_node() -> None:
    from dataclasses import fields

    for name, schema in ircodec.SCHEMA.items():
        assert [f.name for f in fields(ircodec.CLASSES[name])] == list(schema), name
