"""Tasks: what is known about a motion and what it minimizes (paper secs. 3-4).

The registries ``MEASURES``, ``CONSTRAINTS`` and ``FORCE_ELEMENTS`` map a config ``kind`` to
the class that builds the term (``Class.from_config(cfg, BuildContext)``).
"""

from predyn.task.constraints import CONSTRAINTS, BoundaryCondition, Constraint, StateResponse
from predyn.task.context import BuildContext
from predyn.task.force_elements import FORCE_ELEMENTS
from predyn.task.forces import ForceElement
from predyn.task.horizon import Horizon
from predyn.task.measures import (
    MEASURES,
    Constant,
    ExcitationSquare,
    MinimumTime,
    MinMax,
    PerformanceMeasure,
    TorqueSquare,
    WeightedSum,
)
from predyn.task.problem import Bounds, Problem

__all__ = ["CONSTRAINTS", "FORCE_ELEMENTS", "MEASURES", "BoundaryCondition", "Bounds",
           "BuildContext", "Constant", "Constraint", "ExcitationSquare", "ForceElement",
           "Horizon", "MinMax", "MinimumTime", "PerformanceMeasure", "Problem",
           "StateResponse", "TorqueSquare", "WeightedSum"]
