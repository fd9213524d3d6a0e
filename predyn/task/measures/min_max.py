"""Min-max torque, paper eq. 18, by an epigraph variable."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import casadi as ca
import numpy as np

from predyn.config.base import Flag
from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class MinMax(PerformanceMeasure):
    r"""J = max_{t in [0,T], i} |\tau_i(t)|  (N m).

    The non-smooth max is replaced by an epigraph variable z >= 0 with -z <= tau_i(t_j) <= z at
    every collocation point t_j; J = z. With ``normalize=True`` torques are divided by their
    limits first.
    """

    name = "min-max"

    class Config(MeasureConfig):
        """``{kind: min-max, normalize: false}``."""

        kind: Literal["min-max"]
        #: divide torques by their limits (dimensionless)
        normalize: Flag = False

    def __init__(self, normalize: bool = False):
        self.normalize = normalize

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> MinMax:
        return cls(normalize=cfg.normalize)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        scale = float(np.max(traj.tau_scale))
        z = traj.add_variable("min_max_bound", 1, lower=0.0, upper=np.inf,
                              guess=scale, scale=scale)
        tau = traj.tau
        if self.normalize:
            tau = tau / ca.DM(traj.tau_limits)
        m = tau.shape[0] * tau.shape[1]
        flat = ca.reshape(tau, m, 1)
        # z - tau >= 0 and z + tau >= 0, scaled by the torque scale.
        traj.add_constraint("min_max_epigraph", ca.vertcat(z - flat, z + flat) / scale,
                            lower=0.0, upper=np.inf)
        return z

    def nominal(self, traj: SymbolicTrajectory) -> float:
        return float(np.max(traj.tau_weight_scale)) or 1.0
