"""Frame placements, velocities, Jacobians and the centre of mass equal Pinocchio's."""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from predyn.dynamics import (
    center_of_mass,
    center_of_mass_velocity,
    frame_jacobian,
    frame_placement,
    frame_velocity,
)
from predyn.dynamics.reference_models import joint_zoo_model
from predyn.errors import ModelError
from tests.conftest import example_robot_model, human55_model

N_STATES = 20
REFERENCES = {
    "local": pin.ReferenceFrame.LOCAL,
    "world": pin.ReferenceFrame.WORLD,
    "local_world_aligned": pin.ReferenceFrame.LOCAL_WORLD_ALIGNED,
}


MODELS = {
    "sample_humanoid": pin.buildSampleModelHumanoidRandom,
    "talos_free_flyer": lambda: example_robot_model("talos_data/robots/talos_reduced.urdf"),
    "joint_zoo": joint_zoo_model,
    "human55": human55_model,
}


@cache
def _model(name: str) -> pin.Model:
    return MODELS[name]()


def _frames(model: pin.Model) -> list[int]:
    """The universe, a few frames spread over the tree, and the last one."""
    picks = np.linspace(1, model.nframes - 1, 6).round().astype(int)
    return sorted({0, *picks.tolist()})


def _states(model: pin.Model, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(N_STATES):
        yield (pin.integrate(model, pin.neutral(model), rng.normal(size=model.nv)),
               rng.normal(size=model.nv))


def _close(ours, ref, tol: float = 1e-9) -> None:
    ours = np.array(ca.densify(ca.DM(ours)))
    ref = np.asarray(ref)
    err = float(np.abs(ours.reshape(ref.shape) - ref).max())
    assert err < tol * max(1.0, float(np.abs(ref).max())), f"max error {err:.3e}"


@pytest.mark.parametrize("name", list(MODELS))
def test_frames_match_pinocchio(name):
    model = _model(name)
    data = model.createData()
    fids = _frames(model)
    placement = {f: frame_placement(model, f) for f in fids}
    velocity = {(f, r): frame_velocity(model, f, r) for f in fids for r in REFERENCES}
    jacobian = {(f, r): frame_jacobian(model, f, r) for f in fids for r in REFERENCES}
    for q, v in _states(model, 11):
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        for f in fids:
            p, R = placement[f](q)
            _close(p, data.oMf[f].translation)
            _close(R, data.oMf[f].rotation)
            for r, rf in REFERENCES.items():
                lin, ang = velocity[f, r](q, v)
                ref = pin.getFrameVelocity(model, data, f, rf)
                _close(lin, ref.linear)
                _close(ang, ref.angular)
        for f in fids:
            for r, rf in REFERENCES.items():
                _close(jacobian[f, r](q), pin.computeFrameJacobian(model, data, q, f, rf))


@pytest.mark.parametrize("name", list(MODELS))
def test_center_of_mass_matches_pinocchio(name):
    model = _model(name)
    data = model.createData()
    com, vcom = center_of_mass(model), center_of_mass_velocity(model)
    for q, v in _states(model, 12):
        pin.centerOfMass(model, data, q, v)
        _close(com(q), data.com[0])
        _close(vcom(q, v), data.vcom[0])


def test_frames_by_name_and_reference_enum():
    model = _model("talos_free_flyer")
    name = model.frames[model.nframes - 1].name
    by_name = frame_jacobian(model, name, pin.ReferenceFrame.LOCAL)
    by_id = frame_jacobian(model, model.nframes - 1, "local")
    q = pin.neutral(model)
    _close(by_name(q), np.array(by_id(q)))
    assert frame_placement(model, name).name_out() == ["p", "R"]
    assert frame_velocity(model, name).name_out() == ["linear", "angular"]


def test_unknown_frames_are_named_in_the_error():
    model = _model("sample_humanoid")
    with pytest.raises(ModelError, match="'left_big_toe'"):
        frame_placement(model, "left_big_toe")
    with pytest.raises(ModelError, match="frame id 9999"):
        frame_velocity(model, 9999)
    with pytest.raises(ValueError, match="reference"):
        frame_jacobian(model, 0, "body")


def test_frame_positions_of_many_frames_match_pinocchio() -> None:
    from predyn.dynamics.kinematics import frame_positions

    model = human55_model()
    names = [f.name for f in model.frames if f.name.endswith(("heel", "toe", "met1", "met5"))]
    assert len(names) >= 8
    f = frame_positions(model, names)
    data = model.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = pin.randomConfiguration(model) if model.nq != model.nv else rng.uniform(
            -0.5, 0.5, model.nq)
        pin.framesForwardKinematics(model, data, q)
        want = np.column_stack([data.oMf[model.getFrameId(n)].translation for n in names])
        np.testing.assert_allclose(np.asarray(f(q)), want, atol=1e-12)
    with pytest.raises(ModelError):
        frame_positions(model, ["no_such_frame"])
