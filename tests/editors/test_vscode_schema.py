"""The VS Code extension ships a copy of ``etrobo-dsl schema``: it must not go stale."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXT = Path(__file__).resolve().parents[2] / "editors" / "vscode"
SHIPPED = EXT / "schemas" / "strategy.schema.json"
REGENERATE = "etrobo-dsl schema -o editors/vscode/schemas/strategy.schema.json"


def test_shipped_schema_is_what_etrobo_dsl_schema_prints() -> None:
    proc = subprocess.run([sys.executable, "-m", "etrobo_dsl", "schema"], capture_output=True,
                          text=True, timeout=60, check=True)
    assert SHIPPED.read_text(encoding="utf-8") == proc.stdout, f"stale schema: run `{REGENERATE}`"


def test_the_extension_contributes_that_file_for_yaml_strategies() -> None:
    manifest = json.loads((EXT / "package.json").read_text(encoding="utf-8"))
    (contribution,) = manifest["contributes"]["yamlValidation"]
    assert (EXT / contribution["url"]).resolve() == SHIPPED
    assert contribution["fileMatch"] == ["*.strategy.yaml", "*.strategy.yml"]
