"""The kinematic tree of a Pinocchio model with symbolic joint transforms.

A :class:`Link` is one Pinocchio joint (and the body it carries) seen by the recursive
algorithms: its parent, its elementary steps (see :mod:`predyn.dynamics.joints`), and for each
step the constant placement ``P_k`` and the joint motion ``M_k(q)``, so that the transform from
the parent joint frame to this joint frame is ``lMi = P_0 M_0(q) P_1 M_1(q) ...``.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import casadi as ca
import pinocchio as pin

from predyn.dynamics.joints import JointStep, joint_steps
from predyn.dynamics.spatial import Motion, Transform


@dataclass(frozen=True)
class Link:
    """One joint with its parent, steps, constant placements and symbolic motions."""

    joint_id: int
    parent: int
    steps: list[JointStep]
    placements: list[Transform]
    motions: list[Transform]

    def stages(self) -> list[tuple[JointStep, Transform, Transform]]:
        return list(zip(self.steps, self.placements, self.motions, strict=True))

    def placement(self) -> Transform:
        """``lMi``: coordinates in this joint's frame -> coordinates in the parent's (m)."""
        T = self.placements[0].compose(self.motions[0])
        for P, M in zip(self.placements[1:], self.motions[1:], strict=True):
            T = T.compose(P).compose(M)
        return T

    def velocity(self, v_parent: Motion, v: ca.SX) -> Motion:
        """Spatial velocity of this joint frame (local): ``iXl v_l + S qdot``, step by step."""
        vi = v_parent
        for step, P, M in self.stages():
            vi = M.act_inv_motion(P.act_inv_motion(vi)) + Motion(*step.joint_velocity(v))
        return vi


def kinematic_tree(model: pin.Model, q: ca.SX,
                   joint_ids: Iterable[int] | None = None) -> list[Link]:
    """Links of ``model`` at symbolic q, in Pinocchio's order (parents before children).

    ``joint_ids`` restricts the list (e.g. to the support of one frame); joint 0, the
    universe, is never included.
    """
    ids = range(1, model.njoints) if joint_ids is None else sorted(set(joint_ids) - {0})
    links = []
    for jid in ids:
        steps = joint_steps(model, jid)
        placements = [Transform.constant(s.placement.rotation, s.placement.translation)
                      for s in steps]
        links.append(Link(jid, int(model.parents[jid]), steps, placements,
                          [s.motion(q) for s in steps]))
    return links
