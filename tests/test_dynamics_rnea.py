"""predyn.dynamics.inverse_dynamics equals pin.rnea, and its Jacobians Pinocchio's derivatives.

Models: Pinocchio's random sample humanoid (free-flyer), example-robot-data's human and
talos_reduced with a free-flyer root, a zoo of every supported joint type built in code, and
models/human55.urdf. Each at 20 random states with random external forces.
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from predyn.dynamics import inverse_dynamics, inverse_dynamics_derivatives
from predyn.dynamics.backend import pinocchio_casadi_available, resolve_backend
from predyn.dynamics.reference_models import joint_zoo_model
from predyn.errors import ModelError, UnsupportedJointError
from tests.conftest import example_robot_model, human55_model

N_STATES = 20
#: Joints whose motion subspace depends on q: pin.computeRNEADerivatives (4.1.0) leaves out
#: dS/dq for them, so their columns are checked against finite differences of pin.rnea.
VARYING_S = ("JointModelSphericalZYX", "JointModelUniversal", "JointModelComposite")


MODELS = {
    "sample_humanoid": pin.buildSampleModelHumanoidRandom,
    "human_free_flyer": lambda: example_robot_model("human_description/robots/human.urdf"),
    "talos_free_flyer": lambda: example_robot_model("talos_data/robots/talos_reduced.urdf"),
    "joint_zoo": joint_zoo_model,
    "human55": human55_model,
}


@cache
def _model(name: str) -> pin.Model:
    return MODELS[name]()


@cache
def _functions(name: str) -> tuple[ca.Function, ca.Function]:
    f = inverse_dynamics(_model(name), with_fext=True, backend="predyn")
    return f, f.jacobian()


def random_state(model: pin.Model, rng: np.random.Generator):
    """q on the configuration manifold, v, a, and one random wrench per joint."""
    q = pin.integrate(model, pin.neutral(model), rng.normal(size=model.nv))
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    fext = rng.normal(size=(6, model.njoints - 1))
    forces = [pin.Force.Zero()] + [pin.Force(fext[:, j]) for j in range(model.njoints - 1)]
    return q, v, a, fext, forces


def _dense(x) -> np.ndarray:
    return np.array(ca.densify(x))


def _close(ours: np.ndarray, ref: np.ndarray, rtol: float = 1e-9) -> None:
    scale = max(1.0, float(np.abs(ref).max()))
    err = float(np.abs(np.asarray(ours).reshape(ref.shape) - ref).max())
    assert err < rtol * scale, f"max error {err:.3e} (scale {scale:.3e})"


@pytest.mark.parametrize("name", list(MODELS))
def test_tau_matches_pinocchio_rnea(name):
    model = _model(name)
    f, _ = _functions(name)
    data = model.createData()
    rng = np.random.default_rng(1)
    for _ in range(N_STATES):
        q, v, a, fext, forces = random_state(model, rng)
        _close(_dense(f(q, v, a, fext)).ravel(), pin.rnea(model, data, q, v, a, forces))


@pytest.mark.parametrize("name", list(MODELS))
def test_jacobians_match_pinocchio_derivatives(name):
    """f.jacobian() (the analytical one) against pin.computeRNEADerivatives.

    tau's q-Jacobian is w.r.t. the coordinates (a quaternion has 4); Pinocchio's is w.r.t. the
    tangent space: ``dtau/dq_tangent = dtau/dq_coords @ tangentMap(q)`` exactly, since
    ``d integrate(q, dv)/d dv = tangentMap(q)``. The fext block is ``-J_i^T`` (the body
    Jacobian of joint i in its frame).
    """
    model = _model(name)
    _, J = _functions(name)
    data = model.createData()
    rng = np.random.default_rng(2)
    varying = [k for j in range(1, model.njoints) if model.joints[j].shortname() in VARYING_S
               for k in range(model.idx_vs[j], model.idx_vs[j] + model.nvs[j])]
    plain = [k for k in range(model.nv) if k not in varying]
    for _ in range(N_STATES):
        q, v, a, fext, forces = random_state(model, rng)
        dq, dv, da = (x.copy() for x in
                      pin.computeRNEADerivatives(model, data, q, v, a, forces))
        jq, jv, ja, jf = (_dense(x) for x in J(q, v, a, fext, 0))
        tangent_q = jq @ pin.tangentMap(model, q)
        _close(tangent_q[:, plain], dq[:, plain])
        _close(jv[:, plain], dv[:, plain])
        _close(ja, da)
        pin.computeJointJacobians(model, data, q)
        for j in range(1, model.njoints):
            Jj = pin.getJointJacobian(model, data, j, pin.ReferenceFrame.LOCAL)
            _close(jf[:, 6 * (j - 1):6 * j], -Jj.T)
    if varying:
        _check_varying_columns_by_differences(model, J, varying, rng)


def _check_varying_columns_by_differences(model, J, columns, rng):
    """Central differences of pin.rnea (error ~1e-9 relative at h = 1e-5)."""
    data = model.createData()
    q, v, a, fext, forces = random_state(model, rng)
    jq, jv = (_dense(x) for x in J(q, v, a, fext, 0)[:2])
    tangent_q = jq @ pin.tangentMap(model, q)
    h = 1e-5
    for k in columns:
        e = np.zeros(model.nv)
        e[k] = h
        dq_fd = (pin.rnea(model, data, pin.integrate(model, q, e), v, a, forces)
                 - pin.rnea(model, data, pin.integrate(model, q, -e), v, a, forces)) / (2 * h)
        dv_fd = (pin.rnea(model, data, q, v + e, a, forces)
                 - pin.rnea(model, data, q, v - e, a, forces)) / (2 * h)
        _close(tangent_q[:, k], dq_fd, rtol=1e-6)
        _close(jv[:, k], dv_fd, rtol=1e-6)


@pytest.mark.parametrize("name", ["sample_humanoid", "joint_zoo"])
def test_casadi_ad_jacobian_equals_analytic(name):
    """jacobian="ad" (CasADi's AD of the RNEA graph) and the analytical Jacobian agree."""
    model = _model(name)
    f_ad = inverse_dynamics(model, with_fext=True, jacobian="ad", backend="predyn")
    J_ad = f_ad.jacobian()
    _, J = _functions(name)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q, v, a, fext, _ = random_state(model, rng)
        for ours, ad in zip(J(q, v, a, fext, 0), J_ad(q, v, a, fext, 0), strict=True):
            _close(_dense(ours), _dense(ad))


def test_jacobian_through_an_mx_call():
    """An MX graph calling tau differentiates through the analytical Jacobian, exactly."""
    model = _model("sample_humanoid")
    f = inverse_dynamics(model, backend="predyn")
    Q, V, A = ca.MX.sym("q", model.nq), ca.MX.sym("v", model.nv), ca.MX.sym("a", model.nv)
    tau = f(Q, V, A)
    g = ca.Function("g", [Q, V, A], [ca.jacobian(tau, V), ca.jacobian(tau, A),
                                     ca.gradient(ca.sumsqr(tau), A)])
    data = model.createData()
    rng = np.random.default_rng(4)
    for _ in range(5):
        q, v, a, _, _ = random_state(model, rng)
        dq, dv, da = (x.copy() for x in pin.computeRNEADerivatives(model, data, q, v, a))
        jv, ja, grad = (_dense(x) for x in g(q, v, a))
        _close(jv, dv)
        _close(ja, da)
        _close(grad.ravel(), 2 * da.T @ pin.rnea(model, data, q, v, a))


@pytest.mark.parametrize("name", ["talos_free_flyer", "joint_zoo"])
def test_derivatives_function_is_pinocchios(name):
    model = _model(name)
    D = inverse_dynamics_derivatives(model, with_fext=True)
    assert D.name_out() == ["dtau_dq", "dtau_dv", "dtau_da", "dtau_dfext"]
    data = model.createData()
    rng = np.random.default_rng(5)
    plain = [k for j in range(1, model.njoints) if model.joints[j].shortname() not in VARYING_S
             for k in range(model.idx_vs[j], model.idx_vs[j] + model.nvs[j])]
    for _ in range(5):
        q, v, a, fext, forces = random_state(model, rng)
        ref = [x.copy() for x in pin.computeRNEADerivatives(model, data, q, v, a, forces)]
        ours = [_dense(x) for x in D(q, v, a, fext)[:3]]
        for o, r in zip(ours, ref, strict=True):
            _close(o[:, plain], r[:, plain])


def test_signature_and_no_fext():
    model = _model("talos_free_flyer")
    f = inverse_dynamics(model, backend="predyn")
    assert f.name() == "inverse_dynamics"
    assert f.name_in() == ["q", "v", "a"] and f.name_out() == ["tau"]
    assert f.size_in(0) == (model.nq, 1) and f.size_out(0) == (model.nv, 1)
    fx, _ = _functions("talos_free_flyer")
    assert fx.name_in() == ["q", "v", "a", "fext"]
    assert fx.size_in(3) == (6, model.njoints - 1)
    data = model.createData()
    rng = np.random.default_rng(6)
    for _ in range(3):
        q, v, a, _, _ = random_state(model, rng)
        _close(_dense(f(q, v, a)).ravel(), pin.rnea(model, data, q, v, a))


def test_armature_is_added_like_pinocchio():
    model = pin.Model(_model("joint_zoo"))
    model.armature = np.linspace(0.1, 1.0, model.nv)
    f = inverse_dynamics(model, backend="predyn")
    J = f.jacobian()
    data = model.createData()
    rng = np.random.default_rng(7)
    for _ in range(3):
        q, v, a, _, _ = random_state(model, rng)
        _close(_dense(f(q, v, a)).ravel(), pin.rnea(model, data, q, v, a))
        dq, dv, da = pin.computeRNEADerivatives(model, data, q, v, a)  # M + diag(armature)
        _close(_dense(J(q, v, a, 0)[2]), da)


def test_a_model_s_function_is_built_once_per_content():
    """The same model content (and options) gives the same Function; a model that differs
    (an armature changed in place) and other options give their own, right for that model."""
    model = pin.Model(_model("joint_zoo"))
    f = inverse_dynamics(model, backend="predyn")
    assert inverse_dynamics(pin.Model(model), backend="predyn") is f
    assert inverse_dynamics(model, jacobian="ad", backend="predyn") is not f
    model.armature = np.linspace(0.1, 1.0, model.nv)
    g = inverse_dynamics(model, backend="predyn")
    assert g is not f
    q, v, a, _, _ = random_state(model, np.random.default_rng(3))
    _close(_dense(g(q, v, a)).ravel(), pin.rnea(model, model.createData(), q, v, a))


def test_graph_is_small():
    """The structure folds: talos' tau stays near 150 operations per DOF, and the analytical
    Jacobian is several times smaller than CasADi's AD of the same graph."""
    model = _model("talos_free_flyer")
    f = inverse_dynamics(model, backend="predyn")
    assert f.n_instructions() < 160 * model.nv
    ad = inverse_dynamics(model, jacobian="ad", backend="predyn").jacobian()
    assert f.jacobian().n_instructions() < 0.7 * ad.n_instructions()


def test_unsupported_joint_is_refused_by_name():
    model = pin.Model()
    jid = model.addJoint(0, pin.JointModelEllipsoid(0.1, 0.2, 0.3), pin.SE3.Identity(),
                         "scapula_glide")
    model.appendBodyToJoint(jid, pin.Inertia.Random(), pin.SE3.Identity())
    with pytest.raises(UnsupportedJointError, match="'scapula_glide'.*JointModelEllipsoid"):
        inverse_dynamics(model, backend="predyn")
    assert issubclass(UnsupportedJointError, ModelError)


def test_backend_switch():
    assert resolve_backend("predyn") == "predyn"
    assert resolve_backend("auto") == ("pinocchio" if pinocchio_casadi_available()
                                       else "predyn")
    with pytest.raises(ValueError, match="backend"):
        resolve_backend("eigen")
    with pytest.raises(ValueError, match="jacobian"):
        inverse_dynamics(_model("sample_humanoid"), jacobian="fd", backend="predyn")
    if pinocchio_casadi_available():
        f = inverse_dynamics(_model("sample_humanoid"), backend="pinocchio")
        assert f.name_in() == ["q", "v", "a"]
    else:
        with pytest.raises(ModelError, match="pinocchio.casadi"):
            inverse_dynamics(_model("sample_humanoid"), backend="pinocchio")
