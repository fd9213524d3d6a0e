"""Symbolic rigid-body dynamics over a Pinocchio model: inverse dynamics, kinematics, mirror.

Every function returns a ``casadi.Function`` built on SX from the ``pin.Model`` itself, so that
the optimal-control problem gets exact derivatives; the tests prove each one equal to the
corresponding Pinocchio C++ algorithm.
"""

from predyn.dynamics.rnea import inverse_dynamics

__all__ = ["inverse_dynamics"]
