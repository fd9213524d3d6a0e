"""Torque-square (dynamic effort), paper eqs. 5 and 17."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal

import casadi as ca
import numpy as np

from predyn.config.base import Flag, Weight
from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class TorqueSquare(PerformanceMeasure):
    r"""J = \int_0^T \sum_i p_i (\tau_i / s_i)^2 dt.

    With ``weights`` p = None all p_i = 1 (eq. 17, units N^2 m^2 s); with weights p_i >= 0 it is
    the weighted measure S_J(p) of eq. 5. With ``normalize=True`` each torque is divided by its
    limit s_i (dimensionless effort, units s), the dynamic effort of walking predictions.
    The integral uses the transcription's quadrature (Simpson for Hermite-Simpson).
    """

    class Config(MeasureConfig):
        """``{kind: torque-square, joint_weights: {pivot: 2.0}, normalize: false}``."""

        kind: Literal["torque-square"]
        #: p_i of eq. 5 by joint name (others 1)
        joint_weights: dict[str, Weight] | None = None
        #: divide torques by their limits (dimensionless effort)
        normalize: Flag = False

    def __init__(self, weights: Sequence[float] | np.ndarray | None = None,
                 normalize: bool = False):
        self.weights = None if weights is None else np.asarray(weights, dtype=float)
        if self.weights is not None and np.any(self.weights < 0):
            raise ValueError("torque-square weights must be >= 0")
        self.normalize = normalize

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> TorqueSquare:
        """p_i from ``joint_weights`` by DOF name (an unknown name is an error there)."""
        return cls(weights=context.joint_vector(cfg.joint_weights, "joint_weights"),
                   normalize=cfg.normalize)

    @property
    def name(self) -> str:  # type: ignore[override]
        """``effort`` (torques over their limits, as walk configs call it) or ``torque-square``."""
        return "effort" if self.normalize else "torque-square"

    def _point_weights(self, traj: SymbolicTrajectory) -> np.ndarray:
        n = traj.n_tau
        p = np.ones(n) if self.weights is None else self.weights
        if p.shape != (n,):
            raise ValueError(f"torque-square needs {n} weights (one per actuated DOF), "
                             f"got {p.shape[0]}")
        if self.normalize:
            p = p / traj.tau_limits**2
        return p

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        p = self._point_weights(traj)
        per_point = ca.sum1(ca.DM(p) * traj.tau**2)   # 1 x M row: sum_i p_i tau_i^2
        return traj.integrate(per_point)

    def nominal(self, traj: SymbolicTrajectory) -> float:
        p = self._point_weights(traj)
        return float(traj.final_time_guess * np.dot(p, traj.tau_weight_scale**2)) or 1.0
