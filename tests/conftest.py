"""Shared fixtures: paths of the repository and the pendulum problem of the paper."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
CONFIGS = ROOT / "configs"


@pytest.fixture(scope="session")
def pendulum():
    from predyn.skeleton import Skeleton

    return Skeleton.from_urdf(MODELS / "pendulum.urdf")


@pytest.fixture(scope="session")
def true_motion(pendulum):
    """Forward dynamics of the paper: tau = 0.1 sin 5t from rest at q = 0, over 1.79 s."""
    from predyn.simulation import simulate, sine_torque

    return simulate(pendulum, sine_torque(0.1, 5.0), [0.0], [0.0], 1.79)


def example_robot_model(relative: str):
    """A free-flyer pin.Model of an example-robot-data URDF; skips when the data is missing."""
    import pinocchio as pin

    from predyn.dynamics.reference_models import example_robot_urdf

    try:
        path = example_robot_urdf(relative)
    except FileNotFoundError as exc:
        pytest.skip(str(exc))
    return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())


def human55_model():
    """The committed 55-DOF human as a pin.Model."""
    import pinocchio as pin

    return pin.buildModelFromUrdf(str(MODELS / "human55.urdf"))


def with_gravity(skeleton, gravity):  # noqa: ANN001, ANN201
    """A copy of ``skeleton`` whose model has the gravity vector ``gravity`` (m/s^2).

    Tests of quantities derived from g change g this way and check the quantity follows.
    """
    import numpy as np
    import pinocchio as pin

    from predyn.skeleton import Skeleton

    model = pin.Model(skeleton.model)
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    return Skeleton(model=model, visual_model=skeleton.visual_model, path=skeleton.path,
                    root=skeleton.root)
