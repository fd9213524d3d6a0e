r"""The gait's contact schedule: heel strike, foot flat, heel off, toe off, as a ContactSchedule.

Events of one foot are fractions of its gait cycle from its heel strike (Perry 1992 normal
gait: foot flat ~8 %, heel off ~31 %, toe off ~60 %; each double support ~10 %). Heel points
are loaded on [0, heel_off), forefoot points on [foot_flat, toe_off). The other foot runs half
a cycle behind. The horizon is

* a ``step`` (the symmetric walk): phase [0, 0.5) of the leading foot, [0.5, 1) of the other;
  s = t / T = 2 (phase - offset);
* a ``stride`` (the full cycle): s = phase of the leading foot; the other foot's intervals
  wrap around the end of the cycle.

Clearance windows: the middle of each foot's swing (``clearance_window``, fractions of the
swing's duration, default its middle half).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from predyn.task.contact import ContactSchedule

SIDES = ("left", "right")
#: The part of the swing (fractions of its duration) where the swing foot must clear.
CLEARANCE_WINDOW = (0.25, 0.75)


@dataclass(frozen=True)
class GaitSchedule:
    """Contact events of one foot as fractions of its gait cycle (heel strike = 0).

    Heel points are loaded on [0, heel_off), forefoot points on [foot_flat, toe_off). Each
    double support lasts ``toe_off - 0.5`` of the cycle.
    """

    foot_flat: float = 0.08
    heel_off: float = 0.31
    toe_off: float = 0.60

    def __post_init__(self) -> None:
        if not (0.0 <= self.foot_flat < self.heel_off < 0.5 < self.toe_off < 1.0):
            raise ValueError("schedule needs 0 <= foot_flat < heel_off < 0.5 < toe_off < 1, got "
                             f"{self.foot_flat}, {self.heel_off}, {self.toe_off}")

    @property
    def double_support(self) -> float:
        """Fraction of the gait cycle of each double support."""
        return self.toe_off - 0.5

    def loaded_interval(self, kind: str) -> tuple[float, float]:
        """Loaded phase interval [start, end) of a ``heel`` or ``forefoot`` point."""
        return (0.0, self.heel_off) if kind == "heel" else (self.foot_flat, self.toe_off)

    def swing_window(self, window: tuple[float, float] = CLEARANCE_WINDOW) -> tuple[float, float]:
        """The phase interval [start, end] of the middle of the swing."""
        to = self.toe_off
        return to + window[0] * (1 - to), to + window[1] * (1 - to)

    def contact_schedule(self, points: Sequence[tuple[str, str, str]], leading: str,
                         span: str = "step",
                         window: tuple[float, float] = CLEARANCE_WINDOW) -> ContactSchedule:
        """The schedule of ``points`` (frame, side, kind) over a ``step`` or a ``stride``."""
        if span not in ("step", "stride"):
            raise ValueError(f"span must be 'step' or 'stride', got {span!r}")
        loaded: dict[str, list[tuple[float, float]]] = {}
        clear: dict[str, list[tuple[float, float]]] = {}
        for frame, side, kind in points:
            offset = 0.0 if side == leading else 0.5
            a, b = self.loaded_interval(kind)
            w0, w1 = self.swing_window(window)
            if span == "step":
                loaded[frame] = _clip(2 * (a - offset), 2 * (b - offset))
                clear[frame] = _clip(2 * (w0 - offset), 2 * (w1 - offset), closed=True)
            else:
                loaded[frame] = _wrap(a + offset, b + offset)
                clear[frame] = _wrap(w0 + offset, w1 + offset)
        return ContactSchedule({f: tuple(iv) for f, iv in loaded.items()},
                               {f: tuple(iv) for f, iv in clear.items()})


def _clip(a: float, b: float, closed: bool = False) -> list[tuple[float, float]]:
    """[a, b) clipped to the horizon [0, 1] (empty when it misses it)."""
    lo, hi = max(0.0, a), min(1.0, b)
    if hi < lo or (hi == lo and not closed) or hi <= 0.0 or lo > 1.0:
        return []
    return [(lo, hi)] if hi > lo else []


def _wrap(a: float, b: float) -> list[tuple[float, float]]:
    """[a, b) on the cycle [0, 1): split where it wraps past the end."""
    a, b = a % 1.0, b - (a - a % 1.0)
    if b <= 1.0:
        return [(a, b)]
    return [(a, 1.0), (0.0, b - 1.0)]
