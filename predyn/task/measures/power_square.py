r"""A cost on the actuators' mechanical power: what fast motion under load costs."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Annotated, Literal

import casadi as ca
import numpy as np
from pydantic import Field

from predyn.config.base import Real
from predyn.task.measures.base import MeasureConfig, PerformanceMeasure

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory

#: Reference power P_ref (W): the order of a leg joint's peak power in walking at 75 kg
#: (~1-3 W/kg), so that the term reads O(1) per DOF at that size.
REFERENCE_POWER = 100.0


class PowerSquare(PerformanceMeasure):
    r"""J = \int_0^T \sum_i (\tau_i \dot q_i / P_{ref})^2 dt (s), P_ref = 100 W.

    The squared mechanical power of each actuated DOF's active torque (positive and negative
    work alike). The effort \int (\tau/\tau_{max})^2 prices a torque whatever the joint does
    with it; a muscle doing work at speed costs metabolic energy besides, which this term
    charges without a muscle model (a smooth stand-in for the joint work of energy-based
    measures; Ackermann & van den Bogert 2010 compare such optimality principles). Used with
    a small weight next to the effort.
    """

    name = "power-square"

    class Config(MeasureConfig):
        """``{kind: power-square, reference: 100}``."""

        kind: Literal["power-square"]
        #: P_ref (W)
        reference: Annotated[Real, Field(gt=0.0)] = REFERENCE_POWER

    def __init__(self, actuated: Sequence[int] | np.ndarray | None = None,
                 reference: float = REFERENCE_POWER):
        self.actuated = None if actuated is None else [int(i) for i in actuated]
        if not np.isfinite(reference) or reference <= 0:
            raise ValueError(f"reference power must be > 0, got {reference}")
        self.reference = float(reference)

    @classmethod
    def from_config(cls, cfg: Config, context: BuildContext) -> PowerSquare:
        return cls(actuated=context.actuated, reference=cfg.reference)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        # traj.tau holds the actuated DOF only, in the problem's order of actuated DOF
        rows = list(range(traj.nv)) if self.actuated is None else self.actuated
        if len(rows) != traj.n_tau:
            raise ValueError(f"power-square needs the {traj.n_tau} actuated DOF, got "
                             f"{len(rows)}")
        power = traj.tau * traj.v[rows, :] / self.reference
        return traj.integrate(ca.sum1(power ** 2))
