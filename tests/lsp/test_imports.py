"""The language server stays light: serving a strategy imports neither the simulator
nor numpy (an editor starts it for every window)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_server_never_imports_the_simulator() -> None:
    code = (
        "import sys\n"
        "from etrobo_dsl.lsp import server, analysis\n"
        "server.build()\n"
        f"a = analysis.analyse('r.etr', open({str(ROOT / 'strategies' / 'r_course.etr')!r}).read())\n"
        "analysis.hover(a, 105, 8); analysis.complete(a, 134, 15); analysis.outline(a)\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'pymunk', 'matplotlib')"
        " or m.startswith(('etrobo_dsl.sim', 'etrobo_dsl.runtime', 'etrobo_dsl.mechanisms')))\n"
        "print(bad)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         check=True)
    assert out.stdout.strip() == "[]", out.stdout
