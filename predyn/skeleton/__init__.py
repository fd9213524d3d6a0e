"""Skeletons: Pinocchio models from URDF, and the generator of the 55-DOF digital human."""

from predyn.skeleton.human55 import (
    CONTACT_FRAMES,
    HUMAN55_DOF_GROUPS,
    UNACTUATED_DOFS,
    DofSpec,
    build_human55,
    build_sagittal,
    human55_dofs,
    write_human55,
    write_sagittal,
)
from predyn.skeleton.skeleton import RootJoint, Skeleton, twin_name

__all__ = [
    "CONTACT_FRAMES",
    "HUMAN55_DOF_GROUPS",
    "UNACTUATED_DOFS",
    "DofSpec",
    "RootJoint",
    "Skeleton",
    "build_human55",
    "twin_name",
    "build_sagittal",
    "human55_dofs",
    "write_human55",
    "write_sagittal",
]
