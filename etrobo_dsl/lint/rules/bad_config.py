"""The `[tool.etrobo-dsl]` configuration names an unknown code, rule or severity.

`select`, `ignore` and the keys of `severity` are code prefixes (`E2` selects every
E2xx rule), full codes (`W210`) or rule names (`unreachable-state`); `severity`
values are `error`, `warning` or `info`; `requirements` is a path relative to the
pyproject.toml. A typo there would silently change what is checked.

Example (pyproject.toml):

    [tool.etrobo-dsl]
    select = ["E", "W"]
    ignore = ["W11"]                          # every W11x rule
    severity = { unreachable-state = "error" }
    requirements = "strategies/requirements.yaml"

`ignore = ["X999"]` or `severity = { W210 = "fatal" }` is reported.
"""

from __future__ import annotations

from etrobo_dsl.diagnostics import Severity

CODE = "E902"
NAME = "bad-config"
SEVERITY = Severity.ERROR
# reported by the engine (lint/engine.py) when it applies the configuration
