"""predyn.built_once: built once by key, the least recently used dropped first."""

from __future__ import annotations

import pytest

from predyn.built_once import BuiltOnce


def test_built_once_per_key_and_the_least_recently_used_goes() -> None:
    store: BuiltOnce[str] = BuiltOnce(2)
    builds: list[str] = []

    def build(name: str):  # noqa: ANN202
        return lambda: builds.append(name) or name.upper()

    assert store.get("a", build("a")) == "A" and store.get("a", build("a")) == "A"
    store.get("b", build("b"))
    store.get("a", build("a"))  # a is now the most recent: b goes when c comes
    store.get("c", build("c"))
    assert [k for k, _ in store.items()] == ["a", "c"]
    store.get("b", build("b"))
    assert builds == ["a", "b", "c", "b"]


def test_a_store_holds_at_least_one() -> None:
    with pytest.raises(ValueError, match="size must be >= 1"):
        BuiltOnce(0)
