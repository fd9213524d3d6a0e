"""The registry of force elements: config ``kind`` -> :class:`~predyn.task.forces.ForceElement`.

An element is one module of ``predyn.task`` (the class with its ``Config`` and
``from_config``) plus one line below; ``tests/test_task_contract.py`` checks every one. The
walk's foot contact (``predyn.task.contact``) is built by the walk from its own config
sections and is not listed.
"""

from predyn.task.forces import ForceElement
from predyn.task.passive import PassiveMoments

#: Config kind -> force element (each class's ``Config.kind`` is its key).
FORCE_ELEMENTS: dict[str, type[ForceElement]] = {
    "passive-moments": PassiveMoments,
}

__all__ = ["FORCE_ELEMENTS"]
