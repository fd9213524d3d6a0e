r"""Shank clearance: the two shanks kept apart, so that one leg cannot pass through the other.

Each shank is the segment from its knee joint (the origin of the ``*_shank`` frame) to its
ankle joint (the ``*_rearfoot`` frame, or the one-segment foot's ``*_foot``), sampled at
:math:`n` points :math:`p_i = k + s_i (a - k)`, :math:`s_i = i / (n - 1)`. At every
collocation point the squared distances of every left point from every right point, in units
of the least distance :math:`d` (m), are kept at or above 1 through their smooth minimum
(:func:`~predyn.task.constraints.body_clearance.smooth_min`, :math:`\beta = 50`):

.. math::

    c = m - \frac{1}{\beta} \log \sum_{i, j} e^{-\beta (c_{ij} - m)} \ge 1, \qquad
    c_{ij} = \frac{|p_i^l(q) - p_j^r(q)|^2}{d^2},

a lower bound of the plain minimum, in two rows: the pairs of the left shank's upper and of
its lower points (the form the shipped entries were solved with; one row would serve as
well). With :math:`n = 9` the samples are ~5.5 cm apart along a 0.44 m shank: where two
axes cross at a right angle the nearest samples are at most 3.9 cm apart, inside
:math:`d` = 5 cm, and at a shallower angle the axes stay close over a longer stretch.
Between samples, and between collocation points, the distance may dip below :math:`d`
(walk_fast's axes: 3.8 cm between collocation points, the summary's
``shank_distance_min_m``).

Why: the walks keep every left-foot point 5 cm from every right-foot point (the contact's
``Separation``); nothing else of the legs. A fast walk then passes the swing shank *through*
the stance one, 6 cm above the swing ankle, while the foot points stay 5 cm and the ankles
10.6 cm apart (``python scripts/walk_probes.py leg-distance DIR``; docs/walking.md, Other
configs). Real legs cannot; the distance is between axes (the drawn shank is 4.9 cm in
radius), so :math:`d` = 5 cm forbids the crossing, not every touch. Like the feet's
separation and the arms' clearance, a fact of the body, not of gait data.

Under a cyclic end (a mirrored or periodic step) the last point's rows are the first
point's image and are left out (``cyclic_end``). A walk declares the distance
(``contact.min_shank_distance``) and imposes the rows in every NLP it solves, on models whose
legs can move sideways (a planar model's cannot cross).
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from predyn.dynamics.kinematics import frame_positions
from predyn.task.constraints.body_clearance import ClearanceRows, smooth_min

if TYPE_CHECKING:
    import pinocchio as pin

#: points sampled along each shank, knee to ankle (module docstring)
SHANK_SAMPLES = 9


def ankle_frame(model: pin.Model, side: str) -> str:
    """The frame at the ankle joint of ``side`` (``left``/``right``): the two-segment foot's
    rearfoot, else the one-segment foot."""
    return f"{side}_rearfoot" if model.existFrame(f"{side}_rearfoot") else f"{side}_foot"


def shank_frames(model: pin.Model) -> list[str]:
    """The frames at the shanks' ends: left knee, left ankle, right knee, right ankle."""
    return [f for side in ("left", "right") for f in (f"{side}_shank", ankle_frame(model, side))]


def has_shanks(model: pin.Model) -> bool:
    """Whether the model has both knees' ``*_shank`` frames and both ankles' frames."""
    return all(model.existFrame(f) for f in shank_frames(model))


def segment_distance(a1: np.ndarray, b1: np.ndarray, a2: np.ndarray,
                     b2: np.ndarray) -> tuple[float, float, float]:
    """Least distance (m) between the segments a1-b1 and a2-b2 (3-vectors, m), and where:
    the fractions s, t in [0, 1] from a1 and from a2 of the closest points (the clamped
    closest-point solution of the two lines; Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f = float(d1 @ d1), float(d2 @ d2), float(d2 @ r)
    c, b = float(d1 @ r), float(d1 @ d2)
    den = a * e - b * b
    s = float(np.clip((b * f - c * e) / den, 0.0, 1.0)) if den > 1e-12 * a * e else 0.0
    t = (b * s + f) / e
    if t < 0.0 or t > 1.0:
        t = float(np.clip(t, 0.0, 1.0))
        s = float(np.clip((t * b - c) / a, 0.0, 1.0))
    return float(np.linalg.norm(a1 + s * d1 - (a2 + t * d2))), s, t


def shank_ends(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """(samples, 4, 3) world positions (m) of :func:`shank_frames` at each column of ``q``
    (nq x samples): a measurement, so Pinocchio's forward kinematics, not a CasADi graph."""
    import pinocchio as pin

    q = np.asarray(q, float)
    data = model.createData()
    ids = [model.getFrameId(f) for f in shank_frames(model)]
    ends = np.empty((q.shape[1], len(ids), 3))
    for k in range(q.shape[1]):
        pin.framesForwardKinematics(model, data, q[:, k])
        ends[k] = [data.oMf[i].translation for i in ids]
    return ends


def shank_distances(ends: np.ndarray) -> list[tuple[float, float, float]]:
    """Per sample of :func:`shank_ends`: the least distance (m) between the two shanks'
    axes, knee joint to ankle joint, and the fractions from the left and the right knee
    where it falls (:func:`segment_distance`)."""
    return [segment_distance(*e) for e in ends]


def shank_clearance_function(model: pin.Model, distance: float,
                             samples: int = SHANK_SAMPLES) -> ca.Function:
    """``Function(q) -> c`` (2 rows, >= 1: the shanks' axes at least ``distance`` m apart;
    module docstring)."""
    q = ca.SX.sym("q", model.nq)
    s = np.linspace(0.0, 1.0, samples)
    x = frame_positions(model, shank_frames(model))(q)  # 3 x 4: one pass over the tree
    points = {side: [x[:, 2 * j] + f * (x[:, 2 * j + 1] - x[:, 2 * j]) for f in s]
              for j, side in enumerate(("left", "right"))}
    half = samples // 2
    rows = [smooth_min(ca.vertcat(*[ca.sumsqr(pl - pr) / distance**2 for pl in part
                                    for pr in points["right"]]))
            for part in (points["left"][:half], points["left"][half:])]
    return ca.Function("shank_clearance", [q], [ca.vertcat(*rows)], ["q"], ["c"])


class ShankClearance(ClearanceRows):
    """The shanks' axes at least ``distance`` m apart at every collocation point (module
    docstring).

    Args:
        model: the kinematic model (frames ``left_shank``, ``right_shank`` and each ankle's).
        distance: the least distance (m, > 0) between the two shanks' axes.
        cyclic_end: the task's end is its start's image (mirror or periodic): the last
            point's rows are left out.
    """

    name = "shank_clearance"

    def __init__(self, model: pin.Model, distance: float, cyclic_end: bool = False):
        if not distance > 0:
            raise ValueError(f"ShankClearance: expected a distance > 0 m, got {distance}")
        if not has_shanks(model):
            raise ValueError("ShankClearance: the model lacks a left_shank, right_shank or "
                             "ankle frame (*_rearfoot or *_foot)")
        self.model = model
        self.distance = float(distance)
        self.cyclic_end = bool(cyclic_end)

    @cached_property
    def function(self) -> ca.Function:
        return shank_clearance_function(self.model, self.distance)
