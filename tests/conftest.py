"""Shared fixtures and helpers: paths of the repository's models and configs, config files
written for a test, a model with another gravity, and the pendulum problem of the paper."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
CONFIGS = ROOT / "configs"
HUMAN55 = MODELS / "human55.urdf"
SAGITTAL = MODELS / "sagittal.urdf"
PENDULUM = MODELS / "pendulum.urdf"
#: the shipped walk configs: the 55-DOF human and the sagittal model
WALK55_CONFIG = CONFIGS / "walk.yaml"
WALK_SAGITTAL_CONFIG = CONFIGS / "walk_sagittal.yaml"
SCRIPTS = ROOT / "scripts"
#: solver settings of the tests' coarse sagittal walks (quiet, a tolerance they all reach)
SMALL_WALK_SOLVER = {"tolerance": 1e-6, "max_iterations": 1500, "progress_every": 0}


def load_script(name: str) -> ModuleType:
    """``scripts/<name>.py`` as a module (its sibling scripts importable while it loads)."""
    sys.path.insert(0, str(SCRIPTS))
    try:
        spec = importlib.util.spec_from_file_location(name, SCRIPTS / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        # (registered first, as importlib's recipe does: a dataclass resolves its
        # annotations through the module it is defined in)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    finally:
        sys.path.remove(str(SCRIPTS))
    return module


def config_data(path: Path) -> dict:
    """A shipped config file's data (YAML), to change for a test."""
    import yaml

    return yaml.safe_load(Path(path).read_text())


def write_config(folder: Path, data: dict, name: str = "walk.yaml") -> Path:
    """``data`` written as the YAML config ``folder/name``."""
    import yaml

    path = Path(folder) / name
    path.write_text(yaml.safe_dump(data))
    return path


def sagittal_walk_data(nodes: int = 12, **changes: object) -> dict:
    """The shipped sagittal walk config on a coarse mesh: the model path made absolute (the
    file is written elsewhere), ``nodes`` intervals and ``changes`` to the top-level keys."""
    data = config_data(WALK_SAGITTAL_CONFIG)
    data["model"] = str(SAGITTAL)
    data["transcription"] = {"nodes": nodes}
    data.update(changes)
    return data


def human55_walk_data(nodes: int = 4, **changes: object) -> dict:
    """The shipped 55-DOF walk config (``configs/walk.yaml``), the model path made absolute,
    on ``nodes`` intervals, with ``changes`` to the top-level keys."""
    data = config_data(WALK55_CONFIG)
    data["model"] = str(HUMAN55)
    data["transcription"] = {"nodes": nodes}
    data.update(changes)
    return data


@pytest.fixture(scope="session")
def pendulum():
    from predyn.skeleton import Skeleton

    return Skeleton.from_urdf(PENDULUM)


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


def imposed_rows(constraint, nq: int, points: int = 7) -> list[tuple]:  # noqa: ANN001
    """(name, rows, lower, upper) of each block a constraint adds to a trajectory of
    ``points`` collocation points of ``nq`` coordinates (the part of SymbolicTrajectory a
    per-point constraint uses)."""
    import casadi as ca

    class Traj:
        n_points = points
        q = ca.MX.sym("q", nq, points)
        rows: list[tuple] = []

        def add_constraint(self, name, expr, *, lower, upper):  # noqa: ANN001, ANN202
            self.rows.append((name, expr.shape[0], lower, upper))

    traj = Traj()
    constraint.impose(traj)
    return traj.rows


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


def unused_free_unknowns(nlp) -> list[int]:  # noqa: ANN001 - an NLP
    """Indices of unknowns that are not fixed by their bounds and enter neither the objective
    nor any constraint: directions of zero curvature, a singular KKT matrix."""
    import casadi as ca
    import numpy as np

    jac = ca.jacobian(nlp.g, nlp.x).sparsity()
    grad = ca.jacobian(nlp.f, nlp.x).sparsity()
    used = np.zeros(nlp.x.shape[0], dtype=bool)
    used[np.asarray(jac.get_col(), dtype=int)] = True
    used[np.asarray(grad.get_col(), dtype=int)] = True
    free = np.asarray(nlp.lbx) < np.asarray(nlp.ubx)
    return np.flatnonzero(free & ~used).tolist()
