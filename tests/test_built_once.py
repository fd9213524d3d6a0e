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


def test_put_replaces_and_counts_as_most_recent() -> None:
    store: BuiltOnce[int] = BuiltOnce(2)
    store.get("a", lambda: 1)
    store.get("b", lambda: 2)
    store.put("a", 10)  # replaced, and now the most recent
    store.put("c", 3)   # so "b" goes
    assert dict(store.items()) == {"a": 10, "c": 3}
    assert store.get("a", lambda: 99) == 10
