"""The primitive catalog: built-in primitives plus those users register.

Users register primitives through the ``etrobo_dsl.primitives`` entry-point group: the
entry point names a callable returning an iterable of
``(Primitive, implementation_factory_or_None)`` pairs (see ``examples/``). The
catalog itself stores only the :class:`Primitive` records; implementations are kept
in :data:`USER_IMPLEMENTATIONS` for the runtime to pick up.
"""

from __future__ import annotations

from importlib.metadata import entry_points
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
