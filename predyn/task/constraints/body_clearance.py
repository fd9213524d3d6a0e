r"""Body clearance: points of a limb kept outside a body segment (the arms outside the trunk).

A segment of the trunk is, for this purpose, an elliptic cylinder along its own z axis: half
depth :math:`a` (m, along the segment's x, forward) and half width :math:`b` (m, along y,
leftward). A limb point :math:`p` (the origin of a frame, e.g. the wrist) stays outside it,
grown by the limb's own radius, at every collocation point:

.. math::

    r = R_s(q)^T \bigl(x_p(q) - x_s(q)\bigr), \qquad
    \left(\frac{r_x}{a}\right)^2 + \left(\frac{r_y}{b}\right)^2 \ge 1,

with :math:`x_s, R_s` the segment frame's world position and orientation. A point kept
outside several segments (the stacked trunk) has one row, the smooth minimum of its values
:math:`c_k`,

.. math::

    c_p = m - \frac{1}{\beta} \log \sum_k e^{-\beta (c_k - m)} \ge 1, \qquad
    m = \min_k c_k, \quad \beta = 50,

a lower bound of :math:`\min_k c_k` within :math:`\log(n)/\beta`, smooth where the plain
minimum is not (the shift :math:`m` cancels in every derivative). One row a point rather than
one per segment: stacked segments of equal size (the two lumbar ones) give rows that are the
same while the spine is straight, which are linearly dependent when active. The row is
dimensionless and O(1). Real arms cannot pass through the body: a rigid-body model can,
and the shipped 55-DOF walk swings an elbow through its lower back (docs/walking.md,
Physiology). Like the feet's separation, it is a fact of the body, not of gait data.

Under a cyclic end (a mirrored or periodic step) the last point's rows are the first point's
image and are left out (``cyclic_end``): repeated rows are linearly dependent when active.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.dynamics.kinematics import frame_id, frame_placement, frame_positions
from predyn.task.constraints.base import Constraint

if TYPE_CHECKING:
    import pinocchio as pin

    from predyn.transcription.base import SymbolicTrajectory


@dataclass(frozen=True)
class Clearance:
    """The origin of frame ``point`` outside the elliptic cylinder of frame ``segment`` with
    half depth ``half_depth`` (x) and half width ``half_width`` (y), both in m and already
    grown by the limb's radius at the point."""

    point: str
    segment: str
    half_depth: float
    half_width: float

    def __post_init__(self) -> None:
        if not (self.half_depth > 0 and self.half_width > 0):
            raise ValueError(f"clearance of {self.point!r} from {self.segment!r}: half depth "
                             f"and half width must be > 0 m, got {self.half_depth}, "
                             f"{self.half_width}")


#: beta of the smooth minimum over a point's segments (module docstring)
SMOOTH_MIN_SHARPNESS = 50.0


def clearance_function(model: pin.Model, clearances: Sequence[Clearance]) -> ca.Function:
    """``Function(q) -> c`` (n x 1): (r_x/a)^2 + (r_y/b)^2 of every clearance (>= 1: clear)."""
    for c in clearances:
        for frame in (c.point, c.segment):
            frame_id(model, frame)  # a missing frame raises ModelError naming it
    q = ca.SX.sym("q", model.nq)
    points = frame_positions(model, [c.point for c in clearances])(q)
    placements = {name: frame_placement(model, name)(q)
                  for name in dict.fromkeys(c.segment for c in clearances)}
    rows = []
    for k, c in enumerate(clearances):
        x_s, R_s = placements[c.segment]
        r = ca.mtimes(R_s.T, points[:, k] - x_s)
        rows.append((r[0] / c.half_depth) ** 2 + (r[1] / c.half_width) ** 2)
    return ca.Function("body_clearance", [q], [ca.vertcat(*rows)], ["q"], ["c"])


def point_rows(clearances: Sequence[Clearance]) -> list[str]:
    """The points of ``clearances`` in the order of their rows (first appearance)."""
    return list(dict.fromkeys(c.point for c in clearances))


def smooth_min(values: ca.SX, beta: float = SMOOTH_MIN_SHARPNESS) -> ca.SX:
    """m - log(sum exp(-beta (c_k - m))) / beta, m = min c_k (module docstring)."""
    if values.numel() == 1:
        return values
    m = ca.mmin(values)
    return m - ca.log(ca.sum1(ca.exp(-beta * (values - m)))) / beta


def point_clearance_function(model: pin.Model, clearances: Sequence[Clearance]) -> ca.Function:
    """``Function(q) -> c`` (one row a point, :func:`point_rows`): the smooth minimum of the
    point's clearance values (>= 1: clear of every segment)."""
    each = clearance_function(model, clearances)
    q = ca.SX.sym("q", model.nq)
    c = each(q)
    rows = [smooth_min(ca.vertcat(*[c[k] for k, cl in enumerate(clearances)
                                    if cl.point == point]))
            for point in point_rows(clearances)]
    return ca.Function("body_clearance_points", [q], [ca.vertcat(*rows)], ["q"], ["c"])


class ClearanceRows(Constraint):
    """Rows c(q) >= 1 at every collocation point of a function of q that the subclass builds
    (:attr:`function`): what the clearance constraints share. Under a cyclic end the last
    point's rows are left out (the first point's image)."""

    cyclic_end: bool = False

    @property
    @abstractmethod
    def function(self) -> ca.Function:
        """``Function(q) -> c``: the rows of one collocation point (>= 1: clear)."""

    def impose(self, traj: SymbolicTrajectory) -> None:
        M = traj.n_points - 1 if self.cyclic_end else traj.n_points
        values = self.function.map(M)(traj.q[:, :M])
        traj.add_constraint(self.name, ca.vec(values), lower=1.0, upper=np.inf)

    def values(self, q: np.ndarray) -> np.ndarray:
        """(rows, samples) row values of a motion q (nq x samples): >= 1 is clear."""
        q = np.asarray(q, float)
        return np.asarray(self.function.map(q.shape[1])(q))


class BodyClearance(ClearanceRows):
    """Limb points outside body segments at every collocation point (module docstring).

    Args:
        model: the kinematic model (its frames must include every point and segment).
        clearances: the point-segment pairs.
        cyclic_end: the task's end is its start's image (mirror or periodic): the last
            point's rows are left out.
    """

    name = "body_clearance"

    def __init__(self, model: pin.Model, clearances: Sequence[Clearance],
                 cyclic_end: bool = False):
        if not clearances:
            raise ValueError("BodyClearance needs at least one clearance")
        self.clearances = list(clearances)
        self.cyclic_end = bool(cyclic_end)
        self.model = model
        #: the points, in the order of the rows
        self.points = point_rows(self.clearances)

    @cached_property
    def function(self) -> ca.Function:
        """The rows as a function of q (built on first use: a walk that only measures the
        clearance needs it once, in its summary)."""
        return point_clearance_function(self.model, self.clearances)
