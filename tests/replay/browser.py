"""Headless Chromium for the replay tests: Debian's ``chromium`` driven by Playwright.

Playwright never downloads a browser here: it launches the system's Chromium
(``$ETROBO_DSL_CHROMIUM``, else ``chromium`` or ``chromium-browser`` on the PATH).
The tests skip, saying so, only when no Chromium is installed, unless
``ETROBO_DSL_REQUIRE_BROWSER=1`` (``.ci/run`` sets it) makes that a failure.
Screenshots go to ``$ETROBO_DSL_ARTIFACTS`` (default ``test-artifacts/`` in the
repository, which git ignores).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]


def find_chromium() -> str | None:
    env = os.environ.get("ETROBO_DSL_CHROMIUM")
    if env:
        return env if Path(env).is_file() else None
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return None


def chromium_or_skip() -> str:
    path = find_chromium()
    if path is None:
        why = ("no Chromium found (set ETROBO_DSL_CHROMIUM, or install Debian's: "
               "apt-get install chromium); the browser tests of the replay page need it")
        if os.environ.get("ETROBO_DSL_REQUIRE_BROWSER") == "1":
            pytest.fail(why + " — ETROBO_DSL_REQUIRE_BROWSER=1 says it must be there")
        pytest.skip(why)
    return path


def artifacts() -> Path:
    folder = Path(os.environ.get("ETROBO_DSL_ARTIFACTS") or ROOT / "test-artifacts") / "replay"
    folder.mkdir(parents=True, exist_ok=True)
    return folder


class Page:
    """A loaded replay page and everything it said or asked for."""

    def __init__(self, page: Any) -> None:
        self.page = page
        self.console: list[tuple[str, str]] = []
        self.requests: list[str] = []
        page.on("console", lambda m: self.console.append((m.type, m.text)))
        page.on("pageerror", lambda e: self.console.append(("pageerror", str(e))))
        page.on("requestfailed", lambda r: self.requests.append("failed " + r.url))

    def state(self) -> dict[str, Any]:
        return dict(self.page.evaluate("({...window.replay.state})"))

    def robot(self) -> dict[str, float]:
        attrs = self.page.evaluate("({...document.getElementById('robot').dataset})")
        return {k: float(v) for k, v in attrs.items()}

    def move_slider(self, t: float) -> None:
        """What a user's drag does: the slider's value changes and it fires ``input``."""
        self.page.evaluate("""(t) => { const s = document.getElementById('slider');
            s.value = t; s.dispatchEvent(new Event('input', {bubbles: true})); }""", t)
