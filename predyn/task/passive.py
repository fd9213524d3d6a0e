r"""Passive joint moments as a force element of the equations of motion.

With this element the equations of motion at every collocation point read

    ID(q, qdot, qddot) = B tau + tau_pass(q, qdot) + sum_e Q_e,

so tau is the *active* joint torque and an effort measure on tau counts only what the
actuators (muscles) must add to the passive tissue moments. tau_pass is the skeleton's
:class:`~predyn.skeleton.passive.PassiveMomentModel` (N m, per velocity DOF). The element has
no unknowns of its own.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from predyn.config.base import Real
from predyn.skeleton.passive import (
    DEFAULT_MTP,
    MtpSpring,
    PassiveMomentModel,
    human55_passive_joints,
)
from predyn.task.forces import ForceElement, ForceElementConfig

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class PassiveMoments(ForceElement):
    """tau_pass(q, qdot) added to the generalized forces (see the module docstring)."""

    name = "passive"

    class Config(ForceElementConfig):
        """``{kind: passive-moments, scale: 1.0}``: the published passive moment of every
        actuated DOF by its name (human55's names; any other DOF gets PredSim's default
        damping, 0.1 N m s/rad), times ``scale``."""

        kind: Literal["passive-moments"]
        #: factor on every published coefficient (1: as published; 0: no passive moments)
        scale: Annotated[Real, Field(ge=0.0, le=10.0)] = 1.0
        #: the toe joint's spring and damper (``predyn.skeleton.passive.MTP_JOINTS``)
        mtp: MtpSpring = DEFAULT_MTP

    def __init__(self, model: PassiveMomentModel):
        self.model = model

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> PassiveMoments:
        return cls(PassiveMomentModel(context.dof_names,
                                      human55_passive_joints(context.actuated_names,
                                                             mtp=cfg.mtp),
                                      scale=cfg.scale))

    @property
    def n_controls(self) -> int:
        return 0

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return np.zeros(0), np.zeros(0)

    def control_scale(self) -> np.ndarray:
        return np.ones(0)

    def generalized_force(self, traj: SymbolicTrajectory, u: ca.MX) -> ca.MX:
        return self.model.function.map(traj.n_points)(traj.q, traj.v)

    def moments(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Numeric tau_pass (nv, M) (N m) at the columns of q and v, for summaries."""
        return self.model(q, v)
