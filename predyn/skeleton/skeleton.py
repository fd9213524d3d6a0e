"""The skeleton: a Pinocchio model of rigid segments and joints, loaded from a URDF.

Pinocchio is the authority on the model: it parses the URDF, holds inertias and joint placements,
and its C++ algorithms are the references that predyn's symbolic dynamics are tested against.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin

from predyn.cstreams import captured_fd
from predyn.errors import ModelError

RootJoint = Literal["fixed", "free-flyer"]


def twin_name(name: str) -> str:
    """The left-right twin of a joint, link or frame name: ``left_*`` <-> ``right_*``.

    A name without a side prefix (a central DOF) is its own twin.
    """
    if name.startswith("left_"):
        return "right_" + name[len("left_"):]
    if name.startswith("right_"):
        return "left_" + name[len("right_"):]
    return name


@dataclass
class Skeleton:
    """A multibody model with its visual geometry and per-DOF names and limits.

    Attributes:
        model: the Pinocchio kinematic tree (SI units: m, kg, kg m^2).
        visual_model: visual geometry (for playback) or None.
        path: the URDF it was read from, if any.
        root: ``"fixed"`` or ``"free-flyer"`` (a 6-DOF floating root added by Pinocchio).
    """

    model: pin.Model
    visual_model: pin.GeometryModel | None = None
    path: Path | None = None
    root: RootJoint = "fixed"
    _dof_names: list[str] = field(default_factory=list, repr=False)

    @classmethod
    def from_urdf(cls, path: str | Path, root: RootJoint = "fixed",
                  visuals: bool = True) -> Skeleton:
        """Read a URDF. A missing or malformed file raises :class:`ModelError` naming it."""
        path = Path(path)
        try:
            found = path.is_file()
        except (OSError, ValueError) as exc:  # a part over 255 bytes, a loop, a NUL byte
            raise ModelError(f"model file not readable: {getattr(exc, 'strerror', None) or exc}",
                             file=str(path)) from None
        if not found:
            raise ModelError("model file not found", file=str(path))
        if root not in ("fixed", "free-flyer"):
            raise ModelError(f"root must be 'fixed' or 'free-flyer', got {root!r}",
                             file=str(path))
        try:
            # urdfdom prints its reason with C++ source lines to stderr: keep the reason for
            # the one-line error, drop the rest.
            with captured_fd(2) as printed:
                if root == "free-flyer":
                    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
                else:
                    model = pin.buildModelFromUrdf(str(path))
        except Exception as exc:  # Pinocchio raises plain ValueError/RuntimeError
            reason = next((line.removeprefix("Error:").strip() for line in printed
                           if line.startswith("Error:")), None)
            what = reason or str(exc).splitlines()[0]
            raise ModelError(f"cannot parse URDF: {what}", file=str(path)) from None
        visual_model = None
        if visuals:
            try:
                visual_model = pin.buildGeomFromUrdf(
                    model, str(path), pin.GeometryType.VISUAL, package_dirs=[str(path.parent)])
            except Exception:  # meshes that cannot be found only cost the playback its looks
                visual_model = None
        return cls(model=model, visual_model=visual_model, path=path.resolve(), root=root)

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def nv(self) -> int:
        return self.model.nv

    @property
    def is_euclidean(self) -> bool:
        """True when q lives in R^nq with nq == nv (no quaternions, no SO(2) angles)."""
        return self.model.nq == self.model.nv and all(
            j.nq == j.nv for j in self.model.joints[1:])

    @property
    def dof_names(self) -> list[str]:
        """One name per velocity DOF: the joint name, with a suffix for multi-DOF joints."""
        if not self._dof_names:
            names: list[str] = []
            for jid in range(1, self.model.njoints):
                joint, jname = self.model.joints[jid], self.model.names[jid]
                if joint.nv == 1:
                    names.append(jname)
                else:
                    names.extend(f"{jname}_{i}" for i in range(joint.nv))
            self._dof_names = names
        return self._dof_names

    @property
    def translations(self) -> list[str]:
        """Names of the DOF of prismatic joints (m, N); every other DOF rotates (rad, N m)."""
        out: list[str] = []
        for jid in range(1, self.model.njoints):
            j = self.model.joints[jid]
            if j.shortname().startswith(("JointModelP", "JointModelPrismatic")):
                out.extend(self.dof_names[j.idx_v:j.idx_v + j.nv])
        return out

    def dof_index(self, name: str) -> int:
        """Velocity index of a DOF name; raises :class:`ModelError` when the model lacks it."""
        try:
            return self.dof_names.index(name)
        except ValueError:
            raise ModelError(f"model has no joint {name!r}",
                             file=str(self.path) if self.path else None) from None

    @property
    def position_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint-position limits (rad or m), length nq; +-inf where unbounded."""
        lo = np.array(self.model.lowerPositionLimit, dtype=float)
        hi = np.array(self.model.upperPositionLimit, dtype=float)
        # Pinocchio uses +-max float for "no limit" on some joints; treat those as unbounded.
        lo[lo < -1e10] = -np.inf
        hi[hi > 1e10] = np.inf
        return lo, hi

    @property
    def effort_limits(self) -> np.ndarray:
        """Generalized force limits (N m or N), length nv; inf where the URDF gives none."""
        e = np.array(self.model.effortLimit, dtype=float)
        e[(e <= 0) | (e > 1e10)] = np.inf
        return e

    @property
    def velocity_limits(self) -> np.ndarray:
        """Joint speed limits (rad/s or m/s), length nv; inf where the URDF gives none."""
        v = np.array(self.model.velocityLimit, dtype=float)
        v[(v <= 0) | (v > 1e10)] = np.inf
        return v

    @property
    def total_mass(self) -> float:
        """Mass of every segment (kg), carried loads added to the model included."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    @property
    def gravity(self) -> np.ndarray:
        """The model's gravity vector (m/s^2, world frame): Pinocchio's ``model.gravity``.

        The one source of g in predyn: Pinocchio's RNEA uses it, so every weight and every
        scale derived from g agrees with the equations of motion.
        """
        return np.array(self.model.gravity.linear, dtype=float)

    @property
    def gravity_magnitude(self) -> float:
        """|g| (m/s^2)."""
        return float(np.linalg.norm(self.gravity))

    @property
    def body_weight(self) -> float:
        """m |g| (N): the weight of the model as it is (loads added to it included)."""
        return self.total_mass * self.gravity_magnitude

    @property
    def rotational_dofs(self) -> list[int]:
        """Velocity indices of the rotational DOF (rad, N m): all but prismatic joints'."""
        translations = set(self.translations)
        return [i for i, name in enumerate(self.dof_names) if name not in translations]

    @property
    def twin_dofs(self) -> np.ndarray:
        """(nv,) int: for each DOF the index of its left-right twin (itself when central).

        Raises :class:`ModelError` when a ``left_``/``right_`` DOF has no twin.
        """
        names = self.dof_names
        out = np.empty(len(names), dtype=int)
        for i, name in enumerate(names):
            twin = twin_name(name)
            if twin not in names:
                raise ModelError(f"DOF {name!r} has no left-right twin {twin!r}",
                                 file=str(self.path) if self.path else None)
            out[i] = names.index(twin)
        return out
