"""Minimum time, paper eq. 19."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import casadi as ca

from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class MinimumTime(PerformanceMeasure):
    """J = T (s), the final time, which must then be free (``Horizon.free``)."""

    name = "min-time"
    needs_free_time = True

    class Config(MeasureConfig):
        """``{kind: min-time}`` (the horizon must be ``free: true``)."""

        kind: Literal["min-time"]

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        return traj.final_time

    def nominal(self, traj: SymbolicTrajectory) -> float:
        return traj.final_time_guess
