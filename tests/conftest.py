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
