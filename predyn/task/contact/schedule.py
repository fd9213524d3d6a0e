r"""When each contact frame carries load: an explicit schedule over the horizon.

A schedule knows nothing of feet or gaits: per contact frame, the intervals of the horizon in
which it is loaded, and the windows in which it must clear the ground by a margin. Times are
fractions ``s = t / T`` of the horizon T (0 at the start, 1 at the end), so that a schedule
holds for any final time. A task that knows about gait (heel strike, foot flat, heel off, toe
off) produces such a schedule (``predyn.tasks.walk.schedule``).

On a grid of M evenly spaced collocation points ``s_j = j / (M - 1)``, interval [a, b) loads
the points with ``snap(a) <= s_j < snap(b)`` (``snap`` rounds to the nearest point, so an
event falls on a point, never between two), and b = 1 also loads the last point: an
interval that reaches the end of the horizon is closed there. A clearance window [a, b] is
closed and not snapped: it holds at every point inside it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

Interval = tuple[float, float]


def _checked(frame: str, what: str, intervals: Iterable[Interval]) -> tuple[Interval, ...]:
    out = []
    for a, b in intervals:
        a, b = float(a), float(b)
        if not (0.0 <= a < b <= 1.0):
            raise ValueError(f"{what} interval of {frame!r} must satisfy 0 <= start < end <= 1 "
                             f"(fractions of the horizon), got [{a}, {b}]")
        out.append((a, b))
    return tuple(sorted(out))


@dataclass(frozen=True)
class ContactSchedule:
    """Loaded intervals and clearance windows per contact frame (fractions of the horizon).

    Args:
        loaded: frame name -> intervals [start, end) in which the frame carries load.
        clearance: frame name -> windows [start, end] in which the frame, unloaded, stays at
            least the element's clearance above the ground.
    """

    loaded: Mapping[str, tuple[Interval, ...]]
    clearance: Mapping[str, tuple[Interval, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "loaded", {f: _checked(f, "loaded", iv)
                                            for f, iv in self.loaded.items()})
        object.__setattr__(self, "clearance", {f: _checked(f, "clearance", iv)
                                               for f, iv in self.clearance.items()})

    def loaded_at(self, frames: Iterable[str], n_points: int) -> np.ndarray:
        """(P, n_points) bool: whether frame p is loaded at collocation point j."""
        s = np.linspace(0.0, 1.0, n_points)
        frames = list(frames)
        out = np.zeros((len(frames), n_points), dtype=bool)

        def snap(x: float) -> float:
            return round(x * (n_points - 1)) / (n_points - 1)

        for i, frame in enumerate(frames):
            for a, b in self.loaded.get(frame, ()):
                mask = (s >= snap(a) - 1e-9) & (s < snap(b) - 1e-9)
                if b >= 1.0:
                    mask |= s >= snap(a) - 1e-9
                out[i] |= mask
        return out

    def loaded_at_fractions(self, frames: Iterable[str], s: np.ndarray) -> np.ndarray:
        """(P, len(s)) bool: loaded at fractions s of the horizon (no snapping; for guesses
        and views between collocation points)."""
        s = np.asarray(s, float)
        frames = list(frames)
        out = np.zeros((len(frames), s.size), dtype=bool)
        for i, frame in enumerate(frames):
            for a, b in self.loaded.get(frame, ()):
                out[i] |= (s >= a) & ((s < b) | (b >= 1.0))
        return out

    def clearance_at(self, frames: Iterable[str], n_points: int) -> np.ndarray:
        """(P, n_points) bool: whether frame p is inside one of its clearance windows."""
        s = np.linspace(0.0, 1.0, n_points)
        frames = list(frames)
        out = np.zeros((len(frames), n_points), dtype=bool)
        for i, frame in enumerate(frames):
            for a, b in self.clearance.get(frame, ()):
                out[i] |= (s >= a - 1e-9) & (s <= b + 1e-9)
        return out
