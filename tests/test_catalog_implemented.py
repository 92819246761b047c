"""Every catalog primitive has an implementation the runtime can bind, and the
mechanisms registry has nothing the catalog does not know (no drift either way)."""

from __future__ import annotations

import importlib.util

import pytest

from etrobo_dsl.catalog import USER_IMPLEMENTATIONS, Kind, default_catalog

if importlib.util.find_spec("etrobo_dsl.mechanisms.registry") is None:  # pragma: no cover
    pytest.skip("the mechanisms registry does not exist yet", allow_module_level=True)

from etrobo_dsl.mechanisms import registry  # noqa: E402

TABLES = {Kind.ACTION: registry.ACTIONS, Kind.CONDITION: registry.DETECTORS,
          Kind.CONTROLLER: registry.CONTROLLERS}
RUNTIME_PROVIDED = getattr(registry, "RUNTIME_CONDITIONS", frozenset({"done"}))


@pytest.mark.parametrize("primitive", list(default_catalog()), ids=lambda p: p.name)
def test_every_catalog_entry_has_an_implementation(primitive) -> None:  # type: ignore[no-untyped-def]
    if primitive.name in RUNTIME_PROVIDED:
        assert primitive.kind is Kind.CONDITION
        return
    impl = TABLES[primitive.kind].get(primitive.name) or USER_IMPLEMENTATIONS.get(primitive.name)
    assert impl is not None, f"{primitive.kind.value} '{primitive.name}' has no implementation"
    assert callable(impl)


@pytest.mark.parametrize("kind", list(TABLES), ids=lambda k: k.value)
def test_registry_names_are_catalog_names(kind: Kind) -> None:
    catalog = default_catalog()
    unknown = [n for n in TABLES[kind] if catalog.get(n) is None or catalog.get(n).kind is not kind]
    assert unknown == []


def test_runtime_binds_the_registry() -> None:
    from etrobo_dsl.runtime import default_implementations

    impls = default_implementations()
    for p in default_catalog():
        if p.name not in RUNTIME_PROVIDED:
            assert p.name in impls.table(p.kind), p.name
