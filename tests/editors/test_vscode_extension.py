"""The VS Code extension (editors/vscode) builds and passes its own tests.

``npm ci`` then ``npm test`` (TypeScript compile, the grammar's snippet tests with
vscode-tmgrammar-test, the client's unit tests) and the .vsix packaging, in a copy of
the folder so that the working tree is left as it was. Needs node >= 20 and npm, and
the npm registry for ``npm ci`` (or npm's cache); skipped with the reason otherwise.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

EXT = Path(__file__).resolve().parents[2] / "editors" / "vscode"
INSTALL_S, TEST_S = 600, 300  # bounds: npm ci on a cold cache, then each npm command


def _node_major() -> int | None:
    node = shutil.which("node")
    if node is None or shutil.which("npm") is None:
        return None
    out = subprocess.run([node, "--version"], capture_output=True, text=True, timeout=30).stdout
    m = re.match(r"v(\d+)\.", out.strip())
    return int(m.group(1)) if m else None


def _run(cmd: list[str], cwd: Path, timeout: int) -> subprocess.CompletedProcess[str]:
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                              stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"{' '.join(cmd)} took more than {timeout} s:\n{exc.stdout or ''}{exc.stderr or ''}")


def _ok(proc: subprocess.CompletedProcess[str]) -> str:
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"{' '.join(proc.args)} exited {proc.returncode}:\n{out[-4000:]}"
    return out


@pytest.fixture(scope="module")
def ext(tmp_path_factory: pytest.TempPathFactory) -> Path:
    major = _node_major()
    if major is None:
        pytest.skip("node and npm are not installed (apt-get install nodejs npm)")
    if major < 20:
        pytest.skip(f"node {major} is too old for the extension's tools (needs node >= 20)")
    # the same layout as the repository: the schema tests read ../../strategies
    root = tmp_path_factory.mktemp("repo")
    (root / "strategies").symlink_to(EXT.parents[1] / "strategies", target_is_directory=True)
    work = root / "editors" / "vscode"
    shutil.copytree(EXT, work, ignore=shutil.ignore_patterns("node_modules", "out", "*.vsix"))
    _ok(_run(["npm", "ci", "--no-audit", "--no-fund", "--prefer-offline"], work, INSTALL_S))
    return work


def test_npm_test_passes(ext: Path) -> None:
    out = _ok(_run(["npm", "test"], ext, TEST_S))
    for snippet in sorted((EXT / "test").glob("*.etr")):
        assert f"test/{snippet.name} run successfuly" in out, out[-2000:]
    assert re.search(r"^# fail 0$", out, re.M) and re.search(r"^# pass [1-9]", out, re.M), out[-2000:]


def test_a_wrong_scope_fails_the_grammar_tests(ext: Path) -> None:
    """The grammar tests can fail: a snippet asserting the wrong scope is reported."""
    snippet = ext / "test" / "machine.etr"
    good = snippet.read_text(encoding="utf-8")
    assert "entity.name.label.state.etr" in good
    try:
        snippet.write_text(good.replace("entity.name.label.state.etr", "variable.other.etr"),
                           encoding="utf-8")
        proc = _run(["npx", "--no-install", "vscode-tmgrammar-test", "test/machine.etr"], ext, TEST_S)
        assert proc.returncode != 0
        assert "missing required scopes: variable.other.etr" in proc.stdout + proc.stderr
    finally:
        snippet.write_text(good, encoding="utf-8")


def test_package_builds_a_vsix_with_grammar_schema_and_client(ext: Path) -> None:
    _ok(_run(["npm", "run", "package", "--", "etrobo-dsl-test.vsix"], ext, TEST_S))
    with zipfile.ZipFile(ext / "etrobo-dsl-test.vsix") as vsix:
        names = set(vsix.namelist())
        for name in ("extension/package.json", "extension/out/extension.js", "extension/out/server.js",
                     "extension/syntaxes/etr.tmLanguage.json", "extension/language-configuration.json",
                     "extension/schemas/strategy.schema.json",
                     "extension/node_modules/vscode-languageclient/package.json"):
            assert name in names, name
        assert not any(n.startswith(("extension/src/", "extension/test/", "extension/out/test/"))
                       for n in names)
        schema = vsix.read("extension/schemas/strategy.schema.json").decode("utf-8")
    assert schema == (EXT / "schemas" / "strategy.schema.json").read_text(encoding="utf-8")
