"""What a measure, constraint or force element needs to be built from its config section.

Each registered term (``MEASURES``, ``CONSTRAINTS``, ``FORCE_ELEMENTS``) has a pydantic
``Config`` and a classmethod ``from_config(cfg, context)``; the schema checks what can be
checked without the model (types, ranges), ``from_config`` the rest against the model (joint
names, the number of values) and raises a :class:`~predyn.errors.ConfigError` naming the file
and the key below ``context.key`` as the user wrote it (``measure.0.joint_weights``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from predyn.errors import ConfigError

if TYPE_CHECKING:
    from predyn.skeleton import Skeleton

#: The known state at a time (s): (q (nq,), qdot (nv,)), e.g. of a reference motion.
KnownState = Callable[[float], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class BuildContext:
    """The model and the config position a term is built at.

    Attributes:
        dof_names: the skeleton's DOF names, one per velocity DOF.
        file: the config file (for errors).
        key: the dotted key of the term's section (``measure.0``, ``boundary_conditions.1``).
        final_time: the horizon's T (s; the guess of a free T): where ``at: end`` is.
        actuated: velocity indices of the DOF driven by a joint torque (default: all).
        known_state: the state the word ``reference`` stands for at a time (None: the task
            has no reference motion).
        skeleton: the model itself, for terms that need more than names (None when absent).
    """

    dof_names: Sequence[str]
    file: str
    key: str = ""
    final_time: float = 0.0
    actuated: Sequence[int] | None = None
    known_state: KnownState | None = None
    skeleton: Skeleton | None = None

    @property
    def nv(self) -> int:
        return len(self.dof_names)

    @property
    def actuated_names(self) -> list[str]:
        idx = range(self.nv) if self.actuated is None else self.actuated
        return [self.dof_names[i] for i in idx]

    def at(self, key: str) -> BuildContext:
        """The same context for the section at ``key``."""
        return dataclasses.replace(self, key=key)

    def where(self, part: str = "") -> str:
        """The dotted key of ``part`` inside this term's section."""
        return ".".join(p for p in (self.key, part) if p)

    def error(self, message: str, part: str = "") -> ConfigError:
        """A one-line error at ``<key>.<part>`` of the file."""
        return ConfigError(message, file=self.file, key=self.where(part) or None)

    def joint_index(self, joint: str, part: str) -> int:
        """The velocity index of DOF ``joint``; an error at ``part`` if the model lacks it."""
        if joint not in self.dof_names:
            raise self.error(f"model has no joint {joint!r}", part)
        return list(self.dof_names).index(joint)

    def joint_vector(self, table: Mapping[str, float] | None, part: str,
                     fill: float = 1.0) -> np.ndarray | None:
        """(nv,) with ``table``'s values by DOF name and ``fill`` elsewhere (None: no table)."""
        if table is None:
            return None
        out = np.full(self.nv, float(fill))
        for joint, x in table.items():
            out[self.joint_index(joint, part)] = x
        return out

    def joint_values(self, values: object, part: str, time: float,
                     which: str) -> np.ndarray | None:
        """Known joint values (SI) at ``time`` (s), NaN where not given; None if none given.

        ``values``: a list (one per DOF), a mapping DOF name -> value, or ``"reference"``
        (``which`` = ``"q"`` or ``"v"`` of :attr:`known_state` at ``time``).
        """
        if values is None:
            return None
        if values == "reference":
            if self.known_state is None:
                raise self.error("'reference' needs a reference: section", part)
            q, v = self.known_state(time)
            return np.asarray(q if which == "q" else v, dtype=float).reshape(-1)
        if isinstance(values, Mapping):
            out = np.full(self.nv, np.nan)
            for joint, x in values.items():
                out[self.joint_index(joint, part)] = x
            return out
        values = list(values)  # type: ignore[call-overload]
        if len(values) != self.nv:
            raise self.error(f"expected {self.nv} values (one per DOF), got {len(values)}",
                             part)
        return np.asarray(values, dtype=float)
