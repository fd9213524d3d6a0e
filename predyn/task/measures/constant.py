"""Constant measure, paper eq. 20: a feasibility problem (sec. 4.1)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import casadi as ca

from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class Constant(PerformanceMeasure):
    """J = c: any motion that satisfies the constraints is optimal.

    Solving it tests that the constraints are feasible together, and its solution is a
    feasible initial guess for a physical measure ("feasibility first").
    """

    name = "constant"

    class Config(MeasureConfig):
        """``{kind: constant}``."""

        kind: Literal["constant"]

    def __init__(self, value: float = 0.0):
        self.value = float(value)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        return ca.MX(self.value)
