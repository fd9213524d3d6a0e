r"""Left-right mirror map of a model symmetric about the sagittal (x-z) plane.

World axes: x forward, y left, z up. The reflection ``S = diag(1, -1, 1)`` maps a translation
axis t to ``S t = (tx, -ty, tz)`` and a rotation axis (an axial vector) to
``-S a = (-ax, ay, -az)``. Every velocity DOF i has a twin k: the DOF of the same name with
``left_`` and ``right_`` exchanged (a DOF without a side prefix is its own twin), and

    mirror(x)_k = s_k x_{p_k},     s_k = +1 if axis_k = S* axis_{p_k},
                                   s_k = -1 if axis_k = -S* axis_{p_k}

with the axes taken in world coordinates at the neutral configuration (``S*`` the reflection
of the axis' kind). The same signed permutation maps v, a and tau (N m or N): flexion (axis
along y) keeps its sign; ab/adduction, axial rotation (x, z axes) and lateral translation
flip. Configurations map the same way for joints with q = angle or displacement; a quaternion
(x, y, z, w) maps its vector part like the joint's angular velocity times det(permutation),
and w onto itself; (cos, sin) pairs keep cos and map sin with the DOF's sign.

The map is refused (:class:`ModelError`) unless the model really is symmetric: axes, joint
origins, masses, centres of mass and inertias of twin bodies must be mirror images.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np
import pinocchio as pin

from predyn.dynamics.joints import JointStep, joint_steps
from predyn.errors import ModelError
from predyn.skeleton.skeleton import twin_name

_S = np.diag([1.0, -1.0, 1.0])
_TOL = 1e-6


def dof_names(model: pin.Model) -> list[str]:
    """One name per velocity DOF, as :attr:`predyn.skeleton.Skeleton.dof_names`."""
    names: list[str] = []
    for jid in range(1, model.njoints):
        jname, nv = model.names[jid], model.joints[jid].nv
        names.extend([jname] if nv == 1 else [f"{jname}_{i}" for i in range(nv)])
    return names


@dataclass(frozen=True)
class _Dof:
    kind: str  # "rotation" | "translation"
    axis: np.ndarray  # world, at the neutral configuration


@dataclass(frozen=True)
class MirrorMap:
    """Signed permutations that mirror v/a/tau (``permutation``, ``sign``) and q.

    ``mirror(x)[k] = sign[k] * x[permutation[k]]``; likewise ``q_permutation``/``q_sign`` for
    configurations (identical to the velocity ones when nq == nv).
    """

    names: tuple[str, ...]
    permutation: np.ndarray
    sign: np.ndarray
    q_permutation: np.ndarray
    q_sign: np.ndarray

    @classmethod
    def from_model(cls, source: Any) -> MirrorMap:
        """Build the map of a ``pin.Model`` or a :class:`predyn.skeleton.Skeleton`."""
        model = getattr(source, "model", source)
        if not isinstance(model, pin.Model):
            raise TypeError(f"expected a pinocchio.Model or a Skeleton, got {type(source)!r}")
        return _build(model)

    @property
    def nv(self) -> int:
        return len(self.permutation)

    @property
    def nq(self) -> int:
        return len(self.q_permutation)

    @property
    def matrix(self) -> np.ndarray:
        """The nv x nv signed permutation P with ``mirror_v(x) = P x``."""
        return _matrix(self.permutation, self.sign)

    @property
    def q_matrix(self) -> np.ndarray:
        """The nq x nq signed permutation with ``mirror_q(q) = P_q q``."""
        return _matrix(self.q_permutation, self.q_sign)

    def mirror_v(self, x: Any) -> Any:
        """Mirror velocities, accelerations or torques: numpy (nv,) / (nv, M), or CasADi."""
        return _apply(self.permutation, self.sign, x)

    mirror_a = mirror_v
    mirror_tau = mirror_v

    def mirror_q(self, q: Any) -> Any:
        """Mirror configurations: numpy (nq,) / (nq, M), or CasADi SX/MX/DM (nq x M)."""
        return _apply(self.q_permutation, self.q_sign, q)


def mirror_map(source: Any) -> MirrorMap:
    """:meth:`MirrorMap.from_model` as a function."""
    return MirrorMap.from_model(source)


def _matrix(perm: np.ndarray, sign: np.ndarray) -> np.ndarray:
    P = np.zeros((len(perm), len(perm)))
    P[np.arange(len(perm)), perm] = sign
    return P


def _apply(perm: np.ndarray, sign: np.ndarray, x: Any) -> Any:
    n = len(perm)
    if isinstance(x, ca.SX | ca.MX | ca.DM):
        if x.size1() != n:
            raise ValueError(f"expected {n} rows, got {x.size1()}x{x.size2()}")
        P = ca.DM(ca.Sparsity.triplet(n, n, list(range(n)), [int(p) for p in perm]),
                  [float(s) for s in sign])
        return ca.mtimes(P, x)
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0 or arr.shape[0] != n:
        raise ValueError(f"expected an array with first dimension {n}, got shape {arr.shape}")
    return sign.reshape((n,) + (1,) * (arr.ndim - 1)) * arr[perm]


def _step_kinds(step: JointStep) -> list[str]:
    S = step.motion_subspace
    kinds = []
    for k in range(step.nv):
        lin, ang = np.abs(S[:3, k]).max(), np.abs(S[3:, k]).max()
        if ang > 0 and lin == 0:
            kinds.append("rotation")
        elif lin > 0 and ang == 0:
            kinds.append("translation")
        else:
            raise ModelError(f"mirror map: joint step {step.kind!r} is a screw motion; a "
                             "mirror image turns its pitch around, so it has no twin")
    return kinds


def _build(model: pin.Model) -> MirrorMap:
    names = dof_names(model)
    data = model.createData()
    q0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, q0)
    pin.framesForwardKinematics(model, data, q0)
    dofs: list[_Dof] = []
    steps_of: dict[int, list[JointStep]] = {}
    for jid in range(1, model.njoints):
        steps_of[jid] = joint_steps(model, jid)
        J = pin.getJointJacobian(model, data, jid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        for step in steps_of[jid]:
            for k, kind in enumerate(_step_kinds(step)):
                col = J[:, step.idx_v + k]
                axis = col[3:] if kind == "rotation" else col[:3]
                dofs.append(_Dof(kind, axis / np.linalg.norm(axis)))

    joint_index = {model.names[j]: j for j in range(1, model.njoints)}
    perm = np.full(model.nv, -1)
    sign = np.zeros(model.nv)
    for jid in range(1, model.njoints):
        jname = model.names[jid]
        tname = twin_name(jname)
        if tname not in joint_index:
            raise ModelError(f"mirror map: joint {jname!r} has no twin {tname!r}")
        tid = joint_index[tname]
        _check_bodies(model, data, jid, tid)
        i0, t0 = model.idx_vs[jid], model.idx_vs[tid]
        for i in range(i0, i0 + model.nvs[jid]):
            src = dofs[i]
            image = _S @ src.axis if src.kind == "translation" else -_S @ src.axis
            for k in range(t0, t0 + model.nvs[tid]):
                if dofs[k].kind != src.kind:
                    continue
                for s in (1.0, -1.0):
                    if np.allclose(dofs[k].axis, s * image, atol=_TOL):
                        # mirror(x)[k] = s * x[i]
                        perm[k], sign[k] = i, s
                        break
                else:
                    continue
                break
            else:
                raise ModelError(
                    f"mirror map: the model is not symmetric about the x-z plane: DOF "
                    f"{names[i]!r} ({src.kind} axis {np.round(src.axis, 6).tolist()} at q=0) "
                    f"has no mirror image among the DOF of {tname!r}")
    if np.any(perm < 0) or len(set(perm.tolist())) != model.nv:
        raise ModelError("mirror map: the twin DOF do not form a permutation")
    q_perm, q_sign = _configuration_map(model, steps_of, perm, sign)
    return MirrorMap(tuple(names), perm, sign, q_perm, q_sign)


def _check_bodies(model: pin.Model, data: pin.Data, jid: int, tid: int) -> None:
    """Joint origins, masses, centres of mass and inertias of twins must be mirror images."""
    a, b = data.oMi[jid], data.oMi[tid]
    ia, ib = model.inertias[jid], model.inertias[tid]
    scale = max(1.0, float(np.abs(a.translation).max()))
    checks = [
        ("joint origin", _S @ a.translation, b.translation, scale),
        ("mass", np.array([ia.mass]), np.array([ib.mass]), max(1.0, ia.mass)),
        ("centre of mass", _S @ a.act(ia.lever), b.act(ib.lever), scale),
        ("inertia", _S @ a.rotation @ ia.inertia @ a.rotation.T @ _S,
         b.rotation @ ib.inertia @ b.rotation.T, max(1.0, float(np.abs(ia.inertia).max()))),
    ]
    for what, mirrored, twin, s in checks:
        if not np.allclose(mirrored, twin, atol=_TOL * s):
            raise ModelError(
                f"mirror map: the model is not symmetric about the x-z plane: the {what} of "
                f"{model.names[jid]!r} mirrored is {np.round(mirrored, 6).ravel().tolist()}, "
                f"that of {model.names[tid]!r} is {np.round(twin, 6).ravel().tolist()}")


def _configuration_map(model: pin.Model, steps_of: dict[int, list[JointStep]],
                       perm: np.ndarray, sign: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    q_perm = np.full(model.nq, -1)
    q_sign = np.zeros(model.nq)
    # Each DOF k of the image reads DOF perm[k]: translate that into q entries per step kind.
    step_at_v = {s.idx_v + k: s for steps in steps_of.values() for s in steps
                 for k in range(s.nv)}
    done: set[int] = set()
    for k in range(model.nv):
        dst = step_at_v[k]
        if dst.idx_v in done:
            continue
        done.add(dst.idx_v)
        src = step_at_v[int(perm[dst.idx_v])]
        if dst.kind != src.kind or dst.nv != src.nv:
            raise ModelError(f"mirror map: twin joint steps differ ({src.kind} vs {dst.kind})")
        local = [int(perm[dst.idx_v + j]) - src.idx_v for j in range(dst.nv)]
        signs = [float(sign[dst.idx_v + j]) for j in range(dst.nv)]
        if dst.nq == dst.nv:  # angle, displacement, translation: q maps like v
            for j in range(dst.nv):
                q_perm[dst.idx_q + j] = src.idx_q + local[j]
                q_sign[dst.idx_q + j] = signs[j]
        elif dst.kind == "revolute_unbounded":  # (cos, sin)
            q_perm[dst.idx_q:dst.idx_q + 2] = [src.idx_q, src.idx_q + 1]
            q_sign[dst.idx_q:dst.idx_q + 2] = [1.0, signs[0]]
        elif dst.kind in ("spherical", "free_flyer"):
            off = 3 if dst.kind == "free_flyer" else 0  # quaternion after the position
            rot = [local[j] - off for j in range(off, off + 3)]
            if sorted(rot) != [0, 1, 2]:
                raise ModelError("mirror map: a rotation DOF of a quaternion joint maps onto "
                                 "a translation")
            Pi = _matrix(np.array(rot), np.array(signs[off:off + 3]))
            det = float(np.round(np.linalg.det(Pi)))
            for j in range(off):  # position: like the linear velocity (local frame)
                q_perm[dst.idx_q + j] = src.idx_q + local[j]
                q_sign[dst.idx_q + j] = signs[j]
            for j in range(3):  # quaternion vector part: det(Pi) Pi u
                q_perm[dst.idx_q + off + j] = src.idx_q + off + rot[j]
                q_sign[dst.idx_q + off + j] = det * signs[off + j]
            q_perm[dst.idx_q + off + 3] = src.idx_q + off + 3  # w
            q_sign[dst.idx_q + off + 3] = 1.0
        else:
            raise ModelError(f"mirror map: joint step {dst.kind!r} is not supported")
    return q_perm, q_sign
