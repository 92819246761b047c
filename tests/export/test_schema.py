"""The JSON Schema of the YAML syntax: valid draft 2020-12, and every shipped YAML
strategy and every YAML example in the rule docs validates against it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from etrobo_dsl.catalog import default_catalog
from etrobo_dsl.cli.main import main
from etrobo_dsl.export.schema import json_schema

jsonschema = pytest.importorskip("jsonschema")
ROOT = Path(__file__).resolve().parents[2]
VALIDATOR = jsonschema.Draft202012Validator


def _shipped() -> list[Path]:
    """YAML strategies under strategies/ and examples/, found the way `lint` finds them."""
    from etrobo_dsl.lint import discover

    dirs = [str(ROOT / d) for d in ("strategies", "examples") if (ROOT / d).is_dir()]
    return [Path(p) for p in discover(dirs) if p.endswith((".yaml", ".yml"))]


def test_schema_is_valid_draft_2020_12() -> None:
    schema = json_schema()
    VALIDATOR.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"


def test_descriptions_and_names_come_from_the_catalog() -> None:
    schema = json_schema()
    action = schema["$defs"]["action"]
    for prim in default_catalog():
        if prim.kind.value == "action":
            assert prim.doc in action["description"]
    assert "advanced_pid(kp=..., max=..., high=..., low=...)" in \
        schema["$defs"]["controller"]["examples"]


def test_cli_prints_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    assert json.loads(capsys.readouterr().out) == json_schema()


SHIPPED = _shipped()


@pytest.mark.parametrize("path", SHIPPED or [None], ids=lambda p: p.name if p else "none")
def test_shipped_yaml_strategies_validate(path: Path | None) -> None:
    if path is None:
        pytest.skip("no YAML strategies shipped yet")
    VALIDATOR(json_schema()).validate(yaml.safe_load(path.read_text(encoding="utf-8")))


def _doc_examples() -> list[tuple[str, str]]:
    from etrobo_dsl.lint.engine import all_rules

    return [(f"{r.code}-{kind}", text) for r in all_rules()
            for (kind, syntax), text in r.examples().items() if syntax == "yaml"]


@pytest.mark.parametrize("name,text", _doc_examples(), ids=lambda v: v if len(v) < 12 else "")
def test_rule_doc_yaml_examples_validate(name: str, text: str) -> None:
    VALIDATOR(json_schema()).validate(yaml.safe_load(text))


@pytest.mark.parametrize("doc,where", [
    ({"strategy": "x", "plann": []}, "plann"),
    ({"strategy": "x", "profiles": {"p": "pidd(kp=1)"}}, "pidd"),
    ({"strategy": "x", "machines": {"m": {"states": {"a": {"do": "stop()", "on": "done"}}}}},
     "on"),
    ({"strategy": "x", "plan": [{"section": "s", "do": "stop()", "budget": [1]}]}, "budget"),
])
def test_schema_rejects_bad_documents(doc: dict, where: str) -> None:  # type: ignore[type-arg]
    errors = list(VALIDATOR(json_schema()).iter_errors(doc))
    assert errors and any(where in str(e) for e in errors)
