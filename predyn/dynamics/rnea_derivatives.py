"""Analytical derivatives of inverse dynamics, in SX (Carpentier & Mansard, RSS 2018).

Pinocchio's ``computeRNEADerivatives`` written over CasADi SX. Everything is in the world
frame, at the world origin, so that a DOF's column is computed once and paired with each
ancestor by a 6-vector dot product (instead of being pushed through every descendant, which is
what automatic differentiation of the RNEA does). Forward pass, per joint i (parent l):

    J_i = oMi S_i,   ov_i = ov_l + J_i qdot_i,   oa_i = oa_l + J_i qddot_i + ov_i x J_i qdot_i
    dV/dq_i = ov_l x J_i,   dA/dq_i = oa_l x J_i + ov_l x dV/dq_i,   dA/dv_i = ov_i x J_i + dV/dq_i
    of_i = oY_i oa_i + ov_i x* oY_i ov_i - oMi fext_i
    dY_i = ov_i x* oY_i - oY_i ov_i x + [oh_i x*]        (oh_i = oY_i ov_i)

(``oa`` includes -g). Backward pass with composite inertias ``Yc``, ``dYc`` and forces:

    dF/da_i = Yc J_i,   dF/dq_i = dYc dV/dq_i + Yc dA/dq_i,   dF/dv_i = dYc J_i + Yc dA/dv_i
    dtau_j/dq_i = dF/da_j . dA/dq_i + (dYc_j^T J_j) . dV/dq_i     (j a descendant of i)
    dtau_i/dq_k = J_i . dF/dq_k  (k in the subtree of i),  and likewise for v;  M_ik = J_i . dF/da_k

then ``dF/dq_i += J_i x* of_i``. The q-derivative is in the tangent space (Pinocchio's
convention; for a free-flyer the local twist); units: N m/rad, N m s/rad, kg m^2 and mixed.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

from predyn.dynamics.joints import JointStep
from predyn.dynamics.spatial import (
    Force,
    Inertia,
    InertiaVariation,
    Motion,
    Transform,
    WorldInertia,
    const,
    zeros3,
)
from predyn.dynamics.tree import Link, kinematic_tree


@dataclass(frozen=True)
class _Node:
    """One elementary step as a joint of its own (massless unless it ends a Pinocchio joint)."""

    step: JointStep
    parent: int  # node index, -1 for the universe
    P: Transform
    M: Transform
    inertia: Inertia | None
    fext_col: int | None


def _nodes(model: pin.Model, links: list[Link]) -> list[_Node]:
    last_node: dict[int, int] = {0: -1}
    nodes: list[_Node] = []
    for link in links:
        parent = last_node[link.parent]
        for k, (step, P, M) in enumerate(link.stages()):
            end = k == len(link.steps) - 1
            pin_inertia = model.inertias[link.joint_id]
            massive = end and (pin_inertia.mass != 0.0 or np.any(pin_inertia.inertia != 0.0))
            nodes.append(_Node(step, parent, P, M,
                               Inertia.from_pinocchio(pin_inertia) if massive else None,
                               link.joint_id - 1 if end else None))
            parent = len(nodes) - 1
        last_node[link.joint_id] = parent
    return nodes


def _scaled(m: Motion, x: ca.SX) -> Motion:
    return Motion(m.lin * x, m.ang * x)


def _sum_forces(a: Force | None, b: Force | None) -> Force | None:
    return b if a is None else a if b is None else a + b


@dataclass
class _Columns:
    """Per-DOF world-frame columns of one node."""

    J: list[Motion]
    dVdq: list[Motion]
    dAdq: list[Motion]
    dAdv: list[Motion]


@dataclass(frozen=True)
class RneaDerivatives:
    """SX results: tangent dtau/dq, dtau/dv, dtau/da = M (nv x nv), dtau/dfext."""

    dtau_dq: ca.SX
    dtau_dv: ca.SX
    dtau_da: ca.SX
    dtau_dfext: ca.SX | None
    steps: list[JointStep]


def rnea_derivatives(model: pin.Model, q: ca.SX, v: ca.SX, a: ca.SX,
                     fext: ca.SX | None = None,
                     links: list[Link] | None = None) -> RneaDerivatives:
    """tau and its partial derivatives at symbolic (q, v, a[, fext]) (see module docstring).

    ``dtau_dfext`` (nv x 6(njoints-1), columns ordered like ``vec(fext)``) is returned when
    fext is given. ``links``: the kinematic tree at the same q, to share its joint transforms.
    """
    nodes = _nodes(model, kinematic_tree(model, q) if links is None else links)
    nv = model.nv
    g = model.gravity
    oM: list[Transform] = []
    ov: list[Motion] = []
    oa: list[Motion] = []
    cols: list[_Columns] = []
    Yc: list[WorldInertia | None] = []
    dYc: list[InertiaVariation | None] = []
    of: list[Force | None] = []
    zero = Motion.zero()
    minus_g = Motion(const(-g.linear), const(-g.angular))

    for node in nodes:
        step = node.step
        if node.parent < 0:
            oM_n = node.P.compose(node.M)
            ov_p, oa_p = zero, minus_g
        else:
            oM_n = oM[node.parent].compose(node.P).compose(node.M)
            ov_p, oa_p = ov[node.parent], oa[node.parent]
        S = step.motion_subspace
        J = [oM_n.act_motion(Motion(const(S[:3, c]), const(S[3:, c]))) for c in range(step.nv)]
        dofs = range(step.idx_v, step.idx_v + step.nv)
        vJ = _scaled(J[0], v[dofs[0]])
        aJ = _scaled(J[0], a[dofs[0]])
        for c in range(1, step.nv):
            vJ = vJ + _scaled(J[c], v[dofs[c]])
            aJ = aJ + _scaled(J[c], a[dofs[c]])
        ov_n = ov_p + vJ
        oa_n = oa_p + aJ + ov_n.cross(vJ)
        dVdq = [ov_p.cross(Jc) for Jc in J]
        dAdq = [oa_p.cross(Jc) + ov_p.cross(d) for Jc, d in zip(J, dVdq, strict=True)]
        dAdv = [ov_n.cross(Jc) + d for Jc, d in zip(J, dVdq, strict=True)]
        cols.append(_Columns(J, dVdq, dAdq, dAdv))
        f: Force | None = None
        Y: WorldInertia | None = None
        dY: InertiaVariation | None = None
        if node.inertia is not None:
            Y = WorldInertia.of_body(oM_n, node.inertia)
            h = Y.apply(ov_n)
            f = Y.apply(oa_n) + ov_n.cross_force(h)
            dY = Y.variation(ov_n, h)
        if fext is not None and node.fext_col is not None:
            fe = oM_n.act_force(Force(fext[0:3, node.fext_col], fext[3:6, node.fext_col]))
            f = Force(-fe.lin, -fe.ang) if f is None else f - fe
        oM.append(oM_n)
        ov.append(ov_n)
        oa.append(oa_n)
        Yc.append(Y)
        dYc.append(dY)
        of.append(f)

    children: list[list[int]] = [[] for _ in nodes]
    for n, node in enumerate(nodes):
        if node.parent >= 0:
            children[node.parent].append(n)

    # Per node, the columns of its whole subtree (own DOF first), for the pairings below:
    # dF/da (6 x K), dF/dq and dF/dv (6 x K, with the J x* f terms), dYc^T J (3 x K).
    sub_dofs: list[list[int]] = [[] for _ in nodes]
    sub_Fa: list[ca.SX] = [ca.SX(6, 0)] * len(nodes)
    sub_Fq: list[ca.SX] = [ca.SX(6, 0)] * len(nodes)
    sub_Fv: list[ca.SX] = [ca.SX(6, 0)] * len(nodes)
    sub_YtJ: list[ca.SX] = [ca.SX(3, 0)] * len(nodes)
    triplets: dict[str, list[tuple[int, list[int], ca.SX]]] = {"q": [], "v": [], "a": []}
    zf = Force.zero().vector()

    for n in reversed(range(len(nodes))):
        step = nodes[n].step
        col = cols[n]
        Y, dY, f = Yc[n], dYc[n], of[n]
        own = list(range(step.idx_v, step.idx_v + step.nv))
        desc = [k for c in children[n] for k in sub_dofs[c]]
        Fa_desc = ca.horzcat(*[sub_Fa[c] for c in children[n]]) if desc else ca.SX(6, 0)
        Fq_desc = ca.horzcat(*[sub_Fq[c] for c in children[n]]) if desc else ca.SX(6, 0)
        Fv_desc = ca.horzcat(*[sub_Fv[c] for c in children[n]]) if desc else ca.SX(6, 0)
        YtJ_desc = ca.horzcat(*[sub_YtJ[c] for c in children[n]]) if desc else ca.SX(3, 0)
        Fa_own, Fq_own, Fv_own, YtJ_own = [], [], [], []
        for c in range(len(own)):
            Jc = col.J[c]
            Fa_own.append(Y.apply(Jc).vector() if Y is not None else zf)
            fq = _sum_forces(Y.apply(col.dAdq[c]) if Y is not None else None,
                             dY.apply(col.dVdq[c]) if dY is not None else None)
            fv = _sum_forces(Y.apply(col.dAdv[c]) if Y is not None else None,
                             dY.apply(Jc) if dY is not None else None)
            Fq_own.append(fq.vector() if fq is not None else zf)
            Fv_own.append(fv.vector() if fv is not None else zf)
            YtJ_own.append(dY.apply_transpose(Jc) if dY is not None else zeros3())
        Fa_all = ca.horzcat(*Fa_own, Fa_desc)
        Fq_all = ca.horzcat(*Fq_own, Fq_desc)
        Fv_all = ca.horzcat(*Fv_own, Fv_desc)
        for c, i in enumerate(own):
            J6 = col.J[c].vector().T
            # this torque w.r.t. the subtree's DOF (own ones included): one row each
            triplets["q"].append((i, own + desc, ca.mtimes(J6, Fq_all)))
            triplets["v"].append((i, own + desc, ca.mtimes(J6, Fv_all)))
            triplets["a"].append((i, own[c:] + desc, ca.mtimes(J6, Fa_all[:, c:])))
            if desc:  # the descendants' torques w.r.t. this DOF: one column each
                q_col = (ca.mtimes(col.dAdq[c].vector().T, Fa_desc)
                         + ca.mtimes(col.dVdq[c].ang.T, YtJ_desc))
                v_col = (ca.mtimes(col.dAdv[c].vector().T, Fa_desc)
                         + ca.mtimes(col.J[c].ang.T, YtJ_desc))
                triplets["q"].append((-1 - i, desc, q_col))
                triplets["v"].append((-1 - i, desc, v_col))
        if f is not None:  # dF/dq seen from the ancestors includes the motion of f itself
            Fq_own = [fq + col.J[c].cross_force(f).vector() for c, fq in enumerate(Fq_own)]
        sub_dofs[n] = own + desc
        sub_Fa[n] = Fa_all
        sub_Fq[n] = ca.horzcat(*Fq_own, Fq_desc)
        sub_Fv[n] = Fv_all
        sub_YtJ[n] = ca.horzcat(*YtJ_own, YtJ_desc)
        p = nodes[n].parent
        if p >= 0:
            if Y is not None:
                Yc[p] = Y if Yc[p] is None else Yc[p] + Y
            if dY is not None:
                dYc[p] = dY if dYc[p] is None else dYc[p] + dY
            of[p] = _sum_forces(of[p], f)

    armature = const(np.asarray(model.armature, dtype=float))
    dtau_da = _assemble(triplets["a"], nv, nv, symmetric=True) + ca.diag(armature)
    dfext = _fext_jacobian(model, nodes, oM, cols) if fext is not None else None
    return RneaDerivatives(_assemble(triplets["q"], nv, nv),
                           _assemble(triplets["v"], nv, nv), ca.sparsify(dtau_da), dfext,
                           [node.step for node in nodes])


def _fext_jacobian(model: pin.Model, nodes: list[_Node], oM: list[Transform],
                   cols: list[_Columns]) -> ca.SX:
    """``dtau_j/dfext_i = -(iMo J_j)^T`` for every DOF j supporting joint i's body."""
    triplets = []
    for n, node in enumerate(nodes):
        if node.fext_col is None:
            continue
        m = n
        while m >= 0:
            step = nodes[m].step
            for c in range(step.nv):
                local = oM[n].act_inv_motion(cols[m].J[c]).vector()
                fcols = list(range(6 * node.fext_col, 6 * node.fext_col + 6))
                triplets.append((step.idx_v + c, fcols, -local.T))
            m = nodes[m].parent
    return _assemble(triplets, model.nv, 6 * (model.njoints - 1))


