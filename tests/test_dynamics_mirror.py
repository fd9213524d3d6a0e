"""MirrorMap: left-right twins and signs from the axes; tau(mirror(x)) == mirror(tau(x))."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from predyn.dynamics import MirrorMap, inverse_dynamics, mirror_map
from predyn.errors import ModelError
from predyn.skeleton import Skeleton
from tests.conftest import HUMAN55

N_STATES = 20


def _inertial(mass, com, ixx, iyy, izz, ixy=0.0, ixz=0.0, iyz=0.0) -> str:
    return (f'<inertial><origin xyz="{com[0]} {com[1]} {com[2]}"/><mass value="{mass}"/>'
            f'<inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="{ixy}" ixz="{ixz}" '
            f'iyz="{iyz}"/></inertial>')


def _joint(name, kind, parent, child, xyz, axis) -> str:
    limit = '<limit lower="-2" upper="2" effort="100" velocity="10"/>'
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>'
            f'<axis xyz="{axis[0]} {axis[1]} {axis[2]}"/>{limit}</joint>')


def symmetric_urdf(global_chain: bool = True, right_thigh_mass: float = 7.0,
                   right_adduction_axis=(1, 0, 0), right_knee_name="right_knee") -> str:
    """A pelvis (optionally on a 6-DOF tx, ty, tz, rz, rx, ry chain), a 2-DOF lumbar joint
    and two legs with 3-DOF hips and a knee. The right axes are chosen so that some signs
    flip: hip flexion (0 1 0) keeps +1, adduction (1 0 0) gives -1, rotation (0 0 -1) gives
    +1 and the knee (0 -1 0) gives -1."""
    links, joints = ["<link name='ground'/>"], []
    parent = "ground"
    if global_chain:
        chain = [("pelvis_tx", "prismatic", (1, 0, 0)), ("pelvis_ty", "prismatic", (0, 1, 0)),
                 ("pelvis_tz", "prismatic", (0, 0, 1)), ("pelvis_rotation", "revolute", (0, 0, 1)),
                 ("pelvis_list", "revolute", (1, 0, 0)), ("pelvis_tilt", "revolute", (0, 1, 0))]
        for k, (name, kind, axis) in enumerate(chain):
            child = "pelvis" if k == len(chain) - 1 else f"{name}_link"
            if child != "pelvis":
                links.append(f"<link name='{child}'/>")
            joints.append(_joint(name, kind, parent, child,
                                 (0, 0, 0.9) if k == 0 else (0, 0, 0), axis))
            parent = child
    else:
        links = []  # the pelvis is the root link (a free-flyer goes there)
    links.append("<link name='pelvis'>" + _inertial(11.0, (-0.02, 0, 0.05), 0.1, 0.09, 0.08,
                                                   ixz=0.01) + "</link>")
    links.append("<link name='lumbar_link'/>")
    links.append("<link name='trunk'>" + _inertial(30.0, (0.01, 0, 0.25), 1.2, 1.0, 0.4,
                                                  ixz=-0.03) + "</link>")
    joints.append(_joint("lumbar_flexion", "revolute", "pelvis", "lumbar_link", (0, 0, 0.1),
                         (0, 1, 0)))
    joints.append(_joint("lumbar_bending", "revolute", "lumbar_link", "trunk", (0, 0, 0),
                         (1, 0, 0)))
    for side, s in (("left", 1.0), ("right", -1.0)):
        mass = 7.0 if side == "left" else right_thigh_mass
        axes = {"flex": (0, 1, 0), "add": (1, 0, 0), "rot": (0, 0, 1), "knee": (0, 1, 0)}
        if side == "right":
            axes = {"flex": (0, 1, 0), "add": right_adduction_axis, "rot": (0, 0, -1),
                    "knee": (0, -1, 0)}
        links += [f"<link name='{side}_hip_link1'/>", f"<link name='{side}_hip_link2'/>",
                  f"<link name='{side}_thigh'>"
                  + _inertial(mass, (0.01, s * 0.02, -0.2), 0.1, 0.11, 0.02, ixy=s * 0.003,
                              ixz=0.002, iyz=s * 0.004) + "</link>",
                  f"<link name='{side}_shank'>"
                  + _inertial(3.0, (0, s * 0.01, -0.18), 0.04, 0.04, 0.005, iyz=s * 0.001)
                  + "</link>"]
        knee = "left_knee" if side == "left" else right_knee_name
        joints += [
            _joint(f"{side}_hip_flexion", "revolute", "pelvis", f"{side}_hip_link1",
                   (0, s * 0.09, -0.05), axes["flex"]),
            _joint(f"{side}_hip_adduction", "revolute", f"{side}_hip_link1",
                   f"{side}_hip_link2", (0, 0, 0), axes["add"]),
            _joint(f"{side}_hip_rotation", "revolute", f"{side}_hip_link2", f"{side}_thigh",
                   (0, 0, 0), axes["rot"]),
            _joint(knee, "revolute", f"{side}_thigh", f"{side}_shank", (0, s * 0.01, -0.42),
                   axes["knee"]),
        ]
    return "<robot name='mirror_test'>" + "".join(links + joints) + "</robot>"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "mirror_test.urdf"
    path.write_text(text)
    return path


@pytest.fixture
def model(tmp_path) -> pin.Model:
    return pin.buildModelFromUrdf(str(_write(tmp_path, symmetric_urdf())))


def _check_tau_equivariance(model: pin.Model, mirror: MirrorMap, seed: int = 0) -> None:
    f = inverse_dynamics(model)
    rng = np.random.default_rng(seed)
    for _ in range(N_STATES):
        q = pin.integrate(model, pin.neutral(model), rng.normal(size=model.nv))
        v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
        tau = np.array(f(q, v, a)).ravel()
        tau_m = np.array(f(mirror.mirror_q(q), mirror.mirror_v(v), mirror.mirror_a(a))).ravel()
        scale = max(1.0, float(np.abs(tau).max()))
        assert np.abs(tau_m - mirror.mirror_tau(tau)).max() < 1e-9 * scale


def test_twins_and_signs(model):
    m = MirrorMap.from_model(model)
    expected = {"pelvis_tx": ("pelvis_tx", 1), "pelvis_ty": ("pelvis_ty", -1),
                "pelvis_tz": ("pelvis_tz", 1), "pelvis_rotation": ("pelvis_rotation", -1),
                "pelvis_list": ("pelvis_list", -1), "pelvis_tilt": ("pelvis_tilt", 1),
                "lumbar_flexion": ("lumbar_flexion", 1), "lumbar_bending": ("lumbar_bending", -1),
                "right_hip_flexion": ("left_hip_flexion", 1),
                "right_hip_adduction": ("left_hip_adduction", -1),
                "right_hip_rotation": ("left_hip_rotation", 1),
                "right_knee": ("left_knee", -1), "left_knee": ("right_knee", -1)}
    for name, (twin, sign) in expected.items():
        k = m.names.index(name)
        assert m.names[m.permutation[k]] == twin
        assert m.sign[k] == sign
    assert sorted(m.permutation.tolist()) == list(range(model.nv))
    np.testing.assert_array_equal(m.q_permutation, m.permutation)  # nq == nv


def test_tau_commutes_with_the_mirror(model):
    _check_tau_equivariance(model, MirrorMap.from_model(model))


def test_mirror_is_an_involution_and_a_matrix(model):
    m = mirror_map(model)
    x = np.random.default_rng(1).normal(size=(model.nv, 4))
    np.testing.assert_allclose(m.mirror_v(m.mirror_v(x)), x)
    np.testing.assert_allclose(m.matrix @ x, m.mirror_v(x))
    np.testing.assert_allclose(m.mirror_v(x[:, 0]), m.mirror_v(x)[:, 0])
    with pytest.raises(ValueError, match="first dimension"):
        m.mirror_v(np.zeros(model.nv + 1))


def test_symbolic_mirror(model):
    """The same map on SX and MX: tau(mirror(q, v, a)) - mirror(tau(q, v, a)) vanishes."""
    m = MirrorMap.from_model(model)
    f = inverse_dynamics(model)
    rng = np.random.default_rng(2)
    x0 = [rng.normal(size=model.nv) for _ in range(3)]
    for sym in (ca.SX, ca.MX):
        q, v, a = (sym.sym(n, model.nv) for n in "qva")
        gap = f(m.mirror_q(q), m.mirror_v(v), m.mirror_v(a)) - m.mirror_tau(f(q, v, a))
        g = ca.Function("gap", [q, v, a], [gap])
        assert float(ca.mmax(ca.fabs(g(*x0)))) < 1e-9
        assert m.mirror_v(sym.sym("x", model.nv, 3)).shape == (model.nv, 3)


def test_free_flyer_root_is_mirrored(tmp_path):
    path = _write(tmp_path, symmetric_urdf(global_chain=False))
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    m = MirrorMap.from_model(model)
    assert m.nq == model.nq == m.nv + 1
    # (x, y, z) -> (x, -y, z); quaternion (x, y, z, w) -> (-x, y, -z, w); twist likewise.
    np.testing.assert_array_equal(m.q_sign[:7], [1, -1, 1, -1, 1, -1, 1])
    np.testing.assert_array_equal(m.sign[:6], [1, -1, 1, -1, 1, -1])
    _check_tau_equivariance(model, m, seed=3)


def test_skeleton_input(tmp_path):
    skeleton = Skeleton.from_urdf(_write(tmp_path, symmetric_urdf()), visuals=False)
    m = MirrorMap.from_model(skeleton)
    assert list(m.names) == skeleton.dof_names


@pytest.mark.parametrize("kwargs, message", [
    ({"right_thigh_mass": 7.5}, "mass of 'left_hip_rotation'"),
    ({"right_adduction_axis": (0.995, 0, 0.0998)}, "not symmetric"),
    ({"right_knee_name": "right_knee_joint"}, "'left_knee' has no twin 'right_knee'"),
])
def test_asymmetric_models_are_refused(tmp_path, kwargs, message):
    model = pin.buildModelFromUrdf(str(_write(tmp_path, symmetric_urdf(**kwargs))))
    with pytest.raises(ModelError, match=message):
        MirrorMap.from_model(model)


def test_human55():
    if not HUMAN55.is_file():
        pytest.skip(f"{HUMAN55} is missing (it is written by the skeleton work; the test runs "
                    "once it exists)")
    model = pin.buildModelFromUrdf(str(HUMAN55))
    m = MirrorMap.from_model(model)
    k = m.names.index("pelvis_ty")
    assert m.permutation[k] == k and m.sign[k] == -1
    left = m.names.index("left_hip_flexion")
    assert m.names[m.permutation[left]] == "right_hip_flexion"
    assert all(m.names[m.permutation[i]] == n for i, n in enumerate(m.names)
               if not n.startswith(("left_", "right_")))
    _check_tau_equivariance(model, m, seed=4)
