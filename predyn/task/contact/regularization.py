r"""A regularization of contact forces: the even share of a statically indeterminate load."""

from __future__ import annotations

from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.task.contact.element import PointContact
from predyn.task.measures.base import PerformanceMeasure

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory


class ContactForceSquare(PerformanceMeasure):
    r"""J = \int_0^T \sum_p |f_p / (m g)|^2 + |t_c \dot f_p / (m g)|^2 dt (s).

    Used with a small weight next to the effort measure. The forces at the points of one
    rigid body are statically indeterminate (any internal force system with the same
    resultant wrench gives the same joint torques); the first term picks the most even
    distribution. The second (``time_constant`` t_c > 0, s) makes loading fast costly, as the
    heel pad and shoe do, which spread the impact of heel strike over ~20-50 ms in measured
    gait; with t_c = 0 it is off. The rate term is integrated exactly on the transcription's
    control interpolant.
    """

    name = "contact-force-square"

    def __init__(self, element: PointContact, time_constant: float = 0.0):
        self.element = element
        if not np.isfinite(time_constant) or time_constant < 0:
            raise ValueError(f"contact time constant must be finite and >= 0 s, got "
                             f"{time_constant}")
        self.time_constant = float(time_constant)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        u = traj.controls[self.element.name] / self.element.weight
        J = traj.integrate(ca.sum1(u**2))
        if self.time_constant > 0:
            _, rates, weights = traj.control_quadrature(u)
            J = J + ca.mtimes(ca.sum1((self.time_constant * rates) ** 2), weights.T)
        return J

    def nominal(self, traj: SymbolicTrajectory) -> float:
        return float(traj.final_time_guess)
