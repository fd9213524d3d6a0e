"""What is built once per process and reused: a small store by key, most recently used kept.

Building a model's symbolic functions costs far more than looking them up (the inverse
dynamics of human55: 0.4 s; its per-point Hessian: 0.3 s), and a mesh refinement, a sweep's
points or an identification's steps build the same ones again.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Hashable, ItemsView
from typing import Generic, TypeVar

T = TypeVar("T")


class BuiltOnce(Generic[T]):
    """At most ``size`` things, by key; the least recently used goes first."""

    def __init__(self, size: int):
        if size < 1:
            raise ValueError(f"size must be >= 1, got {size}")
        self.size = size
        self._items: OrderedDict[Hashable, T] = OrderedDict()

    def get(self, key: Hashable, build: Callable[[], T]) -> T:
        """The thing of ``key``, built by ``build()`` the first time."""
        if key in self._items:
            self._items.move_to_end(key)
            return self._items[key]
        self._items[key] = built = build()
        if len(self._items) > self.size:
            self._items.popitem(last=False)
        return built

    def put(self, key: Hashable, value: T) -> None:
        """Keep ``value`` under ``key`` (replacing what was there), as the most recent."""
        self._items[key] = value
        self._items.move_to_end(key)
        if len(self._items) > self.size:
            self._items.popitem(last=False)

    def items(self) -> ItemsView[Hashable, T]:
        return self._items.items()
