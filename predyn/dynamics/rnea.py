"""Inverse dynamics tau = ID(q, v, a[, fext]) by the recursive Newton-Euler algorithm, in SX.

For every joint i with parent lambda(i), in the joint frame (Pinocchio's RNEA, Featherstone
Table 5.1 with the linear part first)::

    iXl   = M_J(q_i)^-1 * jointPlacement_i^-1               (constant part kept separate)
    v_i   = iXl v_l + S_i qdot_i                             [m/s, rad/s]
    a_i   = iXl a_l + S_i qddot_i + v_i x (S_i qdot_i)        [m/s^2, rad/s^2], a_0 = -g
    f_i   = I_i a_i + v_i x* (I_i v_i) - fext_i              [N, N m]
    tau_i = S_i^T f_i;   f_l += lXi f_i                       (leaves to root)

Gravity enters as the acceleration -g of the universe (``model.gravity``, m/s^2). The SX graph
is built from the Pinocchio model directly, so it is exactly Pinocchio's model (placements,
inertias, axes) and agrees with ``pin.rnea`` to rounding (~1e-13 relative).

Operation count: each joint motion is applied as its constant placement followed by the
axis-aligned joint rotation (never as one 6x6 matrix), cross products are written out, and
constant zeros fold while the graph is built.
"""

from __future__ import annotations

import hashlib
from typing import Literal

import casadi as ca
import pinocchio as pin

from predyn.built_once import BuiltOnce
from predyn.dynamics.backend import Backend, pinocchio_rnea, resolve_backend
from predyn.dynamics.rnea_derivatives import rnea_derivatives
from predyn.dynamics.spatial import Force, Inertia, Motion, const
from predyn.dynamics.tree import Link, kinematic_tree

FUNCTION_NAME = "inverse_dynamics"

#: inverse-dynamics Functions built in this process, by model content and options: a
#: sweep's or an identification's repeated builds of one model reuse them
_BUILT: BuiltOnce[ca.Function] = BuiltOnce(8)


def rnea_expression(model: pin.Model, q: ca.SX, v: ca.SX, a: ca.SX,
                    fext: ca.SX | None = None, links: list[Link] | None = None) -> ca.SX:
    """tau (nv x 1 SX) of the RNEA at symbolic (q, v, a) and optional fext (6 x njoints-1).

    ``links`` (from :func:`kinematic_tree` at the same q) lets several expressions share one
    set of joint transforms (one sin/cos per joint).
    """
    links = kinematic_tree(model, q) if links is None else links
    g = model.gravity
    vel: dict[int, Motion] = {0: Motion.zero()}
    acc: dict[int, Motion] = {0: Motion(const(-g.linear), const(-g.angular))}
    force: dict[int, Force] = {}

    for link in links:
        vi, ai = vel[link.parent], acc[link.parent]
        for step, P, M in link.stages():
            vi = M.act_inv_motion(P.act_inv_motion(vi))
            ai = M.act_inv_motion(P.act_inv_motion(ai))
            vJ = Motion(*step.joint_velocity(v))
            vi = vi + vJ
            # c_J = 0 for every step (S constant in the step frame), so a = X a_l + S qddot
            # + v x v_J; the frames between the steps of one joint are massless.
            ai = ai + Motion(*step.joint_velocity(a)) + vi.cross(vJ)
        vel[link.joint_id], acc[link.joint_id] = vi, ai
        inertia = Inertia.from_pinocchio(model.inertias[link.joint_id])
        f = inertia.newton_euler(vi, ai)
        if fext is not None:
            col = link.joint_id - 1
            f = f - Force(fext[0:3, col], fext[3:6, col])
        force[link.joint_id] = f

    tau: list[ca.SX | None] = [None] * model.nv
    for link in reversed(links):
        f = force[link.joint_id]
        for step, P, M in reversed(link.stages()):
            t = step.project(f.lin, f.ang)
            for k in range(step.nv):
                tau[step.idx_v + k] = t[k]
            f = P.act_force(M.act_force(f))
        if link.parent > 0:
            force[link.parent] = force[link.parent] + f
    # Rotor inertia of the actuators (Pinocchio adds it in rnea); zeros fold away.
    return ca.vertcat(*tau) + const(model.armature) * a


