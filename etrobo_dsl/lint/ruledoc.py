"""Rule documentation as text (``etrobo-dsl rule``) and as ``docs/rules.md``.

``docs/rules.md`` is generated: ``etrobo-dsl rule --markdown > docs/rules.md``; a test
fails when it is out of date.
"""

from __future__ import annotations

import re

from etrobo_dsl.lint.engine import all_rules
from etrobo_dsl.lint.registry import Rule

FAMILIES = {
    "0": "Syntax and schema (reported by the loader)",
    "1": "References",
    "2": "Flow and liveness",
    "3": "Parameters and units",
    "4": "Time budgets",
    "5": "Course and plan",
    "6": "Traceability",
    "9": "Meta",
}

_HEADING = re.compile(r"^((?:Failing|Passing) )?[Ee]xample(?: \(([^)]*)\))?(.*):\s*$")


def rule_text(rule: Rule) -> str:
    """What ``etrobo-dsl rule CODE`` prints."""
    title = f"{rule.code} {rule.name} ({rule.severity.value} by default)"
    return f"{title}\n{'=' * len(title)}\n\n{rule.doc.strip()}\n"


def rule_list() -> str:
    width = max(len(r.name) for r in all_rules())
    return "".join(f"{r.code}  {r.name:<{width}}  {r.severity.value:<7}  {r.summary}\n"
                   for r in all_rules())


def _markdown_body(doc: str) -> str:
    """Docstring after its summary -> markdown: example headings bold, indented blocks
    fenced (yaml for YAML examples, toml for pyproject ones, text otherwise)."""
    parts = doc.strip().split("\n\n", 1)
    lines = parts[1].splitlines() if len(parts) > 1 else []
    out: list[str] = []
    lang = "text"
    i = 0
    while i < len(lines):
        line = lines[i]
        m = _HEADING.match(line)
        if m and not line.startswith(" "):
            out.append(f"**{line.strip().rstrip(':')}:**")
            lang = "yaml" if m.group(2) and "yaml" in m.group(2) else \
                "toml" if "pyproject" in line else "text"
            i += 1
            continue
        if line.startswith("    ") and (not out or not out[-1].strip()):
            block: list[str] = []
            while i < len(lines) and (lines[i].startswith("    ") or not lines[i].strip()):
                block.append(lines[i][4:])
                i += 1
            while block and not block[-1].strip():
                block.pop()
            out += [f"```{lang}", *block, "```", ""]
            lang = "text"
            continue
        out.append(line)
        i += 1
    return "\n".join(out).strip()


def rule_markdown(rule: Rule) -> str:
    """One rule's documentation as markdown (its summary, then the body)."""
    body = _markdown_body(rule.doc)
    return f"{rule.summary}\n\n{body}".strip() + "\n"


def markdown() -> str:
    """The whole of ``docs/rules.md``."""
    rules = all_rules()
    parts = ["# Lint rules", "",
             "Generated from the rule modules' docstrings "
             "(`etrobo-dsl rule --markdown > docs/rules.md`); do not edit by hand.", "",
             "```text",
             "etrobo-dsl lint strategies/                 # every .etr and strategy .yaml below",
             "etrobo-dsl lint r_course.etr --set back_up=20mm --format json",
             "etrobo-dsl lint strategies/ --requirements strategies/requirements.yaml",
             "etrobo-dsl lint strategies/ --diff          # what --fix would change",
             "etrobo-dsl lint strategies/ --fix           # apply the did-you-mean fixes",
             "etrobo-dsl rule E205                        # one rule's documentation",
             "```", "",
             "One mistake gives one finding, at the token that is wrong: the flow rules "
             "reason about the machine as it was meant (a transition to a misspelt state, "
             "or a dead-end state, is not reported again as unreachable states or a "
             "missing path to a final state), and a misspelt name is not also reported as "
             "an unused definition or a missing argument. A finding that names the word "
             "meant (\"did you mean 'finish'?\") carries a fix; `--fix` applies those "
             "fixes in place, round after round, changing only the misspelt words (comments, "
             "layout and line ends stay), and leaves a file that does not parse untouched; "
             "a missing unit stays a suggestion.", "",
             "Exit status: 0 when no finding is at error level, 1 when one is, 2 for usage "
             "errors and unreadable files. Formats: `text` (with the source line, a caret and "
             "a hint), `json`, `github` (workflow commands) and `sarif` (2.1.0).", "",
             "A code's letter is its default severity (E error, W warning); its first digit "
             "its family. Select or ignore by prefix (`--select E2`), full code or rule name; "
             "change a severity in `[tool.etrobo-dsl]` of pyproject.toml "
             "(`severity = { W211 = \"error\" }`, see E902). "
             "Suppress on one line with `# etrobo: ignore[CODE]`, in a file with "
             "`# etrobo: ignore-file[CODE]`; a suppression that suppresses nothing is W901.",
             "",
             "| code | name | severity | summary |", "|---|---|---|---|"]
    parts += [f"| [{r.code}](#{r.code.lower()}-{r.name}) | {r.name} | {r.severity.value} | "
              f"{r.summary.replace('|', '/')} |" for r in rules]
    family = None
    for r in rules:
        if r.family != family:
            family = r.family
            parts += ["", f"## {FAMILIES.get(family, 'Other')}"]
        parts += ["", f"### {r.code} {r.name}", "",
                  f"*{r.severity.value} by default.* {r.summary}", ""]
        body = _markdown_body(r.doc)
        if body:
            parts.append(body)
    return "\n".join(parts).rstrip() + "\n"
