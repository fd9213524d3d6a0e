"""Effort of first-order torque actuators: the square of their excitations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Annotated, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from predyn.config.base import Real, Weight
from predyn.task.measures.base import MeasureConfig
from predyn.task.measures.torque_square import TorqueSquare

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory

#: Activation time constant of PredSim's torque actuators (s).
DEFAULT_TIME_CONSTANT = 0.035


class ExcitationSquare(TorqueSquare):
    r"""J = \int_0^T \sum_i p_i e_i^2 dt (s), e_i = (tau_i + t_a dtau_i/dt) / tau_max,i.

    Each joint torque is produced by a first-order actuator (PredSim's torque actuators,
    activation time constant t_a = 35 ms):

        t_a dtau_i/dt = tau_max,i e_i - tau_i,   e_i the excitation (|e_i| <= 1 at full drive),

    and the effort is that of the excitations. Since e_i is linear in tau_i and its rate, the
    excitations need no unknowns of their own: they are the expression above, evaluated on
    the transcription's torque interpolant (and integrated exactly there). The torque lags the
    excitation by t_a, so a torque that jumps between collocation points needs a large
    excitation: expanding the square, J = effort + t_a^2 \int (dtau/dt / tau_max)^2 dt plus
    boundary terms t_a [tau^2 / tau_max^2]_0^T, so smooth torques cost what they cost
    before and zig-zags become expensive. With ``time_constant=0`` J is the normalized
    torque-square (effort) measure.
    """

    class Config(MeasureConfig):
        """``{kind: excitation-square, joint_weights: {...}, time_constant: 0.035}``."""

        kind: Literal["excitation-square"]
        #: p_i by joint name (others 1)
        joint_weights: dict[str, Weight] | None = None
        #: activation time constant t_a (s; 0: the normalized torque-square)
        time_constant: Annotated[Real, Field(ge=0.0, le=0.2)] = DEFAULT_TIME_CONSTANT

    def __init__(self, weights: Sequence[float] | np.ndarray | None = None,
                 time_constant: float = DEFAULT_TIME_CONSTANT):
        super().__init__(weights=weights, normalize=True)
        if not np.isfinite(time_constant) or time_constant < 0:
            raise ValueError(f"actuator time constant must be finite and >= 0 s, got "
                             f"{time_constant}")
        self.time_constant = float(time_constant)

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> ExcitationSquare:
        return cls(weights=context.joint_vector(cfg.joint_weights, "joint_weights"),
                   time_constant=cfg.time_constant)

    @property
    def name(self) -> str:  # type: ignore[override]
        """``effort`` as walk configs call it, with the actuators' time constant."""
        return f"effort (excitations, t_a = {1000 * self.time_constant:g} ms)"

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        p = self._point_weights(traj)  # p_i / tau_max,i^2
        values, rates, weights = traj.control_quadrature(traj.tau)
        e2 = ca.sum1(ca.DM(p) * (values + self.time_constant * rates) ** 2)
        return ca.mtimes(e2, weights.T)
