"""Parsed course and robot files, kept between runs, so a run imports no YAML parser.

Importing PyYAML is a fifth of a ``sim`` run's set-up besides numpy and pymunk
(``benchmarks/setup_instructions.py``), yet the shipped course and robot files are
the same few KB every time. :func:`cached` keeps what a file's text parsed to as JSON
in ``$XDG_CACHE_HOME/etrobo-dsl/yaml/`` (``ETROBO_DSL_NO_CACHE=1`` turns it off),
keyed by the text's SHA-256, the kind of file (each has its own loader), the package's
files (:func:`etrobo_dsl.cachefile.package_digest`: the loaders' code) and the
installed PyYAML's files. Only a value JSON keeps exactly is stored: mappings with
string keys, lists, strings, numbers, booleans and nulls (PyYAML's dates, sets or
non-string keys are parsed every time). A text that does not parse raises as before
and stores nothing. Entries are checked JSON files (:mod:`etrobo_dsl.cachefile`):
a damaged or foreign one is parsed again and rewritten, never trusted.
"""

from __future__ import annotations

import hashlib
import json
import os
from importlib.util import find_spec
from typing import Any, Callable

from etrobo_dsl import cachefile
from etrobo_dsl.fileio import cache_dir

#: bump when what is stored changes
FORMAT = 1
#: an entry larger than this is neither written nor read (a course file is a few KB)
MAX_ENTRY_BYTES = 4 << 20

_stamp: str | None = None


def _yaml_stamp() -> str:
    """The installed PyYAML, without importing it: its package folder and
    ``__init__.py`` (size and modification time change when it is reinstalled)."""
    global _stamp
    if _stamp is None:
        spec = find_spec("yaml")
        origin = spec.origin if spec is not None else None
        parts = []
        for path in (origin, os.path.dirname(origin) if origin else None):
            try:
                st = os.stat(path) if path else None
            except OSError:
                st = None
            parts.append(f"{path}:{st.st_size}:{st.st_mtime_ns}" if st else f"{path}:-")
        _stamp = "|".join(parts)
    return _stamp


def _plain(value: Any, depth: int = 0) -> bool:
    """Whether JSON gives ``value`` back exactly (types included)."""
    if depth > 64:
        return False
    if value is None or isinstance(value, (str, bool, int, float)):
        return True
    if type(value) is list:
        return all(_plain(v, depth + 1) for v in value)
    if type(value) is dict:
        return all(type(k) is str and _plain(v, depth + 1) for k, v in value.items())
    return False


def cached(kind: str, text: str, parse: Callable[[str], Any]) -> Any:
    """``parse(text)``, or what it returned for this text before (see the module
    docstring); ``parse`` raises as it would without the cache."""
    folder = cache_dir("yaml")
    if folder is None:
        return parse(text)
    material = json.dumps([FORMAT, kind, cachefile.package_digest(), _yaml_stamp(),
                           hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()])
    key = hashlib.sha256(material.encode("utf-8")).hexdigest()[:32]
    path = folder / f"{kind}-{key}.json"
    body = cachefile.load(path, FORMAT, key, MAX_ENTRY_BYTES)
    if isinstance(body, dict) and list(body) == ["data"] and _plain(body["data"]):
        return body["data"]
    data = parse(text)
    if _plain(data):
        cachefile.save(path, FORMAT, key, {"data": data})
    return data
