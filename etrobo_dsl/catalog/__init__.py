"""The primitive catalog: built-in primitives plus those users register.

Users register primitives through the ``etrobo_dsl.primitives`` entry-point group: the
entry point names a callable returning an iterable of
``(Primitive, implementation_factory_or_None)`` pairs (see ``examples/``). The
catalog itself stores only the :class:`Primitive` records; implementations are kept
in :data:`USER_IMPLEMENTATIONS` for the runtime to pick up.

Finding the entry points (``importlib.metadata``, which imports ``email``, ``csv`` and
``socket`` and reads every installed distribution) is a large part of a warm ``sim``
run's set-up, and its answer only changes when distributions are installed or removed.
So the group's entry points (name and ``module:attribute`` only) are kept in the cache
folder (:mod:`etrobo_dsl.cachefile`, ``plugins/``) under a key of the interpreter,
``sys.path``, and every ``*.dist-info``/``*.egg-info`` found on it with its
``entry_points.txt``'s size and modification time; any change there asks
``importlib.metadata`` again.
"""

from __future__ import annotations

import hashlib
import importlib
import os
import sys
from typing import Any, Iterable, Iterator

from etrobo_dsl.catalog.builtin import BUILTIN
from etrobo_dsl.catalog.spec import Kind, ParamSpec, Primitive, RobotLimit

__all__ = ["Catalog", "Kind", "ParamSpec", "Primitive", "RobotLimit", "default_catalog",
           "USER_IMPLEMENTATIONS"]

ENTRY_POINT_GROUP = "etrobo_dsl.primitives"

#: name -> implementation factory registered by a user package (runtime picks these up)
USER_IMPLEMENTATIONS: dict[str, Any] = {}


class Catalog:
    def __init__(self, primitives: Iterable[Primitive]) -> None:
        self._by_name: dict[str, Primitive] = {}
        for p in primitives:
            self.add(p)

    def add(self, primitive: Primitive) -> None:
        self._by_name[primitive.name] = primitive

    def get(self, name: str) -> Primitive | None:
        return self._by_name.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def __iter__(self) -> Iterator[Primitive]:
        return iter(self._by_name.values())

    def names(self, kind: Kind | None = None) -> list[str]:
        return [p.name for p in self._by_name.values() if kind is None or p.kind is kind]

    def of_kind(self, kind: Kind) -> list[Primitive]:
        return [p for p in self._by_name.values() if p.kind is kind]


class _Entry:
    """An entry point read back from the cache: what :func:`_load_user_primitives` uses."""

    def __init__(self, name: str, value: str, group: str) -> None:
        self.name, self.value, self.group = name, value, group

    def load(self) -> Any:
        """The object ``module:attr.attr [extras]`` names (as ``EntryPoint.load`` does)."""
        module, _, attrs = self.value.split("[", 1)[0].partition(":")
        obj: Any = importlib.import_module(module.strip())
        for attr in filter(None, attrs.strip().split(".")):
            obj = getattr(obj, attr)
        return obj


def _installed_key(group: str) -> str:
    """The cache key of ``group``'s entry points: the interpreter, ``sys.path`` and the
    distributions on it (name; entry_points.txt size and modification time)."""
    h = hashlib.sha256(repr((group, sys.version, sys.executable, sys.path)).encode())
    for folder in sys.path:
        try:
            names = sorted(os.listdir(folder or "."))
        except OSError:
            continue
        for name in names:
            if name.endswith((".dist-info", ".egg-info")):
                try:
                    st = os.stat(os.path.join(folder or ".", name, "entry_points.txt"))
                    h.update(f"{folder}\0{name}\0{st.st_size}\0{st.st_mtime_ns}\n".encode())
                except OSError:
                    h.update(f"{folder}\0{name}\0-\n".encode())
    return h.hexdigest()[:32]


def entry_points(*, group: str) -> list[Any]:
    """The entry points of ``group``: from the cache folder when nothing installed has
    changed, else from ``importlib.metadata`` (and kept)."""
    from etrobo_dsl import cachefile
    from etrobo_dsl.fileio import cache_dir

    folder = cache_dir("plugins")
    key = _installed_key(group) if folder is not None else ""
    if folder is not None:
        kept = cachefile.load(folder / f"{key}.json", 1, key, 1 << 20)
        if isinstance(kept, list) and all(isinstance(e, list) and len(e) == 2 and
                                          all(isinstance(v, str) for v in e) for e in kept):
            return [_Entry(name, value, group) for name, value in kept]
    from importlib import metadata

    found = list(metadata.entry_points(group=group))
    if folder is not None:
        cachefile.save(folder / f"{key}.json", 1, key, [[ep.name, ep.value] for ep in found])
    return found


def _load_user_primitives(catalog: Catalog) -> None:
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        provider = ep.load()
        for item in provider():
            primitive, impl = item if isinstance(item, tuple) else (item, None)
            catalog.add(primitive)
            if impl is not None:
                USER_IMPLEMENTATIONS[primitive.name] = impl


_DEFAULT: Catalog | None = None


def default_catalog(*, plugins: bool = True) -> Catalog:
    """The built-in catalog plus user primitives from entry points (cached)."""
    global _DEFAULT
    if not plugins:
        return Catalog(BUILTIN)
    if _DEFAULT is None:
        _DEFAULT = Catalog(BUILTIN)
        _load_user_primitives(_DEFAULT)
    return _DEFAULT
