"""Skeletons: Pinocchio models from URDF, and the generator of the 55-DOF digital human."""

from predyn.skeleton.skeleton import RootJoint, Skeleton

__all__ = ["RootJoint", "Skeleton"]
