r"""Left-right symmetry of walking: the cyclic, mirrored step as a constraint.

Mirror in the sagittal plane (reflection S = diag(1, -1, 1), y -> -y). A DOF i maps onto its
twin k (``left_`` <-> ``right_``; central DOF onto themselves) with a sign s_i:

    mirror(q)_k = s_i q_i,        s_i = sign(axis_k . S* axis_i),

where S* axis = S axis for a translation (a true vector) and S* axis = -S axis for a rotation
(an axial vector), axes in world coordinates at q = 0. So flexion (axis along y) keeps its
sign, ab/adduction and axial rotation (x, z) and lateral translation flip.

One step of steady, symmetric walking ends in the mirror image of its start, moved forward by
the step length L (the "symmetric and cyclic conditions" of Xiang et al. 2009):

    q(T) = mirror(q(0)) + L e_tx,     qdot(T) = mirror(qdot(0))        (rad, m, rad/s, m/s).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.task.constraints.base import Constraint

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class MirrorSymmetry(Constraint):
    """q(T) = mirror(q(0)) + L e_x, qdot(T) = mirror(qdot(0)) (see the module docstring).

    Args:
        mirror: the skeleton's :class:`~predyn.dynamics.MirrorMap` (``mirror_q``, ``mirror_v``).
        forward_dof: velocity index of the forward translation (``pelvis_tx``).
        step_length: L (m).
    """

    name = "symmetry"

    def __init__(self, mirror: object, forward_dof: int, step_length: float):
        self.mirror = mirror
        self.forward_dof = int(forward_dof)
        self.step_length = float(step_length)

    def shift(self, n: int) -> np.ndarray:
        d = np.zeros(n)
        d[self.forward_dof] = self.step_length
        return d

    def impose(self, traj: SymbolicTrajectory) -> None:
        end = traj.n_points - 1
        q0, qT = traj.q[:, 0], traj.q[:, end]
        v0, vT = traj.v[:, 0], traj.v[:, end]
        dq = qT - self.mirror.mirror_q(q0) - ca.DM(self.shift(traj.nv))
        dv = vT - self.mirror.mirror_v(v0)
        traj.add_constraint("symmetry_q", dq / ca.DM(traj.q_scale), lower=0.0, upper=0.0)
        traj.add_constraint("symmetry_v", dv / ca.DM(traj.v_scale), lower=0.0, upper=0.0)

    def residual(self, q: np.ndarray, v: np.ndarray) -> float:
        """max |q(T) - mirror(q(0)) - L e_x|, |v(T) - mirror(v(0))| (rad, m, rad/s, m/s)."""
        dq = q[:, -1] - self.mirror.mirror_q(q[:, 0]) - self.shift(q.shape[0])
        dv = v[:, -1] - self.mirror.mirror_v(v[:, 0])
        return float(max(np.max(np.abs(dq)), np.max(np.abs(dv))))
