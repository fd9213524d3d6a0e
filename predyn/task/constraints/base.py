"""Constraints g(Upsilon) = 0 from the available information Upsilon (paper sec. 4)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class Constraint(ABC):
    """A piece of available information, imposed on the symbolic trajectory.

    ``impose`` adds its (scaled) rows with ``traj.add_constraint``; it must not assume any
    particular transcription beyond the :class:`SymbolicTrajectory` interface.
    """

    name: str = "constraint"

    @abstractmethod
    def impose(self, traj: SymbolicTrajectory) -> None:
        """Add this constraint's rows to the transcription."""

    def known_positions(self, final_time: float) -> list[tuple[float, np.ndarray]]:
        """(time, q with NaN where unknown) pairs this constraint pins; used by initial guesses."""
        return []


def as_values(values: object, n: int, what: str) -> np.ndarray | None:
    """A length-n float array with NaN for "not given", or None when nothing is given."""
    if values is None:
        return None
    arr = np.asarray(values, dtype=float).reshape(-1)
    if arr.shape != (n,):
        raise ValueError(f"{what} needs {n} values, got {arr.size}")
    return arr
