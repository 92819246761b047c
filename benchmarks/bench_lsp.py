"""Language-server latency through a real LSP client over stdio.

    python benchmarks/bench_lsp.py [--states 2000] [--changes 10]

Starts ``etrobo-dsl lsp`` as an editor would, opens a generated 2,000-state strategy
(the one ``bench_lint.py`` lints) and the seed strategies, then sends whole-document
changes one at a time and measures the wall time from sending each ``didChange`` to
receiving its ``publishDiagnostics`` (the server's 30 ms debounce included). Prints
the median and the worst of each. Targets (issue 14): 2,000 states within 300 ms,
the seed strategies within 50 ms. Needs the ``[lsp]`` and ``[test]`` extras
(pytest-lsp's client).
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

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_lint import generate_etr  # noqa: E402


async def measure(path: Path, text: str, changes: int) -> list[float]:
    from lsprotocol import types
    from pytest_lsp import client_capabilities, make_test_lsp_client

    client = make_test_lsp_client()
    await client.start_io(sys.executable, "-m", "etrobo_dsl", "lsp")
    await client.initialize_session(types.InitializeParams(
        capabilities=client_capabilities("visual-studio-code")))
    uri = path.resolve().as_uri()
    try:
        client.text_document_did_open(types.DidOpenTextDocumentParams(
            types.TextDocumentItem(uri=uri, language_id="etr", version=1, text=text)))
        await _published(client, uri)
        times = []
        for k in range(changes):
            # a real edit each time: a comment line whose text changes
            new = text + f"\n# edit {k}\n"
            client.diagnostics.pop(uri, None)
            t0 = time.perf_counter()
            client.text_document_did_change(types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=k + 2),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=new)]))
            await _published(client, uri)
            times.append(time.perf_counter() - t0)
        return times
    finally:
        await client.shutdown_session()


async def _published(client, uri: str) -> None:  # type: ignore[no-untyped-def]
    from lsprotocol import types

    while uri not in client.diagnostics:
        await asyncio.wait_for(
            client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS), 60)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--states", type=int, default=2000)
    ap.add_argument("--changes", type=int, default=10)
    args = ap.parse_args()
    print(f"etrobo-dsl lsp, change -> diagnostics, {args.changes} changes each "
          f"({os.cpu_count()} cores)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        big = Path(tmp) / "big.etr"
        big.write_text(generate_etr(args.states))
        cases = [(f"{args.states} states", big, 0.300)]
        for name in ("r_course.etr", "l_course.etr"):
            cases.append((name, ROOT / "strategies" / name, 0.050))
        for label, path, target in cases:
            times = asyncio.run(measure(path, path.read_text(), args.changes))
            med, worst = statistics.median(times), max(times)
            verdict = "met" if med <= target else "NOT met"
            rows.append(f"  {label:<14} median {med * 1000:7.1f} ms  worst {worst * 1000:7.1f} ms"
                        f"   target <= {target * 1000:.0f} ms: {verdict}")
            print(rows[-1], flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
