"""Contact with the ground: a general point-contact element, its schedule and the ground.

* :mod:`~predyn.task.contact.schedule`: when each frame is loaded (``ContactSchedule``);
* :mod:`~predyn.task.contact.ground`: the surface (``FlatGround``, ``InclinedPlane``,
  ``Stairs``);
* :mod:`~predyn.task.contact.element`: the force element (``PointContact``);
* :mod:`~predyn.task.contact.regularization`: ``ContactForceSquare``.

Nothing here knows about feet or gait: a task (the walk) makes its schedule.
"""

from predyn.task.contact.element import (
    POSITION_SCALE,
    ContactPoint,
    PointContact,
    Separation,
    independent_rows,
    point_positions,
)
from predyn.task.contact.ground import (
    FlatGround,
    Ground,
    InclinedPlane,
    Stairs,
    ground_from_description,
    same_ground,
)
from predyn.task.contact.regularization import ContactForceSquare
from predyn.task.contact.schedule import ContactSchedule

__all__ = ["POSITION_SCALE", "ContactForceSquare", "ContactPoint", "ContactSchedule",
           "FlatGround", "Ground", "InclinedPlane", "PointContact", "Separation", "Stairs",
           "ground_from_description", "independent_rows", "point_positions",
           "same_ground"]
