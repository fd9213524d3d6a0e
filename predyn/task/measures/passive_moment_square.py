r"""The cost of leaning on passive tissue: the square of the elastic passive joint moments."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.task.measures.base import PerformanceMeasure

if TYPE_CHECKING:
    from predyn.skeleton.passive import PassiveMomentModel
    from predyn.transcription.base import SymbolicTrajectory


class PassiveMomentSquare(PerformanceMeasure):
    r"""J = \int_0^T \sum_i (\tau_{el,i}(q) / \tau_{max,i})^2 dt (s).

    tau_el,i(q) = tau_pass,i(q, 0) (N m) is the elastic part of DOF i's passive moment (the
    limit torques, the coupled leg moments, the springs; damping is left out, as PredSim's
    default ``pass_torq_includes_damping = 0``), divided by the DOF's torque limit
    tau_max,i (N m) so that it reads like the effort next to it. DOF without a finite
    positive limit (the pelvis) count nothing.

    Why: with passive moments in the equations of motion and an effort that counts only the
    active torque, a joint pressed against its passive stop gets its moment for free, and
    the optimum sits there: the predicted ankle stays at its dorsiflexion bound through
    stance, held by the passive plantarflexor moment (docs/walking.md). Stretched tissue is
    not free in people (an active muscle pays for its own stretch), and PredSim (Falisse et
    al. 2019, J R Soc Interface 16:20190402) adds the same term to its cost for that reason
    (``W.passMom`` on the squared limit torques). Used with a weight next to the effort.
    """

    name = "passive-moment-square"

    def __init__(self, model: PassiveMomentModel, limits: Sequence[float] | np.ndarray):
        self.model = model
        lim = np.asarray(limits, dtype=float)
        if lim.shape != (len(model.dof_names),):
            raise ValueError(f"passive-moment-square needs {len(model.dof_names)} torque "
                             f"limits (one per velocity DOF), got {lim.shape}")
        ok = np.isfinite(lim) & (lim > 0)
        self.weights = np.where(ok, 1.0 / np.where(ok, lim, 1.0) ** 2, 0.0)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        tau = self.model.function.map(traj.n_points)(traj.q, ca.DM.zeros(traj.v.shape))
        return traj.integrate(ca.sum1(ca.DM(self.weights) * tau**2))

    def nominal(self, traj: SymbolicTrajectory) -> float:
        return float(traj.final_time_guess)
