"""State responses: the state known at an interior time t_j (paper sec. 4, eq. 22)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np
from pydantic import Field

from predyn.config.base import Real
from predyn.task.constraints.base import Constraint, KnownStateConfig, impose_state_values

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class StateResponse(Constraint):
    """q(t_j) = q_j and optionally qdot(t_j) = v_j at a time t_j in [0, T] (s).

    t_j need not be a grid point: the transcription's interpolant is evaluated there, so the
    constraint means the same on every mesh. NaN entries leave a DOF free.
    """

    name = "state_response"

    class Config(KnownStateConfig):
        """``{time: 0.76, q: reference}`` (an entry of ``state_responses``; time in s)."""

        kind: Literal["state-response"] = "state-response"
        time: Annotated[Real, Field(ge=0)]

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> StateResponse:
        """q_j, v_j from the config's values (``reference``: the known state at t_j)."""
        return cls(cfg.time, q=context.joint_values(cfg.q, "q", cfg.time, "q"),
                   v=context.joint_values(cfg.v, "v", cfg.time, "v"))

    def __init__(self, time: float, q: object = None, v: object = None):
        self.time = float(time)
        self.q = None if q is None else np.asarray(q, dtype=float).reshape(-1)
        self.v = None if v is None else np.asarray(v, dtype=float).reshape(-1)
        if self.q is None and self.v is None:
            raise ValueError("a state response needs q or v")

    def impose(self, traj: SymbolicTrajectory) -> None:
        q_t, v_t = traj.state_at(self.time)
        impose_state_values(traj, f"state_response_{self.time:g}", [
            ("q", self.q, q_t, traj.q_scale), ("v", self.v, v_t, traj.v_scale)])

    def known_positions(self, final_time: float) -> list[tuple[float, np.ndarray]]:
        return [] if self.q is None else [(self.time, self.q)]
