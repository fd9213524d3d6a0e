"""External loads carried by the body: point masses added to a segment's inertia.

A load of mass m (kg) at offset r (m, in the segment's link frame, which is parallel to the
world axes in the standing pose) changes the segment's spatial inertia by that of a point mass,

    m' = m_s + m,   c' = (m_s c_s + m r) / m',
    I'_c' = I_s + m_s (|d_s|^2 1 - d_s d_s^T) + m (|d|^2 1 - d d^T),  d_s = c_s - c', d = r - c'

(Pinocchio's ``Inertia`` addition). A 20 kg backpack is such a load on the upper trunk
(``thorax``), its centre ~0.15-0.2 m behind the spine.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from predyn.skeleton import Skeleton


@dataclass(frozen=True)
class PointLoad:
    """A point mass (kg) at ``offset`` (m) in the frame of link ``segment``."""

    segment: str
    mass: float
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


def add_loads(skeleton: Skeleton, loads: Sequence[PointLoad]) -> Skeleton:
    """Add each load's point-mass inertia to its segment's joint body, in place; return it.

    Raises ``KeyError`` naming the segment when the model has no such link.
    """
    model = skeleton.model
    for load in loads:
        if not model.existFrame(load.segment, pin.FrameType.BODY):
            raise KeyError(load.segment)
        frame = model.frames[model.getFrameId(load.segment, pin.FrameType.BODY)]
        jid = frame.parentJoint
        r = frame.placement.act(np.asarray(load.offset, dtype=float))
        model.inertias[jid] = model.inertias[jid] + pin.Inertia(float(load.mass), r,
                                                                  np.zeros((3, 3)))
    return skeleton