def inverse_dynamics(model: pin.Model, *, with_fext: bool = False, backend: Backend = "auto",
                     jacobian: Literal["analytic", "ad"] = "analytic") -> ca.Function:
    """``casadi.Function`` tau = ID(q, v, a[, fext]) of a Pinocchio model.

    Inputs ``q`` (nq), ``v`` (nv, m/s or rad/s), ``a`` (nv) and, with ``with_fext``, ``fext``
    (6 x njoints-1: column j-1 is the external wrench (N; N m) on joint j's body, in joint j's
    frame, as ``pin.rnea`` takes it). Output ``tau`` (nv; N m or N), the generalized forces
    that produce ``a``, gravity included.

    ``backend``: ``"predyn"`` builds the graph here; ``"pinocchio"`` uses ``pinocchio.casadi``
    (conda builds only); ``"auto"`` prefers ``pinocchio.casadi`` when it imports.

    ``jacobian``: with ``"analytic"`` (predyn backend) the Function carries the analytical
    derivatives of :mod:`predyn.dynamics.rnea_derivatives` as its Jacobian, used whenever
    CasADi differentiates a *call* of it (MX graphs, ``f.jacobian()``, the ``jac_<name>`` of a
    compiled library): 2-4 times fewer operations than AD of the RNEA. Inlined into SX (an
    expanded NLP), CasADi differentiates the RNEA graph itself; both are exact. ``"ad"``
    leaves CasADi's AD everywhere.

    Unsupported joints raise :class:`predyn.errors.UnsupportedJointError`.

    The Function of a model is built once per process (0.4 s for human55) and reused for
    a model of the same content (Pinocchio's serialization of it) and the same options, so
    that the task's and its derivatives' per-point functions
    (:mod:`predyn.transcription.point_blocks`) are reused too.
    """
    if jacobian not in ("analytic", "ad"):
        raise ValueError(f"jacobian must be 'analytic' or 'ad', got {jacobian!r}")
    chosen = resolve_backend(backend)
    key = (hashlib.sha1(model.saveToString().encode()).hexdigest(), with_fext, chosen, jacobian)
    return _BUILT.get(key, lambda: _build(model, with_fext, chosen, jacobian))


def _build(model: pin.Model, with_fext: bool, chosen: str, jacobian: str) -> ca.Function:
    q = ca.SX.sym("q", model.nq)
    v = ca.SX.sym("v", model.nv)
    a = ca.SX.sym("a", model.nv)
    fext = ca.SX.sym("fext", 6, model.njoints - 1) if with_fext else None
    inputs, names = [q, v, a], ["q", "v", "a"]
    if fext is not None:
        inputs.append(fext)
        names.append("fext")
    if chosen == "pinocchio":
        tau = pinocchio_rnea(model, q, v, a, fext)
        return ca.Function(FUNCTION_NAME, inputs, [tau], names, ["tau"])
    links = kinematic_tree(model, q)
    tau = rnea_expression(model, q, v, a, fext, links=links)
    opts = {}
    if jacobian == "analytic":
        opts = {"custom_jacobian": _analytic_jacobian(model, inputs, names, tau, links),
                "jac_penalty": 0}
    return ca.Function(FUNCTION_NAME, inputs, [tau], names, ["tau"], opts)


def _analytic_jacobian(model: pin.Model, inputs: list[ca.SX], names: list[str], tau: ca.SX,
                       links: list[Link]) -> ca.Function:
    """``jac_inverse_dynamics(q, v, a[, fext], out_tau) -> (jac_tau_q, jac_tau_v, ...)``.

    The q-block is w.r.t. the coordinates: the analytical tangent columns for joints whose q
    is their tangent (angles, displacements), CasADi's AD of this very tau for quaternions and
    (cos, sin) pairs (there the coordinate derivative also sees non-unit perturbations, which
    the tangent space does not).
    """
    q, v, a = inputs[:3]
    fext = inputs[3] if len(inputs) > 3 else None
    d = rnea_derivatives(model, q, v, a, fext, links=links)
    blocks = []
    for step in sorted(d.steps, key=lambda s: s.idx_q):
        if step.nq == step.nv:
            blocks.append(d.dtau_dq[:, step.idx_v:step.idx_v + step.nv])
        else:
            blocks.append(ca.jacobian(tau, q[step.idx_q:step.idx_q + step.nq]))
    outputs = [ca.horzcat(*blocks) if blocks else ca.SX(model.nv, 0), d.dtau_dv, d.dtau_da]
    if fext is not None:
        outputs.append(d.dtau_dfext)
    out_tau = ca.SX.sym("out_tau", ca.Sparsity(model.nv, 1))
    return ca.Function(f"jac_{FUNCTION_NAME}", [*inputs, out_tau], outputs,
                       [*names, "out_tau"], [f"jac_tau_{n}" for n in names])


def inverse_dynamics_derivatives(model: pin.Model, *, with_fext: bool = False) -> ca.Function:
    """``Function(q, v, a[, fext]) -> (dtau_dq, dtau_dv, dtau_da[, dtau_dfext])``.

    Pinocchio's ``computeRNEADerivatives`` convention: dtau_dq (nv x nv) is w.r.t. the tangent
    space (for a free-flyer, the local twist displacement), dtau_da is the mass matrix M(q);
    dtau_dfext is nv x 6(njoints-1), columns ordered like ``vec(fext)``.
    """
    q = ca.SX.sym("q", model.nq)
    v = ca.SX.sym("v", model.nv)
    a = ca.SX.sym("a", model.nv)
    fext = ca.SX.sym("fext", 6, model.njoints - 1) if with_fext else None
    d = rnea_derivatives(model, q, v, a, fext)
    inputs, names = [q, v, a], ["q", "v", "a"]
    outputs, out_names = [d.dtau_dq, d.dtau_dv, d.dtau_da], ["dtau_dq", "dtau_dv", "dtau_da"]
    if fext is not None:
        inputs.append(fext)
        names.append("fext")
        outputs.append(d.dtau_dfext)
        out_names.append("dtau_dfext")
    return ca.Function("inverse_dynamics_derivatives", inputs, outputs, names, out_names)
