"""Symbolic forward kinematics: frame placements, velocities, Jacobians, centre of mass.

All positions are in m, velocities in m/s and rad/s, in the world (universe) frame unless a
``reference`` says otherwise. ``reference`` follows Pinocchio's ``ReferenceFrame``:

* ``"local"``: the twist of the frame expressed in the frame itself;
* ``"local_world_aligned"``: the velocity of the frame origin and the angular velocity, in
  world axes (``R v_local``, ``R w_local``);
* ``"world"``: the spatial twist expressed at the world origin (``w = R w_local``,
  ``v = R v_local + p x w``).

The Jacobian is ``J(q) = d(frame velocity)/dv`` (6 x nv, linear rows first), exact because
the frame velocity is linear in v: for a free-flyer it maps the local tangent velocity, as
``pin.computeFrameJacobian`` does.
"""

from __future__ import annotations

import re
from typing import Literal

import casadi as ca
import numpy as np
import pinocchio as pin

from predyn.dynamics.spatial import Motion, Transform, const, cross
from predyn.dynamics.tree import kinematic_tree
from predyn.errors import ModelError

Reference = Literal["local_world_aligned", "local", "world"]

_REFERENCES: dict[str, Reference] = {
    "local_world_aligned": "local_world_aligned", "local": "local", "world": "world",
}


def frame_id(model: pin.Model, frame: str | int) -> int:
    """Index of a frame given by name or id; unknown names raise :class:`ModelError`."""
    if isinstance(frame, str):
        if not model.existFrame(frame):
            raise ModelError(f"model {model.name!r} has no frame {frame!r}")
        return int(model.getFrameId(frame))
    fid = int(frame)
    if not 0 <= fid < model.nframes:
        raise ModelError(f"model {model.name!r} has no frame id {fid} (nframes={model.nframes})")
    return fid


def _reference(reference: str | pin.ReferenceFrame) -> Reference:
    if isinstance(reference, pin.ReferenceFrame):
        reference = str(reference.name).lower()
    try:
        return _REFERENCES[reference]
    except KeyError:
        raise ValueError(f"reference must be one of {sorted(_REFERENCES)}, "
                         f"got {reference!r}") from None


def _name(prefix: str, model: pin.Model, fid: int) -> str:
    """A C-identifier Function name (the Function may be code-generated)."""
    return re.sub(r"\W", "_", f"{prefix}_{model.frames[fid].name}")


def _frame_kinematics(model: pin.Model, fid: int, q: ca.SX,
                      v: ca.SX | None) -> tuple[Transform, Motion | None]:
    """World placement ``oMf`` and local twist of frame ``fid`` (twist None when v is None)."""
    frame = model.frames[fid]
    jid = int(frame.parentJoint)
    links = kinematic_tree(model, q, model.supports[jid])
    oMi = Transform.identity()
    twist = Motion.zero()
    for link in links:
        oMi = oMi.compose(link.placement())
        if v is not None:
            twist = link.velocity(twist, v)
    iMf = Transform.constant(frame.placement.rotation, frame.placement.translation)
    oMf = oMi.compose(iMf)
    return oMf, (iMf.act_inv_motion(twist) if v is not None else None)


def frame_placement(model: pin.Model, frame: str | int) -> ca.Function:
    """``Function(q) -> (p (3), R (3x3))``: world position (m) and orientation of a frame.

    Matches ``pin.framesForwardKinematics`` then ``data.oMf[frame]``.
    """
    fid = frame_id(model, frame)
    q = ca.SX.sym("q", model.nq)
    oMf, _ = _frame_kinematics(model, fid, q, None)
    return ca.Function(_name("frame_placement", model, fid), [q], [oMf.p, oMf.R],
                       ["q"], ["p", "R"])


def frame_positions(model: pin.Model, frames: list[str]) -> ca.Function:
    """``Function(q) -> x`` (3 x P, m): world positions of the origins of the named frames.

    One pass over the kinematic tree shared by all frames (the contact points of both feet
    share most of their chain), each joint's transform composed placement by motion, the
    frame's offset applied to the point. Matches ``pin.framesForwardKinematics`` then
    ``data.oMf[frame].translation``.
    """
    q = ca.SX.sym("q", model.nq)
    world: dict[int, Transform] = {0: Transform.identity()}
    for link in kinematic_tree(model, q):
        T = world[link.parent]
        for P, M in zip(link.placements, link.motions, strict=True):
            T = T.compose(P).compose(M)
        world[link.joint_id] = T
    cols = []
    for name in frames:
        frame = model.frames[frame_id(model, name)]
        cols.append(world[frame.parentJoint].act_point(const(frame.placement.translation)))
    return ca.Function("frame_positions", [q], [ca.horzcat(*cols)], ["q"], ["x"])


