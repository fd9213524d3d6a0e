r"""A smoothness term on the joint accelerations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Annotated, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from predyn.config.base import Real, Weight
from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory

#: Reference acceleration a_ref (rad/s^2 or m/s^2): the order of a swing leg's peak
#: angular acceleration in walking, so that the term reads O(1) per DOF at that size.
REFERENCE_ACCELERATION = 100.0


class AccelerationSquare(PerformanceMeasure):
    r"""J = \int_0^T \sum_i p_i (\ddot q_i / a_ref)^2 dt (s), a_ref = 100 rad/s^2 (m/s^2).

    The joint (and pelvis) accelerations, squared: PredSim's ``W.q_dotdot`` term (Falisse et
    al. 2019, J R Soc Interface 16:20190402; there on every non-arm coordinate, the pelvis
    included), used with a small weight next to the effort. A torque-driven model with an
    effort measure moves segments whose motion costs little torque (the pelvis and trunk
    about the hips, a swinging arm, an unloaded foot) through large, fast excursions; in
    people the same motions cost muscle work and are damped by co-contraction, which a
    torque actuator does not have. ``weights`` p_i >= 0 per velocity DOF (default 1).
    """

    name = "acceleration-square"

    class Config(MeasureConfig):
        """``{kind: acceleration-square, joint_weights: {...}, reference: 100}``."""

        kind: Literal["acceleration-square"]
        #: p_i by DOF name (others 1)
        joint_weights: dict[str, Weight] | None = None
        #: a_ref (rad/s^2 or m/s^2)
        reference: Annotated[Real, Field(gt=0.0)] = REFERENCE_ACCELERATION

    def __init__(self, weights: Sequence[float] | np.ndarray | None = None,
                 reference: float = REFERENCE_ACCELERATION):
        self.weights = None if weights is None else np.asarray(weights, dtype=float)
        if self.weights is not None and np.any(self.weights < 0):
            raise ValueError("acceleration-square weights must be >= 0")
        if not np.isfinite(reference) or reference <= 0:
            raise ValueError(f"reference acceleration must be > 0, got {reference}")
        self.reference = float(reference)

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> AccelerationSquare:
        return cls(weights=context.joint_vector(cfg.joint_weights, "joint_weights"),
                   reference=cfg.reference)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        p = np.ones(traj.nv) if self.weights is None else self.weights
        if p.shape != (traj.nv,):
            raise ValueError(f"acceleration-square needs {traj.nv} weights (one per velocity "
                             f"DOF), got {p.shape}")
        return traj.integrate(ca.sum1(ca.DM(p) * (traj.a / self.reference) ** 2))

    def nominal(self, traj: SymbolicTrajectory) -> float:
        return float(traj.final_time_guess)
