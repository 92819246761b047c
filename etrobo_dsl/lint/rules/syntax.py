"""Documentation of the E0xx codes the language loader emits (syntax and schema).

The loader (``etrobo_dsl.lang``) owns these findings and their table
(``SYNTAX_CODES``); this module only turns each entry into a rule document so that
``etrobo-dsl rule E003`` and ``docs/rules.md`` cover them too. Examples are added
for the codes whose cause is not obvious from the one-line description.
"""

from __future__ import annotations

EXTRA: dict[str, str] = {
    "E003": """A YAML mapping with the same key twice keeps only the last value in most
YAML readers; the loader rejects it instead of guessing.

Example (yaml):

    params:
      back_up: 15 mm
      back_up: 20 mm      # E003: duplicate key 'back_up'
""",
    "E004": """YAML 1.1 reads `on`, `off`, `yes` and `no` as booleans, so `on:` as a
key would silently become `true:`. Transitions therefore use `when:`.

Example (yaml):

    transitions:
      - on: done          # E004; write `when: done`
        goto: finish
""",
    "E005": """Keys are checked against the language; a misspelt key is reported with a
"did you mean" instead of being ignored.

Example (yaml):

    plan:
      - section: go
        do: line_trace(edge=left)
        untill: course_distance >= 1000 mm   # E005: did you mean 'until'?
""",
    "E007": """Tags such as `!!python/object` would construct arbitrary objects; the
loader reads plain data only.
""",
    "E008": """Files over the size limit, nesting deeper than the limit, or YAML alias
expansion past the node limit (an "alias bomb") end in this error quickly, in
bounded memory.
""",
}


def doc_for(code: str, name: str, description: str) -> str:
    """The rule document for one loader code."""
    text = description[:1].upper() + description[1:]
    if not text.endswith("."):
        text += "."
    body = f"{text}\n\nReported by the loader while it reads the file. What it cannot read is " \
           "left out of the strategy; the other rules still check the rest, but report " \
           "nothing on the lines around a syntax error, so a fix there shows what remains."
    extra = EXTRA.get(code)
    return f"{body}\n\n{extra.strip()}\n" if extra else body + "\n"
