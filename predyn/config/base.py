"""What every task schema is made of: the ``Strict`` base, the number types, and the parts of
the solver and transcription sections that the tasks share.

The numbers are strict (YAML's ``yes`` is a boolean, not 1.0; ``"3"`` is text) and finite
(the ``Strict`` base refuses .inf and .nan everywhere, lists and mappings included). A schema
uses these types, never a bare ``float``/``int``/``bool`` (``tests/test_config_loader.py``
checks every schema reachable from ``predyn.tasks.TASKS``).
"""

from __future__ import annotations

import typing
from collections.abc import Iterable
from pathlib import Path
from typing import Annotated, Literal, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PrivateAttr,
    StrictBool,
    StrictFloat,
    StrictInt,
    StrictStr,
    Tag,
    create_model,
)

#: A real number; YAML integers are accepted.
Real = StrictFloat
#: A whole number.
Count = StrictInt
#: A boolean; YAML's true/false/yes/no, not 0 or 1.
Flag = StrictBool
PositiveFloat = Annotated[Real, Field(gt=0)]
#: Longest horizon of a prediction (s). Human motions are predicted over seconds (a step
#: 0.5 s, the paper's pendulum 1.79 s); far beyond, the reference simulation alone takes
#: minutes (measured: T = 100 s, 1e4 N m at 1e3 rad/s: 65 s; at T = 20 s and the bounds
#: below at most ~5 s).
MAX_FINAL_TIME = 20.0
Duration = Annotated[Real, Field(gt=0, le=MAX_FINAL_TIME)]
#: Most IPOPT iterations a config may ask for (IPOPT's own counter is a C int).
MAX_ITERATIONS = 100_000
#: Largest weight of a measure or penalty: beyond it the scaled NLP overflows (inf/NaN in
#: IPOPT) instead of saying anything about the motion.
MAX_WEIGHT = 1e6
Weight = Annotated[Real, Field(ge=0, le=MAX_WEIGHT)]
#: A joint position or velocity (rad, m, rad/s, m/s): human joints stay far inside.
JointValue = Annotated[Real, Field(ge=-1e3, le=1e3)]
#: A bound on a joint quantity (rad ... N m): +-1e6 is "unbounded" for a human.
BoundValue = Annotated[Real, Field(ge=-1e6, le=1e6)]
#: IPOPT's convergence tolerance (its ``tol``).
Tolerance = Annotated[Real, Field(gt=0, le=1)]
#: A cap on IPOPT iterations.
Iterations = Annotated[Count, Field(ge=1, le=MAX_ITERATIONS)]
#: Further IPOPT options by name, passed as they are (``{mumps_pivot_order: 5}``).
IpoptOptions = dict[str, StrictStr | StrictInt | StrictFloat]


class Strict(BaseModel):
    """Unknown keys are errors; numbers are finite; values are immutable; ``_source`` is the
    file read."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    _source: Path | None = PrivateAttr(default=None)


class SolverConfigBase(Strict):
    """The ``solver:`` keys every task has. A task's own section adds keys and may give
    ``tolerance`` and ``max_iterations`` other defaults (a walk: 1e-6, 1000)."""

    tolerance: Tolerance = 1e-8
    max_iterations: Iterations = 3000
    hessian: Literal["exact", "limited-memory"] = "exact"
    #: a progress line every this many IPOPT iterations (0: none)
    progress_every: Annotated[Count, Field(ge=0)] = 10
    #: further IPOPT options, passed as they are (``{mumps_pivot_order: 5}``); each is
    #: checked by IPOPT itself when the config is read
    ipopt: IpoptOptions = {}


class TranscriptionConfigBase(Strict):
    """The ``transcription:`` keys every task has; a task adds ``nodes`` with its own range
    and default (and options of its own)."""

    method: Literal["hermite-simpson"] = "hermite-simpson"


class _AnyKind(Strict):
    """The branch of a :func:`tagged_union` for a value without a known ``kind``: only its
    ``kind`` is checked (other keys say nothing until the kind is known)."""

    model_config = ConfigDict(extra="allow", frozen=True, allow_inf_nan=False)


def kind_of(config: type[BaseModel]) -> str:
    """The one value of a config class's ``kind: Literal["..."]`` field."""
    field = config.model_fields.get("kind")
    values = typing.get_args(field.annotation) if field is not None else ()
    if len(values) != 1 or not isinstance(values[0], str):
        raise TypeError(f"{config.__qualname__}: expected a field kind: Literal['<name>'], "
                        f"got {getattr(field, 'annotation', None)!r}")
    return values[0]


def tagged_union(configs: Iterable[type[BaseModel]]) -> object:
    """One annotation for "a mapping whose ``kind`` picks one of ``configs``".

    A discriminated union on ``kind``: only the chosen config's errors are reported, at the
    keys the user wrote (the tags are the classes' qualified names, which the loader leaves
    out of error keys). A missing or unknown ``kind``, or a value that is not a mapping,
    goes to a branch that accepts no input but says what was expected: "expected
    'torque-square', 'min-max' ..." at ``<key>.kind``, as a plain ``Literal`` field would.
    """
    configs = list(configs)
    by_kind = {kind_of(c): c for c in configs}
    if len(by_kind) != len(configs):
        raise TypeError(f"two configs with the same kind among {configs}")
    kinds = tuple(by_kind)
    # Its name starts with a capital: the loader drops it from error keys like a class.
    unknown = create_model("AnyKind", __base__=_AnyKind, kind=(Literal[kinds], ...))

    def tag(value: object) -> str:
        kind = value.get("kind") if isinstance(value, dict) else getattr(value, "kind", None)
        config = by_kind.get(kind) if isinstance(kind, str) else None
        return config.__qualname__ if config is not None else "AnyKind"

    branches = [Annotated[c, Tag(c.__qualname__)] for c in configs]
    branches.append(Annotated[unknown, Tag("AnyKind")])
    return Annotated[Union[tuple(branches)], Discriminator(tag)]  # noqa: UP007