def _assemble(triplets: list[tuple[int, list[int], ca.SX]], nrow: int, ncol: int,
              symmetric: bool = False) -> ca.SX:
    """Sparse SX from pieces ``(row, cols, 1 x K values)``; ``row < 0`` means the piece is the
    column ``-1 - row`` at rows ``cols``. ``symmetric`` mirrors off-diagonal entries.
    Entries that folded to the constant 0 are dropped from the sparsity.
    """
    rows: list[int] = []
    cols: list[int] = []
    values: list[ca.SX] = []
    for r, idx, vals in triplets:
        flat = ca.vec(vals)
        if r >= 0:
            rows += [r] * len(idx)
            cols += idx
        else:
            rows += idx
            cols += [-1 - r] * len(idx)
        values.append(flat)
        off = [k for k, j in enumerate(idx) if j != r] if symmetric else []
        if off:
            rows += [idx[k] for k in off]
            cols += [r] * len(off)
            values.append(flat[off])
    if not rows:
        return ca.SX(nrow, ncol)
    sp, mapping = ca.Sparsity.triplet(nrow, ncol, rows, cols, False)
    if sp.nnz() != len(rows):
        raise AssertionError("duplicate Jacobian entries")
    allv = ca.vertcat(*values)
    return ca.sparsify(ca.SX(sp, allv[[int(k) for k in mapping]]))
