"""Language-server latency through a real LSP client over stdio.

    python benchmarks/bench_lsp.py [--states 2000] [--changes 10]

Starts ``etrobo-dsl lsp`` as an editor would, opens a generated 2,000-state strategy
(the one ``bench_lint.py`` lints) and the seed strategies, then sends whole-document
changes one at a time and measures the wall time from sending each ``didChange`` to
receiving its ``publishDiagnostics`` (the server's 30 ms debounce included), and the
CPU time the server process spent on it (psutil's reading of the child process: on a
loaded machine the wall time also counts waiting for a core). Prints the median and
the worst of each. The changes:

* ``edit in a machine``: each change edits one more state's ``timeout`` (in turn in
  every machine) — typing inside a statement;
* ``line added on top``: each change adds a comment line at the top, which moves every
  statement below it (the server moves their spans rather than parsing them again);
* ``line removed on top``: the file opens with as many comment lines as there are
  changes and each change removes the first one;
* the seed strategies: each change rewrites a comment line at the end.

Targets (issue 14): 2,000 states within 300 ms, the seed strategies within 50 ms.
Needs the ``[lsp]``, ``[test]`` (pytest-lsp's client) and ``[bench]`` (psutil) extras.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_lint import generate_etr  # noqa: E402


Edits = Callable[[int], str]


async def measure(path: Path, text: str, edits: Edits, changes: int
                  ) -> tuple[list[float], list[float]]:
    """Wall and server CPU seconds of each change ``edits(k)``, k = 0 .. changes-1."""
    import psutil
    from lsprotocol import types
    from pytest_lsp import client_capabilities, make_test_lsp_client

    client = make_test_lsp_client()
    me = psutil.Process()
    before = {p.pid for p in me.children()}
    await client.start_io(sys.executable, "-m", "etrobo_dsl", "lsp")
    await client.initialize_session(types.InitializeParams(
        capabilities=client_capabilities("visual-studio-code")))
    (server,) = [p for p in me.children() if p.pid not in before]  # the one just started
    uri = path.resolve().as_uri()
    try:
        client.text_document_did_open(types.DidOpenTextDocumentParams(
            types.TextDocumentItem(uri=uri, language_id="etr", version=1, text=text)))
        await _published(client, uri)
        times, cpu = [], []
        for k in range(changes):
            new = edits(k)
            client.diagnostics.pop(uri, None)
            c0, t0 = _cpu(server), time.perf_counter()
            client.text_document_did_change(types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=k + 2),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=new)]))
            await _published(client, uri)
            times.append(time.perf_counter() - t0)
            cpu.append(_cpu(server) - c0)
            if client.diagnostics[uri]:
                raise SystemExit(f"{path.name}: the edit made findings; the benchmark's edits "
                                 "must keep the file clean")
        return times, cpu
    finally:
        await client.shutdown_session()


def _cpu(process) -> float:  # type: ignore[no-untyped-def]
    """User + system CPU seconds of a ``psutil.Process`` so far."""
    times = process.cpu_times()
    return float(times.user + times.system)


def in_machines(text: str) -> Edits:
    """Change ``k`` edits one more state's timeout, going round the machines."""
    lines = text.split("\n")
    where = [i for i, line in enumerate(lines) if "timeout 8 s" in line]
    by_machine: dict[int, list[int]] = {}
    machine = 0
    for i, line in enumerate(lines):
        if line.startswith("machine "):
            machine += 1
        if i in where:
            by_machine.setdefault(machine, []).append(i)
    order = [rows[j] for j in range(max(map(len, by_machine.values())))
             for rows in by_machine.values() if j < len(rows)]

    def edit(k: int) -> str:
        n = order[k % len(order)]
        lines[n] = lines[n].replace("timeout 8 s", "timeout 9 s")
        return "\n".join(lines)
    return edit


def _lines_on_top(n: int) -> str:
    return "".join(f"# line {j}\n" for j in range(n))


async def _published(client, uri: str) -> None:  # type: ignore[no-untyped-def]
    from lsprotocol import types

    while uri not in client.diagnostics:
        await asyncio.wait_for(
            client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), 60)


def in_process(text: str, path: str, changes: int, edits: Edits, label: str) -> None:
    """The same edits linted in this process, whole and through the server's
    incremental loader, alternately (CPU time: the ratio is the figure)."""
    import gc

    from etrobo_dsl.lang.incremental import IncrementalLoader
    from etrobo_dsl.lint import lint_text

    loader = IncrementalLoader()
    loader.load(text, path)
    whole, incremental = [], []
    for k in range(changes):
        new = edits(k)
        gc.disable()
        t0 = time.process_time()
        a = lint_text(new, path)
        t1 = time.process_time()
        b = lint_text(new, path, loader=loader.load)
        t2 = time.process_time()
        gc.enable()
        if a.diagnostics != b.diagnostics or a.strategy != b.strategy:
            raise SystemExit("the incremental lint differs from the whole one")
        whole.append(t1 - t0)
        incremental.append(t2 - t1)
    w, i = statistics.median(whole), statistics.median(incremental)
    print(f"  in-process lint CPU per {label}: whole {w * 1000:.0f} ms, incremental "
          f"{i * 1000:.0f} ms ({i / w:.2f} of the whole; same findings)", flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--changes", type=int, default=10)
    args = ap.parse_args()
    print(f"etrobo-dsl lsp, change -> diagnostics, {args.changes} changes each "
          f"({os.cpu_count()} cores, load {os.getloadavg()[0]:.1f})")
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "big.etr"
        text = generate_etr(args.states)
        big.write_text(text)
        in_process(text, str(big), args.changes, in_machines(text), "edit in a machine")
        in_process(text, str(big), args.changes, lambda k: _lines_on_top(k + 1) + text,
                   "line added on top")
        label = f"{args.states} states"
        cases: list[tuple[str, Path, str, Edits, float]] = [
            (f"{label}, edit in a machine", big, text, in_machines(text), 0.300),
            (f"{label}, line added on top", big, text,
             lambda k: _lines_on_top(k + 1) + text, 0.300),
            (f"{label}, line removed on top", big, _lines_on_top(args.changes) + text,
             lambda k: _lines_on_top(args.changes - 1 - k) + text, 0.300)]
        for name in ("r_course.etr", "l_course.etr"):
            seed = (ROOT / "strategies" / name).read_text()
            cases.append((name, ROOT / "strategies" / name, seed,
                          lambda k, seed=seed: seed + f"\n# edit {k}\n", 0.050))
        for label, path, start, edits, target in cases:
            times, cpu = asyncio.run(measure(path, start, edits, args.changes))
            med, worst = statistics.median(times), max(times)
            verdict = "met" if med <= target else "NOT met"
            print(f"  {label:<32} median {med * 1000:6.1f} ms  worst {worst * 1000:6.1f} ms"
                  f"  (server CPU median {statistics.median(cpu) * 1000:5.0f} ms)"
                  f"  target <= {target * 1000:.0f} ms: {verdict}", flush=True)
    print(f"load at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
