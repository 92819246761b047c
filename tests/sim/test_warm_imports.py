"""A warm ``etrobo-dsl sim`` run (its caches filled by one run before) imports no numpy,
no YAML parser, no matplotlib and, with ``--json``, no rich: so none can come back
into the set-up silently (benchmarks/README.md, "Where the `sim` set-up goes")."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: runs the CLI in-process, then prints which of the heavy modules it loaded
CHILD = """
import json, sys
from etrobo_dsl.cli.main import main
code = main(sys.argv[1:])
heavy = ("numpy", "yaml", "matplotlib", "rich", "lark", "pandas")
print(json.dumps({"code": code, "loaded": [m for m in heavy if m in sys.modules]}), file=sys.stderr)
"""


def _run(argv: list[str], env: dict[str, str]) -> dict[str, object]:
    done = subprocess.run([sys.executable, "-c", CHILD, *argv], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    report: dict[str, object] = json.loads(done.stderr.strip().splitlines()[-1])
    return report


@pytest.mark.parametrize("strategy", ["strategies/r_course.etr", "strategies/l_course.etr"])
def test_a_warm_sim_run_imports_no_numpy(tmp_path: Path, strategy: str) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("ETROBO_DSL_NO_CACHE", "PYTHONPATH")}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    argv = ["sim", strategy, "--json"]
    cold = _run(argv, env)  # draws the raster (numpy), fills every cache
    assert cold["code"] == 0 and "numpy" in cold["loaded"]  # the check can see numpy
    warm = _run(argv, env)
    assert warm == {"code": 0, "loaded": []}
    # the noise table and the raster came from the cache folder, checked there
    assert list((tmp_path / "etrobo-dsl" / "noise").glob("seed0-*.bin"))
