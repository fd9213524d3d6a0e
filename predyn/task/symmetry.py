r"""Left-right symmetry of walking: the cyclic, mirrored step as a constraint.

Mirror in the sagittal plane (reflection S = diag(1, -1, 1), y -> -y). A DOF i maps onto its
twin k (``left_`` <-> ``right_``; central DOF onto themselves) with a sign s_i:

    mirror(q)_k = s_i q_i,        s_i = sign(axis_k . S* axis_i),

where S* axis = S axis for a translation (a true vector) and S* axis = -S axis for a rotation
(an axial vector), axes in world coordinates at q = 0. So flexion (axis along y) keeps its
sign, ab/adduction and axial rotation (x, z) and lateral translation flip.

One step of steady, symmetric walking ends in the mirror image of its start, moved forward by
the step length L (the "symmetric and cyclic conditions" of Xiang et al. 2009):

    q(T) = mirror(q(0)) + d,     qdot(T) = mirror(qdot(0))             (rad, m, rad/s, m/s),

with d the shift of one step: L e_tx on level ground, L e_tx + h e_tz on a slope or a stair
(the pelvis ends a step length ahead and a rise higher).

The forces are cyclic too: the joint torques and every force element's unknowns at T are the
mirror images of those at 0,

    tau(T) = mirror(tau(0)),     u_e(T) = P_e u_e(0)                     (N m, N),

with P_e the element's own mirror (for foot contact: each point takes its twin's force, f_y
changes sign). Without them the step's two ends could carry different forces at the same
(mirrored) state, and the heel strike at t = 0 would take its load at once while the
mirrored heel strike at T carries none: a jump in the cycle's forces. With them, the
equations of motion at T hold at the mirrored state with mirrored forces, so qddot(T) =
mirror(qddot(0)) follows and the whole cycle is continuous.

A full stride (both steps predicted, no symmetry assumed) is periodic instead
(:class:`Periodicity`): the same conditions with the identity for the mirror,
q(T) = q(0) + d, qdot(T) = qdot(0), tau(T) = tau(0), u_e(T) = u_e(0).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.task.constraints.base import Constraint

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class CyclicCondition(Constraint):
    """x(T) = map(x(0)) (+ d for q) of q, qdot, the torques and force-element unknowns.

    Args:
        map_q, map_v: the map of positions and velocities (callables on (n,) or (n, M)).
        shift: d (nq,), the displacement of the end (m; zero for rotations).
        tau_map: (n_tau, n_tau) map of the actuated torques, or None (not imposed).
        control_maps: force element name -> ((n, n) map P of its unknowns, (n,) their scales
            for the rows, n_points -> (n,) bool: the rows to impose). Leave out a row whose
            unknown is fixed by its bounds at T (an unloaded contact point): its image at 0 is
            fixed too, and the row would be empty.
    """

    name = "cyclic"

    def __init__(self, map_q: Callable[[np.ndarray], np.ndarray],
                 map_v: Callable[[np.ndarray], np.ndarray], shift: np.ndarray,
                 tau_map: np.ndarray | None = None,
                 control_maps: dict[str, tuple[np.ndarray, np.ndarray,
                                               Callable[[int], np.ndarray]]] | None = None):
        self.map_q, self.map_v = map_q, map_v
        self.shift_vector = np.asarray(shift, float).copy()
        if not np.all(np.isfinite(self.shift_vector)):
            raise ValueError("the shift of a cyclic condition must be finite")
        self.tau_map = None if tau_map is None else np.asarray(tau_map, float)
        self.control_maps = {k: (np.asarray(P, float), np.asarray(sc, float), rows)
                             for k, (P, sc, rows) in (control_maps or {}).items()}

    def shift(self, n: int) -> np.ndarray:
        """d (n,) (m, rad)."""
        if n != self.shift_vector.size:
            raise ValueError(f"shift has {self.shift_vector.size} entries, the model {n} DOF")
        return self.shift_vector

    def impose(self, traj: SymbolicTrajectory) -> None:
        end = traj.n_points - 1
        q0, qT = traj.q[:, 0], traj.q[:, end]
        v0, vT = traj.v[:, 0], traj.v[:, end]
        dq = qT - self.map_q(q0) - ca.DM(self.shift(traj.nv))
        dv = vT - self.map_v(v0)
        traj.add_constraint(f"{self.name}_q", dq / ca.DM(traj.q_scale), lower=0.0, upper=0.0)
        traj.add_constraint(f"{self.name}_v", dv / ca.DM(traj.v_scale), lower=0.0, upper=0.0)
        if self.tau_map is not None and traj.n_tau:
            dt = traj.tau[:, end] - ca.mtimes(ca.DM(self.tau_map), traj.tau[:, 0])
            traj.add_constraint(f"{self.name}_tau", dt / ca.DM(traj.tau_scale), lower=0.0,
                                upper=0.0)
        for name, (P, scale, rows) in self.control_maps.items():
            keep = np.flatnonzero(rows(traj.n_points))
            if keep.size == 0:
                continue
            u = traj.controls[name]
            du = u[keep, end] - ca.mtimes(ca.DM(P[keep]), u[:, 0])
            traj.add_constraint(f"{self.name}_{name}", du / ca.DM(scale[keep]), lower=0.0,
                                upper=0.0)

    def residual(self, q: np.ndarray, v: np.ndarray) -> float:
        """max |q(T) - map(q(0)) - d|, |v(T) - map(v(0))| (rad, m, rad/s, m/s)."""
        dq = q[:, -1] - self.map_q(q[:, 0]) - self.shift(q.shape[0])
        dv = v[:, -1] - self.map_v(v[:, 0])
        return float(max(np.max(np.abs(dq)), np.max(np.abs(dv))))


class MirrorSymmetry(CyclicCondition):
    """q(T) = mirror(q(0)) + d, qdot(T) = mirror(qdot(0)) (see the module docstring).

    Args:
        mirror: the skeleton's :class:`~predyn.dynamics.MirrorMap` (``mirror_q``, ``mirror_v``).
        shift: d (nq,): L e_x on level ground, L e_x + h e_z for a rise h (m).
        tau_mirror: (n_tau, n_tau) mirror of the actuated torques, or None (not imposed).
        control_mirrors: as ``control_maps`` of :class:`CyclicCondition`.
    """

    name = "symmetry"

    def __init__(self, mirror: object, shift: np.ndarray,
                 tau_mirror: np.ndarray | None = None,
                 control_mirrors: dict[str, tuple[np.ndarray, np.ndarray,
                                                  Callable[[int], np.ndarray]]] | None = None):
        self.mirror = mirror
        super().__init__(mirror.mirror_q, mirror.mirror_v, shift, tau_mirror, control_mirrors)

    @staticmethod
    def torque_mirror(mirror: object, actuated: np.ndarray) -> np.ndarray:
        """The mirror of the actuated torques: the velocity mirror on the actuated DOF."""
        act = np.asarray(actuated, int)
        return np.asarray(mirror.matrix, float)[np.ix_(act, act)]


class Periodicity(CyclicCondition):
    """q(T) = q(0) + d, qdot(T) = qdot(0), tau(T) = tau(0), u(T) = u(0) (a full stride).

    Args:
        shift: d (nq,): the stride (two steps) along x, plus any rise (m).
        n_tau: number of actuated torques (None: torques not imposed).
        control_rows: force element name -> ((n,) scales of its unknowns, n_points -> (n,)
            bool rows to impose).
    """

    name = "periodicity"

    def __init__(self, shift: np.ndarray, n_tau: int | None = None,
                 control_rows: dict[str, tuple[np.ndarray,
                                               Callable[[int], np.ndarray]]] | None = None):
        def same(x: np.ndarray) -> np.ndarray:
            return x

        super().__init__(same, same, shift, None if n_tau is None else np.eye(n_tau),
                         {k: (np.eye(len(sc)), sc, rows)
                          for k, (sc, rows) in (control_rows or {}).items()})
