"""Constraints g(Upsilon) = 0 from the available information Upsilon (paper sec. 4)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, ClassVar, Literal

import numpy as np
from pydantic import model_validator

from predyn.config.base import JointValue, Strict

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory

#: Joint values in a config: a list (one per DOF), a mapping joint name -> value, or
#: "reference" (the task's reference motion at that time, ``BuildContext.known_state``).
Values = list[JointValue] | dict[str, JointValue] | Literal["reference"]


class ConstraintConfig(Strict):
    """The keys of every constraint's config section: ``kind``, its name in ``CONSTRAINTS``
    (a section of one kind, such as ``boundary_conditions``, gives it by default)."""

    kind: str


class KnownStateConfig(ConstraintConfig):
    """q and/or v known at one time (at least one of them)."""

    q: Values | None = None
    v: Values | None = None

    @model_validator(mode="after")
    def _something_known(self) -> KnownStateConfig:
        if self.q is None and self.v is None:
            raise ValueError("q or v (or both)")
        return self


class Constraint(ABC):
    """A piece of available information, imposed on the symbolic trajectory.

    ``impose`` adds its (scaled) rows with ``traj.add_constraint``; it must not assume any
    particular transcription beyond the :class:`SymbolicTrajectory` interface.
    """

    name: str = "constraint"

    #: The constraint's config section (a registered constraint defines its own).
    Config: ClassVar[type[ConstraintConfig]]

    @classmethod
    def from_config(cls, cfg: ConstraintConfig, context: BuildContext) -> Constraint:
        """The constraint its config section describes, checked against the model."""
        raise NotImplementedError(f"{cls.__name__} is not built from a config")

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