def _express(oMf: Transform, twist: Motion, reference: Reference) -> Motion:
    if reference == "local":
        return twist
    lin, ang = ca.mtimes(oMf.R, twist.lin), ca.mtimes(oMf.R, twist.ang)
    if reference == "local_world_aligned":
        return Motion(lin, ang)
    return Motion(lin + cross(oMf.p, ang), ang)


def frame_velocity(model: pin.Model, frame: str | int,
                   reference: Reference | pin.ReferenceFrame = "local_world_aligned",
                   ) -> ca.Function:
    """``Function(q, v) -> (linear (3), angular (3))``: the frame's velocity in ``reference``.

    Matches ``pin.forwardKinematics(q, v)`` then ``pin.getFrameVelocity(.., reference)``.
    """
    fid = frame_id(model, frame)
    ref = _reference(reference)
    q, v = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nv)
    oMf, twist = _frame_kinematics(model, fid, q, v)
    m = _express(oMf, twist, ref)
    return ca.Function(_name("frame_velocity", model, fid), [q, v], [m.lin, m.ang],
                       ["q", "v"], ["linear", "angular"])


def frame_jacobian(model: pin.Model, frame: str | int,
                   reference: Reference | pin.ReferenceFrame = "local_world_aligned",
                   ) -> ca.Function:
    """``Function(q) -> J (6 x nv)`` with ``[linear; angular] = J v`` in ``reference``.

    Matches ``pin.computeFrameJacobian(model, data, q, frame, reference)``.
    """
    fid = frame_id(model, frame)
    ref = _reference(reference)
    q, v = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nv)
    oMf, twist = _frame_kinematics(model, fid, q, v)
    m = _express(oMf, twist, ref)
    J = ca.jacobian(m.vector(), v)  # exact: the twist is linear in v
    return ca.Function(_name("frame_jacobian", model, fid), [q], [J], ["q"], ["J"])


def _com_terms(model: pin.Model, q: ca.SX, v: ca.SX | None) -> tuple[ca.SX, ca.SX | None]:
    """Mass-weighted sums ``sum m_i c_i`` (kg m) and ``sum m_i cdot_i`` (kg m/s), world."""
    links = kinematic_tree(model, q)
    oM: dict[int, Transform] = {0: Transform.identity()}
    twist: dict[int, Motion] = {0: Motion.zero()}
    mc = const(np.zeros(3))
    mv = const(np.zeros(3)) if v is not None else None
    for link in links:
        oM[link.joint_id] = oM[link.parent].compose(link.placement())
        if v is not None:
            twist[link.joint_id] = link.velocity(twist[link.parent], v)
        inertia = model.inertias[link.joint_id]
        if inertia.mass == 0.0:
            continue
        c = const(inertia.lever)
        mc = mc + inertia.mass * oM[link.joint_id].act_point(c)
        if v is not None:
            t = twist[link.joint_id]
            mv = mv + inertia.mass * ca.mtimes(oM[link.joint_id].R, t.lin + cross(t.ang, c))
    return mc, mv


def _total_mass(model: pin.Model) -> float:
    mass = float(sum(inertia.mass for inertia in model.inertias))
    if mass <= 0.0:
        raise ModelError(f"model {model.name!r} has no mass: no centre of mass")
    return mass


def center_of_mass(model: pin.Model) -> ca.Function:
    """``Function(q) -> c (3)``: world position of the centre of mass (m), as pin.centerOfMass."""
    q = ca.SX.sym("q", model.nq)
    mc, _ = _com_terms(model, q, None)
    return ca.Function("center_of_mass", [q], [mc / _total_mass(model)], ["q"], ["c"])


def center_of_mass_velocity(model: pin.Model) -> ca.Function:
    """``Function(q, v) -> vc (3)``: world velocity of the centre of mass (m/s).

    Matches ``pin.centerOfMass(model, data, q, v)`` then ``data.vcom[0]``.
    """
    q, v = ca.SX.sym("q", model.nq), ca.SX.sym("v", model.nv)
    _, mv = _com_terms(model, q, v)
    return ca.Function("center_of_mass_velocity", [q, v], [mv / _total_mass(model)],
                       ["q", "v"], ["vc"])
