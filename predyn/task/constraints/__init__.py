"""Constraints from the available information (paper sec. 4).

``CONSTRAINTS`` is the registry: config ``kind`` -> constraint class (each with its
``Config`` and ``from_config``); ``tests/test_task_contract.py`` checks every one.
"""

from predyn.task.constraints.base import Constraint, ConstraintConfig
from predyn.task.constraints.boundary_condition import BoundaryCondition
from predyn.task.constraints.state_response import StateResponse

#: Config kind -> constraint (each class's ``Config.kind`` is its key).
CONSTRAINTS: dict[str, type[Constraint]] = {
    "boundary-condition": BoundaryCondition,
    "state-response": StateResponse,
}

__all__ = ["CONSTRAINTS", "BoundaryCondition", "Constraint", "ConstraintConfig",
           "StateResponse"]
