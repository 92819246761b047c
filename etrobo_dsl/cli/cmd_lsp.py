"""``etrobo-dsl lsp``: serve the Language Server Protocol over stdio for editors.

Needs the ``[lsp]`` extra (pygls, lsprotocol): ``pip install 'etrobo-dsl[lsp]'``.
Editors start it themselves (the VS Code extension in ``editors/vscode`` does); it
reads requests on stdin and answers on stdout until the editor closes the stream.
"""

from __future__ import annotations

import argparse

from etrobo_dsl.errors import UsageError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--stdio", action="store_true",
                        help="talk over stdin/stdout (the default and only transport)")


def run(args: argparse.Namespace) -> int:
    try:
        from etrobo_dsl.lsp.server import serve
    except ImportError as exc:
        raise UsageError(f"the language server needs pygls and lsprotocol ({exc.name} is missing)",
                         hint="pip install 'etrobo-dsl[lsp]'") from None
    return serve()
