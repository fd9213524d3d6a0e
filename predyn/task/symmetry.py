r"""Left-right symmetry of walking: the mirror map, the cyclic step constraint, the full cycle.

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
import pinocchio as pin

from predyn.skeleton import Skeleton
from predyn.task.constraints.base import Constraint

if TYPE_CHECKING:
    from predyn.solution import Solution
    from predyn.transcription.base import SymbolicTrajectory

_S = np.diag([1.0, -1.0, 1.0])


def twin_name(name: str) -> str:
    """left_* <-> right_*; central names are their own twin."""
    if name.startswith("left_"):
        return "right_" + name[5:]
    if name.startswith("right_"):
        return "left_" + name[6:]
    return name


class SagittalMirror:
    """Mirror map of a skeleton whose q is a plain vector (nq == nv); see the module docstring.

    ``mirror_q``/``mirror_v`` accept numpy arrays (nv,) or (nv, M) and CasADi matrices.
    """

    def __init__(self, skeleton: Skeleton):
        if not skeleton.is_euclidean:
            raise ValueError("the mirror map needs q in R^nv (no quaternion joints)")
        model = skeleton.model
        names = skeleton.dof_names
        data = model.createData()
        q0 = np.zeros(model.nq)
        pin.computeJointJacobians(model, data, q0)
        axes = []
        for i in range(model.nv):
            jid = next(j for j in range(1, model.njoints)
                       if model.idx_vs[j] <= i < model.idx_vs[j] + model.nvs[j])
            J = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            lin, ang = J[:3, i], J[3:, i]
            axes.append(("rot", ang) if np.linalg.norm(ang) > 1e-9 else ("lin", lin))
        self.perm = np.zeros(model.nv, dtype=int)
        self.signs = np.zeros(model.nv)
        for i, name in enumerate(names):
            twin = twin_name(name)
            if twin not in names:
                raise ValueError(f"DOF {name!r} has no mirror twin {twin!r}")
            k = names.index(twin)
            kind, ax = axes[i]
            image = _S @ ax if kind == "lin" else -_S @ ax
            dot = float(np.dot(image, axes[k][1]))
            if abs(abs(dot) - 1.0) > 1e-6 * max(1.0, np.linalg.norm(ax)):
                raise ValueError(f"DOF {twin!r} is not the mirror image of {name!r}")
            # mirror(q)[k] = sign * q[i]
            self.perm[k] = i
            self.signs[k] = np.sign(dot)

    def mirror_v(self, v):  # noqa: ANN001, ANN201 - numpy or CasADi
        """Mirror of a velocity-space quantity (v, a, tau over all DOF)."""
        if isinstance(v, (ca.MX, ca.SX, ca.DM)):
            return ca.mtimes(ca.DM(np.diag(self.signs)), v[self.perm.tolist(), :])
        v = np.asarray(v, dtype=float)
        s = self.signs.reshape((-1,) + (1,) * (v.ndim - 1))
        return s * v[self.perm]

    def mirror_q(self, q):  # noqa: ANN001, ANN201
        """Mirror of a configuration (q in R^nv)."""
        return self.mirror_v(q)


def mirror_map(skeleton: Skeleton):  # noqa: ANN201
    """The dynamics layer's ``MirrorMap`` when it exists, else :class:`SagittalMirror`."""
    try:
        from predyn.dynamics.mirror import mirror_map as dyn_mirror
    except ImportError:
        return SagittalMirror(skeleton)
    return dyn_mirror(skeleton.model)


class MirrorSymmetry(Constraint):
    """q(T) = mirror(q(0)) + L e_x, qdot(T) = mirror(qdot(0)) (see the module docstring).

    Args:
        mirror: an object with ``mirror_q`` and ``mirror_v``.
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


def full_cycle(step: Solution, mirror: object, forward_dof: int, step_length: float,
               control_mirror=None) -> Solution:  # noqa: ANN001
    """The gait cycle: the step, then its mirror image shifted by L in x and T in time.

    The second half's points continue the collocation pattern (node, midpoint, node, ...), so
    the cycle is a valid :class:`Solution` with 4N+1 points whose ``sample`` works over
    [0, 2T]. ``control_mirror(name, u) -> u'`` mirrors force-element unknowns (contact forces
    swap feet, lateral components change sign); without it controls are dropped.
    """
    from predyn.solution import Solution

    T = step.final_time
    shift = np.zeros(step.q.shape[0])
    shift[forward_dof] = step_length
    act = step.actuated

    def cat(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return np.concatenate([a, b[:, 1:]], axis=1)

    tau_m = mirror.mirror_v(step.tau_full())[act]
    controls = {}
    if control_mirror is not None:
        for name, u in step.controls.items():
            controls[name] = cat(u, control_mirror(name, u))
    return Solution(
        t=np.concatenate([step.t, step.t[1:] + T]),
        q=cat(step.q, mirror.mirror_q(step.q) + shift[:, None]),
        v=cat(step.v, mirror.mirror_v(step.v)), a=cat(step.a, mirror.mirror_v(step.a)),
        tau=cat(step.tau, tau_m), dof_names=list(step.dof_names),
        tau_names=list(step.tau_names), controls=controls, model_path=step.model_path,
        root=step.root, converged=step.converged, status=step.status,
        objective=2 * step.objective, iterations=step.iterations,
        solve_time_s=step.solve_time_s, summary={"of": "gait cycle (step + mirrored step)"})
