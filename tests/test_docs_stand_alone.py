"""The repository stands alone: no file cites the background notes a user of the
repository does not have (FACTS.md, STYLE.md, DIGEST.md); the facts live in
docs/facts.md, and every page or file that points a reader somewhere points at a file
that exists."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUFFIXES = {".py", ".md", ".toml", ".yaml", ".yml", ".etr", ".lark", ".cfg", ".txt"}
SKIP = {".venv", ".git", "node_modules", "build", "dist"}


def _files() -> list[Path]:
    return [p for p in ROOT.rglob("*") if p.is_file() and p.suffix in SUFFIXES
            and not SKIP & set(p.relative_to(ROOT).parts) and ".egg-info" not in str(p)]


def test_no_file_cites_notes_the_repository_does_not_have() -> None:
    pattern = re.compile(r"\b(FACTS|STYLE|DIGEST)\.md\b|shared/seed")
    me = Path(__file__).resolve()
    found = [f"{p.relative_to(ROOT)}:{n}" for p in _files() if p.resolve() != me
             for n, line in enumerate(p.read_text(encoding="utf-8", errors="replace").splitlines(), 1)
             if pattern.search(line)]
    assert not found, found


def test_the_facts_page_exists_and_marks_its_assumptions() -> None:
    facts = (ROOT / "docs" / "facts.md").read_text(encoding="utf-8")
    assert facts.count("**assumption**") >= 5 and "## The seed's experiments" in facts


def test_links_between_the_docs_resolve() -> None:
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)#\s]+\.md)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            assert (page.parent / target).is_file(), f"{page.name} links to {target}"
