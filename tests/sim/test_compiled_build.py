"""The optional compiled build (``etrobo_dsl/compiled.py``) gives the pure build's records.

Two copies of the package in a temporary directory: one compiled with mypyc by
``tools/build_compiled.py --root``, one left as it is. Each computes the pinned seed
records (``tools/pin_seed_records.py``: R and L, nominal and fully randomized) and a
differential-drive run in its own process; the two must be equal, field for field.
Skipped, with the reason, only where mypy or a C compiler is missing (CI has both).
The build takes about 40 s of CPU.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TOOLS = ROOT / "tools"
EXAMPLE = ROOT / "examples" / "04_custom_primitive"  # the tutorial's user primitive

sys.path.insert(0, str(TOOLS))
from build_compiled import compiler  # noqa: E402

sys.path.remove(str(TOOLS))

#: run in each copy: which build it is, and its records
CHECK = """
import json, sys
sys.path.insert(1, {tools!r})
from etrobo_dsl.compiled import compiled_modules
from etrobo_dsl.simulate import simulate
import pin_seed_records as pin
spike = simulate({spike!r}, seed=3, randomize="all", events=True)
print(json.dumps({{"compiled": compiled_modules(), "records": pin.records(),
                  "spike": pin.portable({{k: v for k, v in spike.items() if k not in pin.WALL_KEYS}})}}))
"""


def _missing() -> str | None:
    if importlib.util.find_spec("mypyc") is None:  # not imported here: mypy is slow to import
        return "mypy (mypyc) is not installed: pip install -e '.[test]'"
    if compiler() is None:
        return "no C compiler on this machine: the compiled build needs one (the pure build does not)"
    return None


def _copy(dest: Path) -> Path:
    shutil.copytree(ROOT / "etrobo_dsl", dest / "etrobo_dsl",
                    ignore=shutil.ignore_patterns("__pycache__", "*.so", "*.pyd"))
    shutil.copy(ROOT / "pyproject.toml", dest)  # mypyc type-checks with the project's mypy settings
    (dest / "check.py").write_text(CHECK.format(tools=str(TOOLS),
                                                spike=str(ROOT / "strategies" / "spike_r_course.etr")))
    shutil.copy(Path(__file__).with_name("user_primitive_run.py"), dest)
    return dest


def _records(copy: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    out = subprocess.run([sys.executable, str(copy / "check.py")], cwd=copy, env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    found = json.loads(out.stdout.strip().splitlines()[-1])
    user = subprocess.run([sys.executable, str(copy / "user_primitive_run.py"), str(EXAMPLE)], cwd=copy,
                          env=env, capture_output=True, text=True, timeout=600)
    assert user.returncode == 0, user.stderr[-3000:]
    found["user"] = json.loads(user.stdout.strip().splitlines()[-1])
    return found


@pytest.mark.skipif(_missing() is not None, reason=_missing() or "")
def test_compiled_build_gives_the_pure_records(tmp_path: Path) -> None:
    from etrobo_dsl.compiled import MODULES, module_name

    compiled, pure = _copy(tmp_path / "compiled"), _copy(tmp_path / "pure")
    built = subprocess.run([sys.executable, str(TOOLS / "build_compiled.py"), "--root", str(compiled)],
                           capture_output=True, text=True, timeout=900)
    assert built.returncode == 0, built.stdout[-3000:] + built.stderr[-3000:]
    a, b = _records(compiled), _records(pure)
    assert a["compiled"] == [module_name(m) for m in MODULES]  # every hot module ran compiled
    assert b["compiled"] == []
    assert len(a["records"]) == 6 and a["spike"]["ticks"] > 1000  # whole runs, not stubs
    for key in sorted(b["records"]):
        assert a["records"][key] == b["records"][key], key
    assert a["spike"] == b["spike"]
    # a user's Action and Detector, interpreted classes deriving from mechanisms.base,
    # run on the compiled Tick as on the pure one (tests/sim/user_primitive_run.py)
    ua, ub = a["user"], b["user"]
    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    assert ua.pop("tick_file").endswith(suffixes) and ub.pop("tick_file").endswith(".py")
    assert ua.pop("base_file").endswith(".py") and ub.pop("base_file").endswith(".py")  # base stays interpreted
    assert ua["end_reason"] == "plan_complete" and ua["counts"]["creep_done"] is True
    assert ua["counts"]["updates"] > 1000 and ua["items"][0][0] == "ease_off"
    assert ua == ub


def test_the_build_tool_refuses_a_directory_without_the_package(tmp_path: Path) -> None:
    out = subprocess.run([sys.executable, str(TOOLS / "build_compiled.py"), "--root", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2
    assert "holds no etrobo_dsl/compiled.py" in out.stderr
