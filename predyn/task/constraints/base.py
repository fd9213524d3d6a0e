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


def impose_state_values(traj: SymbolicTrajectory, name: str,
                        rows: list[tuple[str, object, object, np.ndarray]]) -> None:
    """expr_i = value_i for every given (non-NaN) entry, scaled by the state's scale.

    ``rows`` holds (label, values, expression, scale) for q and/or v.
    """
    for label, values, expr, scale in rows:
        vals = as_values(values, traj.nv, f"{name} {label}")
        if vals is None:
            continue
        idx = np.flatnonzero(~np.isnan(vals))
        if idx.size:
            traj.add_constraint(f"{name}_{label}",
                                (expr[idx.tolist()] - vals[idx]) / scale[idx],
                                lower=0.0, upper=0.0)
