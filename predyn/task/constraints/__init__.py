"""Constraints from the available information (paper sec. 4)."""

from predyn.task.constraints.base import Constraint
from predyn.task.constraints.boundary_condition import BoundaryCondition
from predyn.task.constraints.state_response import StateResponse

__all__ = ["BoundaryCondition", "Constraint", "StateResponse"]
