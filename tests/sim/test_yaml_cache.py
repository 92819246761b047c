"""Parsed course and robot files from the cache (etrobo_dsl.yamlcache): the same values
as a new parse, no YAML parser imported on a hit, nothing bad trusted."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from etrobo_dsl import cachefile, yamlcache
from etrobo_dsl.errors import CourseError
from etrobo_dsl.sim.course_io import parse_yaml

ROOT = Path(__file__).resolve().parents[2]
R_TEXT = (ROOT / "etrobo_dsl" / "data" / "courses" / "R.yaml").read_text()


@pytest.fixture()
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("ETROBO_DSL_NO_CACHE", raising=False)
    return tmp_path / "etrobo-dsl" / "yaml"


class Counter:
    def __init__(self, parse: Any) -> None:
        self.calls, self.parse = 0, parse

    def __call__(self, text: str) -> Any:
        self.calls += 1
        return self.parse(text)


def _course(text: str) -> Any:
    from etrobo_dsl.sim.course_yaml import parse_yaml as parse_text

    return parse_text(text, "R.yaml")


def test_a_hit_is_the_parse(folder: Path) -> None:
    parse = Counter(_course)
    fresh = yamlcache.cached("course", R_TEXT, parse)
    hit = yamlcache.cached("course", R_TEXT, parse)
    assert parse.calls == 1 and hit == fresh == _course(R_TEXT)
    assert json.dumps(hit) == json.dumps(fresh)  # key order and number types too
    assert parse_yaml(R_TEXT, "R.yaml") == fresh
    yamlcache.cached("course", R_TEXT + "\n# edited\n", parse)  # another text
    yamlcache.cached("robot", R_TEXT, parse)  # another kind of file: another loader
    assert parse.calls == 3


@pytest.mark.parametrize("how", ["truncated", "foreign", "fifo", "not-a-mapping"])
def test_a_bad_entry_is_parsed_again_and_rewritten(folder: Path, how: str) -> None:
    parse = Counter(_course)
    fresh = yamlcache.cached("course", R_TEXT, parse)
    (entry,) = folder.iterdir()
    if how == "truncated":
        entry.write_bytes(entry.read_bytes()[:100])
    elif how == "foreign":
        cachefile.save(entry, yamlcache.FORMAT + 1, entry.stem.split("-")[1], {"data": {"mat": 1}})
    elif how == "fifo":
        entry.unlink()
        os.mkfifo(entry)
    else:  # a sound file over a value no parse gives: the key is right, the shape not
        cachefile.save(entry, yamlcache.FORMAT, entry.stem.split("-")[1], [1, 2])
    assert yamlcache.cached("course", R_TEXT, parse) == fresh and parse.calls == 2
    assert yamlcache.cached("course", R_TEXT, parse) == fresh and parse.calls == 2  # repaired


def test_only_what_json_keeps_is_stored(folder: Path) -> None:
    import datetime

    parse = Counter(lambda _t: {"when": datetime.date(2026, 12, 17), "n": 1})
    for _ in range(2):
        assert yamlcache.cached("robot", "when: 2026-12-17", parse)["when"] == datetime.date(2026, 12, 17)
    assert parse.calls == 2 and (not folder.exists() or not list(folder.iterdir()))
    keys = Counter(lambda _t: {1: "one"})  # a key JSON would turn into "1"
    yamlcache.cached("robot", "1: one", keys)
    assert yamlcache.cached("robot", "1: one", keys) == {1: "one"} and keys.calls == 2


def test_a_bad_file_raises_as_before_and_stores_nothing(folder: Path) -> None:
    for _ in range(2):
        with pytest.raises(CourseError, match="duplicate key"):
            parse_yaml("mat: 1\nmat: 2\n", "bad.yaml")
    assert not folder.exists() or not list(folder.iterdir())


def test_a_warm_run_imports_no_yaml_parser(tmp_path: Path) -> None:
    code = ("import sys; from etrobo_dsl.robot import load_robot; from etrobo_dsl.sim.course import load_course;"
            "load_robot('nxtrike'); load_course('R'); print('yaml' in sys.modules)")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    env.pop("ETROBO_DSL_NO_CACHE", None)
    runs = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                           timeout=60, check=True).stdout.strip() for _ in range(2)]
    assert runs == ["True", "False"]
