"""Third-party models that the dynamics is checked against (tests and benchmarks).

``example-robot-data`` 6.x on PyPI ships only data, installed under the cmeel prefix
(``<site-packages>/cmeel.prefix/share/example-robot-data/robots``); conda and ROS put the same
tree under ``<prefix>/share/example-robot-data/robots``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pinocchio as pin

_RELATIVE = Path("share") / "example-robot-data" / "robots"


def example_robot_data_dir() -> Path | None:
    """The ``robots`` folder of example-robot-data, or None when it is not installed."""
    candidates = [Path(p) / "cmeel.prefix" for p in sys.path if p]
    candidates += [Path(sys.prefix), Path(sys.base_prefix)]
    try:
        import cmeel  # the cmeel runtime knows its prefix: next to its own package

        candidates.insert(0, Path(cmeel.__file__).resolve().parents[1] / "cmeel.prefix")
    except ImportError:
        pass
    for base in candidates:
        robots = base / _RELATIVE
        if robots.is_dir():
            return robots
    return None


def example_robot_urdf(relative: str) -> Path:
    """Path of a URDF inside example-robot-data, e.g. ``talos_data/robots/talos_reduced.urdf``.

    Raises FileNotFoundError, saying why, when the package or the file is missing.
    """
    robots = example_robot_data_dir()
    if robots is None:
        raise FileNotFoundError("example-robot-data is not installed (pip install "
                                "example-robot-data)")
    path = robots / relative
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {relative} (looked in {robots})")
    return path


def load_example_robot(relative: str, free_flyer: bool = True) -> pin.Model:
    """A Pinocchio model of an example-robot-data URDF, with a free-flyer root by default."""
    path = str(example_robot_urdf(relative))
    if free_flyer:
        return pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    return pin.buildModelFromUrdf(path)


def joint_zoo_model(seed: int = 0) -> pin.Model:
    """A fixed-base tree with every joint type predyn implements, at random placements.

    Prismatic and revolute joints along unaligned axes, a spherical joint, unbounded
    (cos, sin) joints, helical joints, planar, translation, SphericalZYX, universal and
    composite joints, and a free-flyer in the middle of a chain (so that its parent moves).
    Every body has a random mass (kg), centre of mass and positive-definite inertia, and
    carries an operational frame ``<joint>_tip`` at a random placement.
    """
    rng = np.random.default_rng(seed)

    def unit() -> np.ndarray:
        x = rng.normal(size=3)
        return x / np.linalg.norm(x)

    def placement() -> pin.SE3:
        return pin.SE3(pin.exp3(rng.normal(size=3)), 0.3 * rng.normal(size=3))

    def inertia() -> pin.Inertia:
        A = rng.normal(size=(3, 3))
        return pin.Inertia(float(rng.uniform(0.5, 3.0)), 0.2 * rng.normal(size=3),
                           0.05 * (A @ A.T + 0.1 * np.eye(3)))

    model = pin.Model()
    model.name = "joint_zoo"

    def add(parent: int, joint: pin.JointModel, name: str) -> int:
        jid = model.addJoint(parent, joint, placement(), name)
        model.appendBodyToJoint(jid, inertia(), pin.SE3.Identity())
        model.addFrame(pin.Frame(f"{name}_tip", jid, placement(), pin.FrameType.OP_FRAME))
        return jid

    composite = pin.JointModelComposite(pin.JointModelRX())
    composite.addJoint(pin.JointModelPY(), placement())
    composite.addJoint(pin.JointModelRevoluteUnaligned(unit()), placement())

    root = add(0, pin.JointModelPX(), "px")
    j = add(root, pin.JointModelRevoluteUnaligned(unit()), "revolute_unaligned")
    j = add(j, pin.JointModelPrismaticUnaligned(unit()), "prismatic_unaligned")
    j = add(j, pin.JointModelSpherical(), "spherical")
    j = add(j, pin.JointModelRY(), "ry")
    j = add(j, pin.JointModelRUBZ(), "rubz")
    j = add(j, pin.JointModelRevoluteUnboundedUnaligned(), "rub_unaligned")
    j = add(j, pin.JointModelHelicalUnaligned(unit(), 0.2), "helical_unaligned")
    add(j, pin.JointModelHY(-0.1), "hy")
    j = add(root, pin.JointModelPlanar(), "planar")
    j = add(j, pin.JointModelTranslation(), "translation")
    k = add(j, pin.JointModelFreeFlyer(), "free_flyer")
    add(k, pin.JointModelRZ(), "rz_after_free_flyer")
    j = add(j, pin.JointModelSphericalZYX(), "spherical_zyx")
    j = add(j, pin.JointModelUniversal(unit(), unit()), "universal")
    j = add(j, composite, "composite")
    j = add(j, pin.JointModelPZ(), "pz")
    add(j, pin.JointModelRX(), "rx")
    return model
