"""Force elements: generalized forces other than the joint torques (e.g. ground contact).

A force element brings unknowns of its own (its "controls", e.g. contact forces at the foot
points, one column per collocation point), their bounds, the generalized force they exert on
the skeleton (which enters the equations of motion), and path constraints of its own
(friction cone, complementarity with the ground distance, ...).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, ClassVar

import casadi as ca
import numpy as np

from predyn.config.base import Strict

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class ForceElementConfig(Strict):
    """The keys of every force element's config section: ``kind``, its name in
    ``FORCE_ELEMENTS``."""

    kind: str


class ForceElement(ABC):
    """Unknown forces acting on the skeleton, with the constraints that make them physical."""

    name: str = "force"

    #: The element's config section (a registered element defines its own).
    Config: ClassVar[type[ForceElementConfig]]

    @classmethod
    def from_config(cls, cfg: ForceElementConfig, context: BuildContext) -> ForceElement:
        """The element its config section describes, checked against the model."""
        raise NotImplementedError(f"{cls.__name__} is not built from a config")

    @property
    @abstractmethod
    def n_controls(self) -> int:
        """Number of unknowns per collocation point."""

    @abstractmethod
    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of the unknowns (SI units), each of length n_controls."""

    def control_bounds_at(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the unknowns at each collocation point, each (n_controls, len(times)).

        Default: :meth:`control_bounds` at every point. Override for bounds that change in
        time (e.g. a contact force that must vanish while its point is off the ground).
        """
        lo, hi = self.control_bounds()
        n = len(times)
        return (np.repeat(np.asarray(lo, float).reshape(-1, 1), n, axis=1),
                np.repeat(np.asarray(hi, float).reshape(-1, 1), n, axis=1))

    @abstractmethod
    def control_scale(self) -> np.ndarray:
        """Typical magnitude of each unknown (for scaling to O(1), eq. 13)."""

    @abstractmethod
    def generalized_force(self, traj: SymbolicTrajectory, u: ca.MX) -> ca.MX:
        """Generalized force (nv x n_points) of the unknowns u (n_controls x n_points)."""

    def impose(self, traj: SymbolicTrajectory, u: ca.MX) -> None:  # noqa: B027
        """Add path constraints of this element (default: none)."""

    def control_names(self) -> list[str]:
        return [f"{self.name}_{i}" for i in range(self.n_controls)]
