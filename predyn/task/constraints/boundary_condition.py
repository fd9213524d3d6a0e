"""Boundary conditions on the state at t = 0 or t = T (paper sec. 4, "time boundaries")."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

import numpy as np

from predyn.task.constraints.base import Constraint, KnownStateConfig, impose_state_values

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class BoundaryCondition(Constraint):
    """q(t_b) = q_b and/or qdot(t_b) = v_b at t_b = 0 (``at="start"``) or T (``at="end"``).

    Values are in SI units (rad, m, rad/s, m/s); a NaN entry leaves that DOF free.
    """

    name = "boundary_condition"

    class Config(KnownStateConfig):
        """``{at: start, q: [0.0], v: reference}`` (an entry of ``boundary_conditions``)."""

        kind: Literal["boundary-condition"] = "boundary-condition"
        at: Literal["start", "end"]

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> BoundaryCondition:
        """q_b, v_b from the config's values (``reference``: the known state at t_b)."""
        t = 0.0 if cfg.at == "start" else context.final_time
        return cls(cfg.at, q=context.joint_values(cfg.q, "q", t, "q"),
                   v=context.joint_values(cfg.v, "v", t, "v"))

    def __init__(self, at: Literal["start", "end"], q: object = None, v: object = None):
        if at not in ("start", "end"):
            raise ValueError(f"boundary condition 'at' must be 'start' or 'end', got {at!r}")
        self.at = at
        self.q = None if q is None else np.asarray(q, dtype=float).reshape(-1)
        self.v = None if v is None else np.asarray(v, dtype=float).reshape(-1)

    def impose(self, traj: SymbolicTrajectory) -> None:
        k = 0 if self.at == "start" else traj.n_points - 1
        impose_state_values(traj, f"bc_{self.at}", [
            ("q", self.q, traj.q[:, k], traj.q_scale),
            ("v", self.v, traj.v[:, k], traj.v_scale)])

    def known_positions(self, final_time: float) -> list[tuple[float, np.ndarray]]:
        if self.q is None:
            return []
        return [(0.0 if self.at == "start" else final_time, self.q)]
