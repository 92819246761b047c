"""User text made safe to print on a terminal.

A strategy file, a name in it or a path is the user's text, and a terminal obeys
control characters: ESC starts a sequence that can clear the screen, move the cursor
over a previous line or retitle the window (OSC), BEL rings, CR returns to the start of
the line, so a finding could print a fake "All clean". Bidirectional controls (U+202A..
U+202E, U+2066..U+2069) reorder what is shown, so code reads differently from what runs
("Trojan source", CVE-2021-42574). :func:`escape_controls` shows every such character as
a visible escape (``\\x1b``, ``\\u202e``) instead; lint reports the bidirectional ones
in the source as W903 (lint/rules/bidi_control.py).

No dependencies: the linter, the language server and every command use it.
"""

from __future__ import annotations

import re

__all__ = ["BIDI_CONTROLS", "escape_controls", "escape_span"]

#: the bidirectional embedding, override and isolate controls (the marks U+200E/U+200F
#: only steer neutral characters and belong in Hebrew or Arabic text: they are kept)
BIDI_CONTROLS = "\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"

# C0 controls, DEL, C1 controls (U+0085 NEL, U+009B CSI...), the line and paragraph
# separators, and the bidirectional controls
_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029" + BIDI_CONTROLS + "]")


def _show(m: re.Match[str]) -> str:
    code = ord(m.group())
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def escape_controls(text: str, keep: str = "") -> str:
    """``text`` with each control character (but those in ``keep``, e.g. ``"\\t"``)
    shown as a visible escape; printable text, Japanese included, is unchanged."""
    if not _UNSAFE.search(text):
        return text
    if keep:
        return _UNSAFE.sub(lambda m: m.group() if m.group() in keep else _show(m), text)
    return _UNSAFE.sub(_show, text)


def escape_span(text: str, col: int, stop: int, keep: str = "\t") -> tuple[str, int, int]:
    """:func:`escape_controls` of a source line, with the 1-based columns ``col`` ..
    ``stop`` (exclusive) moved to where the same characters are in the escaped line,
    so a caret drawn under it still points at the finding."""
    if not _UNSAFE.search(text):
        return text, col, stop
    before = len(escape_controls(text[:max(col - 1, 0)], keep))
    upto = len(escape_controls(text[:max(stop - 1, 0)], keep))
    return escape_controls(text, keep), before + 1, max(upto + 1, before + 2)
