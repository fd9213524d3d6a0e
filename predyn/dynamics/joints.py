"""Pinocchio joints as chains of elementary joints with a constant motion subspace.

Every supported Pinocchio joint is rewritten as one or more :class:`JointStep`: a constant
placement followed by a joint motion ``M_J(q)`` whose motion subspace ``S`` (6 x nv, linear rows
first) is constant in the step's own frame. For such a step the joint velocity is
``v_J = S qdot`` and the bias acceleration ``c_J`` is zero, so the recursive algorithms only
need ``M_J(q)`` and ``S``. Joints whose ``S`` varies with q (``SphericalZYX``, ``Universal``,
``Composite``) become chains of steps joined by massless frames, which is the same mechanics
(the chain's torques are ``S_k^T f_k`` with the body force carried back through the chain).

Configuration conventions are Pinocchio's:

===================  =======================  ============================================
kind                 q                        M_J(q)
===================  =======================  ============================================
revolute             theta (rad)              (R(a, theta), 0)
revolute_unbounded   (cos theta, sin theta)   (R(a, theta), 0)
prismatic            d (m)                    (I, d a)
helical              theta (rad)              (R(a, theta), pitch theta a), pitch in m/rad
spherical            quaternion (x, y, z, w)  (R(quat), 0); v = angular velocity, local
free_flyer           (p, quaternion)          (R(quat), p); v = (linear, angular), local
translation          p (m)                    (I, p)
planar               (x, y, cos, sin)         (R_z, (x, y, 0)); v = (vx, vy, wz), local
===================  =======================  ============================================
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np
import pinocchio as pin

from predyn.dynamics.spatial import Transform, const, snap
from predyn.errors import UnsupportedJointError

StepKind = Literal["revolute", "revolute_unbounded", "prismatic", "helical", "spherical",
                   "free_flyer", "translation", "planar"]

_REVOLUTE = {"JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned"}
_REVOLUTE_UNBOUNDED = {"JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
                       "JointModelRevoluteUnboundedUnaligned"}
_PRISMATIC = {"JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned"}
_HELICAL = {"JointModelHX", "JointModelHY", "JointModelHZ", "JointModelHelicalUnaligned"}
_SIMPLE = {"JointModelFreeFlyer": "free_flyer", "JointModelSpherical": "spherical",
           "JointModelTranslation": "translation", "JointModelPlanar": "planar"}

#: Pinocchio joint types this module implements.
SUPPORTED_JOINTS = frozenset(_REVOLUTE | _REVOLUTE_UNBOUNDED | _PRISMATIC | _HELICAL
                             | set(_SIMPLE) | {"JointModelSphericalZYX", "JointModelUniversal",
                                               "JointModelComposite"})

_UNIT = np.eye(3)


@dataclass(frozen=True)
class JointStep:
    """One elementary joint: ``placement * M_J(q[idx_q:idx_q+nq])``, motion subspace ``S``.

    Attributes:
        kind: the elementary joint type (see the module table).
        placement: constant transform from the previous frame to this step's frame at q = 0.
        axis: unit axis (in the step frame) of revolute, prismatic and helical steps.
        pitch: helical pitch in m/rad (0 otherwise).
        idx_q, nq, idx_v, nv: where the step's coordinates sit in the model's q and v.
    """

    kind: StepKind
    placement: pin.SE3
    axis: np.ndarray
    pitch: float
    idx_q: int
    nq: int
    idx_v: int
    nv: int

    @property
    def motion_subspace(self) -> np.ndarray:
        """Constant S (6 x nv): the joint velocity in the step frame is ``S qdot``."""
        S = np.zeros((6, self.nv))
        if self.kind in ("revolute", "revolute_unbounded"):
            S[3:, 0] = self.axis
        elif self.kind == "prismatic":
            S[:3, 0] = self.axis
        elif self.kind == "helical":
            S[:3, 0] = self.pitch * self.axis
            S[3:, 0] = self.axis
        elif self.kind == "free_flyer":
            S[:, :] = np.eye(6)
        elif self.kind == "spherical":
            S[3:, :] = np.eye(3)
        elif self.kind == "translation":
            S[:3, :] = np.eye(3)
        elif self.kind == "planar":
            S[0, 0] = S[1, 1] = S[5, 2] = 1.0
        return S

    def joint_velocity(self, v: ca.SX) -> tuple[ca.SX, ca.SX]:
        """``S v_seg`` as (linear, angular) 3x1 SX; zero rows of S fold away."""
        S = self.motion_subspace
        vs = v[self.idx_v:self.idx_v + self.nv]
        return ca.mtimes(const(S[:3]), vs), ca.mtimes(const(S[3:]), vs)

    def project(self, lin: ca.SX, ang: ca.SX) -> ca.SX:
        """``S^T f`` for a force (lin, ang) in the step frame: the generalized forces (nv)."""
        S = self.motion_subspace
        return ca.mtimes(const(S[:3].T), lin) + ca.mtimes(const(S[3:].T), ang)

    def motion(self, q: ca.SX) -> Transform:
        """The joint motion ``M_J(q)`` (without the constant placement)."""
        qs = q[self.idx_q:self.idx_q + self.nq]
        if self.kind == "revolute":
            return Transform(axis_rotation(self.axis, ca.cos(qs[0]), ca.sin(qs[0])),
                             const(np.zeros(3)))
        if self.kind == "revolute_unbounded":
            return Transform(axis_rotation(self.axis, qs[0], qs[1]), const(np.zeros(3)))
        if self.kind == "prismatic":
            return Transform(const(_UNIT), const(self.axis) * qs[0])
        if self.kind == "helical":
            return Transform(axis_rotation(self.axis, ca.cos(qs[0]), ca.sin(qs[0])),
                             const(self.pitch * self.axis) * qs[0])
        if self.kind == "free_flyer":
            return Transform(quaternion_matrix(qs[3:7]), qs[0:3])
        if self.kind == "spherical":
            return Transform(quaternion_matrix(qs[0:4]), const(np.zeros(3)))
        if self.kind == "translation":
            return Transform(const(_UNIT), qs[0:3])
        if self.kind == "planar":
            return Transform(axis_rotation(_UNIT[2], qs[2], qs[3]),
                             ca.vertcat(qs[0], qs[1], ca.SX(0)))
        raise AssertionError(self.kind)


def axis_rotation(axis: np.ndarray, c: ca.SX, s: ca.SX) -> ca.SX:
    """Rotation by the angle of (cos, sin) = (c, s) about a unit axis (Rodrigues).

    ``R = c I + s [a]x + (1 - c) a a^T``. Axes along +-x, +-y, +-z use the 4-entry form so
    that no ``c + (1 - c)`` survives where the exact value is 1.
    """
    axis = snap(np.asarray(axis, dtype=float))
    for k in range(3):
        if abs(abs(axis[k]) - 1.0) < 1e-12 and np.allclose(np.delete(axis, k), 0.0, atol=1e-12):
            sk = s if axis[k] > 0 else -s
            i, j = (k + 1) % 3, (k + 2) % 3
            R = ca.SX(ca.DM(np.zeros((3, 3))))
            R[k, k] = 1.0
            R[i, i] = c
            R[j, j] = c
            R[j, i] = sk
            R[i, j] = -sk
            return R
    x, y, z = axis
    t = 1 - c
    return ca.vertcat(
        ca.horzcat(t * (x * x) + c, t * (x * y) - s * z, t * (x * z) + s * y),
        ca.horzcat(t * (x * y) + s * z, t * (y * y) + c, t * (y * z) - s * x),
        ca.horzcat(t * (x * z) - s * y, t * (y * z) + s * x, t * (z * z) + c),
    )


def quaternion_matrix(quat: ca.SX) -> ca.SX:
    """Rotation matrix of a quaternion stored (x, y, z, w), as Eigen computes it.

    Eigen (hence Pinocchio) does not normalize: for a non-unit quaternion the result is not a
    rotation, exactly like ``pin.rnea`` on the same q.
    """
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    tx, ty, tz = 2 * x, 2 * y, 2 * z
    twx, twy, twz = tx * w, ty * w, tz * w
    txx, txy, txz = tx * x, ty * x, tz * x
    tyy, tyz, tzz = ty * y, tz * y, tz * z
    return ca.vertcat(
        ca.horzcat(1 - (tyy + tzz), txy - twz, txz + twy),
        ca.horzcat(txy + twz, 1 - (txx + tzz), tyz - twx),
        ca.horzcat(txz - twy, tyz + twx, 1 - (txx + tyy)),
    )


def joint_steps(model: pin.Model, joint_id: int) -> list[JointStep]:
    """The elementary steps of joint ``joint_id``; the first one carries its joint placement.

    Raises :class:`UnsupportedJointError` naming the joint and its type for anything else
    (mimic joints, ellipsoid joints, ...).
    """
    jmodel = model.joints[joint_id]
    steps = _decompose(model, jmodel, model.names[joint_id], jmodel.idx_q, jmodel.idx_v)
    first = steps[0]
    steps[0] = JointStep(first.kind, model.jointPlacements[joint_id] * first.placement,
                         first.axis, first.pitch, first.idx_q, first.nq, first.idx_v, first.nv)
    return steps


def _decompose(model: pin.Model, jmodel: pin.JointModel, name: str, idx_q: int,
               idx_v: int) -> list[JointStep]:
    kind = jmodel.shortname()
    identity = pin.SE3.Identity()
    zero = np.zeros(3)
    if kind in _REVOLUTE | _REVOLUTE_UNBOUNDED | _PRISMATIC | _HELICAL:
        axis, pitch = _single_dof_axis(model, jmodel, kind)
        step_kind: StepKind = ("revolute" if kind in _REVOLUTE else
                               "revolute_unbounded" if kind in _REVOLUTE_UNBOUNDED else
                               "prismatic" if kind in _PRISMATIC else "helical")
        return [JointStep(step_kind, identity, axis, pitch, idx_q, jmodel.nq, idx_v, 1)]
    if kind in _SIMPLE:
        return [JointStep(_SIMPLE[kind], identity, zero, 0.0, idx_q, jmodel.nq, idx_v,
                          jmodel.nv)]
    if kind == "JointModelSphericalZYX":
        # Pinocchio: R = Rz(q0) Ry(q1) Rx(q2), v = Euler-angle rates.
        return [JointStep("revolute", identity, _UNIT[k], 0.0, idx_q + i, 1, idx_v + i, 1)
                for i, k in enumerate((2, 1, 0))]
    if kind == "JointModelUniversal":
        ext = jmodel.extract()
        return [JointStep("revolute", identity, np.asarray(ax, dtype=float), 0.0,
                          idx_q + i, 1, idx_v + i, 1)
                for i, ax in enumerate((ext.axis1, ext.axis2))]
    if kind == "JointModelComposite":
        ext = jmodel.extract()
        steps: list[JointStep] = []
        oq, ov = idx_q, idx_v
        for sub, placement in zip(ext.joints, ext.jointPlacements, strict=True):
            sub_steps = _decompose(model, sub, name, oq, ov)
            s0 = sub_steps[0]
            sub_steps[0] = JointStep(s0.kind, placement * s0.placement, s0.axis, s0.pitch,
                                     s0.idx_q, s0.nq, s0.idx_v, s0.nv)
            steps.extend(sub_steps)
            oq, ov = oq + sub.nq, ov + sub.nv
        return steps
    raise UnsupportedJointError(
        f"joint {name!r} has type {kind}, which predyn.dynamics does not implement "
        f"(supported: {', '.join(sorted(s.removeprefix('JointModel') for s in SUPPORTED_JOINTS))})")


def _single_dof_axis(model: pin.Model, jmodel: pin.JointModel,
                     kind: str) -> tuple[np.ndarray, float]:
    """Axis (unit, joint frame) and pitch of a 1-DOF joint, read from Pinocchio's own S."""
    if kind in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned",
                "JointModelHelicalUnaligned"):
        ext = jmodel.extract()
        axis = np.asarray(ext.axis, dtype=float)
        pitch = float(ext.pitch) if kind in _HELICAL else 0.0
        return axis, pitch
    if kind == "JointModelRevoluteUnboundedUnaligned":
        # No axis accessor in the bindings: S at any configuration carries it.
        jdata = jmodel.createData()
        jmodel.calc(jdata, pin.neutral(model))
        return np.asarray(jdata.S, dtype=float).reshape(6)[3:].copy(), 0.0
    axis = _UNIT["XYZ".index(kind[-1])].copy()
    pitch = float(jmodel.extract().pitch) if kind in _HELICAL else 0.0
    return axis, pitch
