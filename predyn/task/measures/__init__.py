"""Performance measures (paper sec. 3, eqs. 5, 17-20).

``MEASURES`` is the registry: config ``kind`` -> measure class. A measure is one module here
(the class with its ``Config`` and ``from_config``) plus one line below; the trajectory
schema's ``measure`` accepts every registered kind, and ``tests/test_task_contract.py``
checks every registered measure.
"""

from predyn.task.measures.acceleration_square import AccelerationSquare
from predyn.task.measures.base import MeasureConfig, PerformanceMeasure, WeightedSum
from predyn.task.measures.constant import Constant
from predyn.task.measures.excitation_square import ExcitationSquare
from predyn.task.measures.min_max import MinMax
from predyn.task.measures.minimum_time import MinimumTime
from predyn.task.measures.power_square import PowerSquare
from predyn.task.measures.torque_square import TorqueSquare

#: Config kind -> measure (each class's ``Config.kind`` is its key).
MEASURES: dict[str, type[PerformanceMeasure]] = {
    "torque-square": TorqueSquare,
    "min-max": MinMax,
    "min-time": MinimumTime,
    "constant": Constant,
    "excitation-square": ExcitationSquare,
    "acceleration-square": AccelerationSquare,
    "power-square": PowerSquare,
}

__all__ = ["MEASURES", "AccelerationSquare", "Constant", "ExcitationSquare", "MeasureConfig",
           "MinMax", "MinimumTime", "PerformanceMeasure", "PowerSquare", "TorqueSquare",
           "WeightedSum"]
