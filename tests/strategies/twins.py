"""The YAML twins of the seed strategies: generated from the ``.etr`` files.

``python -m tests.strategies.twins`` rewrites ``strategies/*.yaml`` after an edit of
the ``.etr`` files; ``test_strategies.py`` checks the committed twins are up to date.
The twin is exactly what ``etrobo-dsl convert --to yaml`` writes (comments carried
over), under a header saying where it comes from.
"""

from __future__ import annotations

from pathlib import Path

from etrobo_dsl.lang import convert_source, load_file

STRATEGIES = Path(__file__).resolve().parents[2] / "strategies"
COURSES = ("r_course", "l_course")

HEADER = ("# Generated from {name}.etr by `etrobo-dsl convert --to yaml`: the same strategy\n"
          "# (equal IR, the same comments). Edit {name}.etr and run\n"
          "# `python -m tests.strategies.twins`.\n")


def yaml_twin(name: str) -> str:
    """The YAML text for ``strategies/<name>.yaml``."""
    path = STRATEGIES / f"{name}.etr"
    result = load_file(path)
    if result.strategy is None:
        raise SystemExit(f"{name}.etr does not load: {result.diagnostics}")
    text = convert_source(result.strategy, result.source, "etr", "yaml", str(path))
    return HEADER.format(name=name) + text


def main() -> None:
    for name in COURSES:
        (STRATEGIES / f"{name}.yaml").write_text(yaml_twin(name), encoding="utf-8")
        print(f"wrote strategies/{name}.yaml")


if __name__ == "__main__":
    main()
