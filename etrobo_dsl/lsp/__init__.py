"""The language server: editor features for both syntaxes over the Language Server
Protocol (``etrobo-dsl lsp``, the ``[lsp]`` extra).

:mod:`~etrobo_dsl.lsp.index` finds every name's definition and uses,
:mod:`~etrobo_dsl.lsp.analysis` computes what an editor shows for one version of a
document (diagnostics from the linter, hover, completion, the outline) without any
protocol types, and :mod:`~etrobo_dsl.lsp.server` wires both to pygls. Like ``lint``,
none of it imports the simulator.
"""
