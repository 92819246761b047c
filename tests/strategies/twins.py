"""The YAML twins of the seed strategies: generated from the ``.etr`` files.

``python -m tests.strategies.twins`` rewrites ``strategies/*.yaml`` after an edit of
the ``.etr`` files; ``test_strategies.py`` checks the committed twins are up to date.
The ``.etr`` files carry the comments (the reasons behind the numbers); the converter
does not carry comments, so the twin gets a header pointing there and the one inline
suppression the linter needs.
"""

from __future__ import annotations

from pathlib import Path

from etrobo_dsl.lang import load_file, to_yaml

STRATEGIES = Path(__file__).resolve().parents[2] / "strategies"
COURSES = ("r_course", "l_course")

HEADER = ("# Generated from {name}.etr by `etrobo-dsl convert --to yaml`: the same strategy\n"
          "# (equal IR). The reasons behind the numbers are the comments in {name}.etr.\n")
#: the Figure L budget is counted after the goal gate, so it does not add to the run
#: time the target limits (see r_course.etr)
SUPPRESS = "  # etrobo: ignore[E401] counted after the goal gate, not part of the 45 s run time"


def yaml_twin(name: str) -> str:
    """The YAML text for ``strategies/<name>.yaml``."""
    result = load_file(STRATEGIES / f"{name}.etr")
    if result.strategy is None:
        raise SystemExit(f"{name}.etr does not load: {result.diagnostics}")
    lines = to_yaml(result.strategy).splitlines()
    out: list[str] = []
    in_figure_l_run = False
    for line in lines:
        if line.startswith("  - "):
            in_figure_l_run = line.strip().startswith("- run: figure_l(")
        if in_figure_l_run and line.strip().startswith("budget:"):
            line += SUPPRESS
        out.append(line)
    return HEADER.format(name=name) + "\n".join(out) + "\n"


def main() -> None:
    for name in COURSES:
        (STRATEGIES / f"{name}.yaml").write_text(yaml_twin(name), encoding="utf-8")
        print(f"wrote strategies/{name}.yaml")


if __name__ == "__main__":
    main()
