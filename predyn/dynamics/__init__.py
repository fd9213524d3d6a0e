"""Symbolic rigid-body dynamics over a Pinocchio model: inverse dynamics, kinematics, mirror.

Every function returns a ``casadi.Function`` built on SX from the ``pin.Model`` itself, so that
the optimal-control problem gets exact derivatives; the tests prove each one equal to the
corresponding Pinocchio C++ algorithm.
"""

from predyn.dynamics.codegen import compile_function
from predyn.dynamics.kinematics import (
    center_of_mass,
    center_of_mass_velocity,
    frame_jacobian,
    frame_placement,
    frame_velocity,
)
from predyn.dynamics.mirror import MirrorMap, mirror_map
from predyn.dynamics.rnea import inverse_dynamics, inverse_dynamics_derivatives

__all__ = [
    "MirrorMap",
    "center_of_mass",
    "center_of_mass_velocity",
    "compile_function",
    "frame_jacobian",
    "frame_placement",
    "frame_velocity",
    "inverse_dynamics",
    "inverse_dynamics_derivatives",
    "mirror_map",
]
