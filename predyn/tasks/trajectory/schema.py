"""Schema of a generic prediction (``task: trajectory``): any skeleton, boundary conditions,
state responses, bounds, force elements, a performance measure. The pendulum study's configs
use it.

The sections of the terms come from the registries of ``predyn.task``: ``measure`` accepts
every kind of ``MEASURES`` (by name, one mapping, or a list of mappings with weights),
``forces`` every kind of ``FORCE_ELEMENTS``, and ``boundary_conditions`` and
``state_responses`` are lists of their constraints' ``Config``.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from predyn.config.base import (
    BoundValue,
    Count,
    Duration,
    Flag,
    Real,
    SolverConfigBase,
    Strict,
    TranscriptionConfigBase,
    tagged_union,
)
from predyn.task.constraints import CONSTRAINTS
from predyn.task.force_elements import FORCE_ELEMENTS
from predyn.task.measures import MEASURES, MeasureConfig

#: A measure's name alone (``measure: torque-square``): that measure with its defaults.
MeasureName = Literal[tuple(MEASURES)]  # type: ignore[valid-type]
#: One measure's section: ``kind`` picks its ``Config`` in ``MEASURES``.
MeasureSpec = tagged_union(m.Config for m in MEASURES.values())
#: One force element's section: ``kind`` picks its ``Config`` in ``FORCE_ELEMENTS``.
ForceSpec = tagged_union(f.Config for f in FORCE_ELEMENTS.values())
#: The constraint kind of each list section of the file.
CONSTRAINT_SECTIONS = {"boundary_conditions": "boundary-condition",
                       "state_responses": "state-response"}
BoundaryConditionConfig = CONSTRAINTS["boundary-condition"].Config
StateResponseConfig = CONSTRAINTS["state-response"].Config


class HorizonConfig(Strict):
    """T fixed (``final_time``) or free within [lower, upper] (``free: true``)."""

    final_time: Duration
    free: Flag = False
    lower: Duration | None = None
    upper: Duration | None = None

    @model_validator(mode="after")
    def _order(self) -> HorizonConfig:
        if not self.free:
            if self.lower is not None or self.upper is not None:
                raise ValueError("lower and upper only with free: true (the final time is "
                                 "fixed)")
            return self
        lo = self.lower if self.lower is not None else 0.0
        hi = self.upper if self.upper is not None else self.final_time
        if not lo <= self.final_time <= hi:
            raise ValueError(f"lower <= final_time <= upper (final_time is the initial guess "
                             f"of a free final time), got lower = {lo:g}, final_time = "
                             f"{self.final_time:g}, upper = {hi:g}")
        return self


class SineTorque(Strict):
    kind: Literal["sine"] = "sine"
    amplitude: Annotated[Real, Field(ge=-1e3, le=1e3)]  # N m
    frequency: Annotated[Real, Field(ge=0, le=100)]  # rad/s


class ReferenceConfig(Strict):
    """The true motion: forward dynamics of the model from (q0, v0) under a torque law."""

    torque: SineTorque
    q0: list[Annotated[Real, Field(ge=-100, le=100)]]  # rad or m
    v0: list[Annotated[Real, Field(ge=-100, le=100)]]  # rad/s or m/s


class BoundsConfig(Strict):
    """Per-joint [lower, upper] overrides of the model's limits (SI units, rad)."""

    q: dict[str, tuple[BoundValue, BoundValue]] = {}
    v: dict[str, tuple[BoundValue, BoundValue]] = {}
    a: dict[str, tuple[BoundValue, BoundValue]] = {}
    tau: dict[str, tuple[BoundValue, BoundValue]] = {}

    @field_validator("q", "v", "a", "tau")
    @classmethod
    def _ordered(cls, value: dict[str, tuple[Real, Real]]) -> dict[str, tuple[Real, Real]]:
        for joint, (lo, hi) in value.items():
            if lo > hi:
                raise ValueError(f"lower <= upper for {joint}, got [{lo}, {hi}]")
        return value


class TranscriptionConfig(TranscriptionConfigBase):
    nodes: Annotated[Count, Field(ge=2, le=2000)] = 40


class SolverConfig(SolverConfigBase):
    """The shared solver keys (tolerance 1e-8, at most 3000 iterations) and this task's."""

    #: solve the constant-measure problem first and start from its solution (sec. 4.1)
    feasibility_first: Flag = False
    #: extra deterministic starts; the best converged one wins
    multistart: Annotated[Count, Field(ge=0, le=50)] = 0


class TrajectoryConfig(Strict):
    task: Literal["trajectory"]
    name: str | None = None
    model: str
    root: Literal["fixed", "free-flyer"] = "fixed"
    horizon: HorizonConfig
    measure: MeasureName | MeasureSpec | Annotated[list[MeasureSpec], Field(min_length=1)] = \
        "torque-square"
    boundary_conditions: list[BoundaryConditionConfig] = []
    state_responses: list[StateResponseConfig] = []
    reference: ReferenceConfig | None = None
    bounds: BoundsConfig = BoundsConfig()
    #: force elements besides the joint torques (``[{kind: passive-moments}]``)
    forces: list[ForceSpec] = []
    transcription: TranscriptionConfig = TranscriptionConfig()
    solver: SolverConfig = SolverConfig()

    def semantic_errors(self) -> list[tuple[str, str]]:
        """(key, message) of what the schema alone cannot see."""
        T = self.horizon.final_time
        errors = []
        for i, sr in enumerate(self.state_responses):
            if sr.time > T:
                errors.append((f"state_responses.{i}.time",
                               f"expected a time inside the horizon [0, {T}] s, got {sr.time}"))
        if self.state_responses and self.horizon.free:
            t_last = max(sr.time for sr in self.state_responses)
            if (self.horizon.lower or 0.0) <= t_last:
                errors.append(("horizon.lower", f"expected a lower bound of a free final time "
                                                f"above the last state-response time {t_last} s"))
        return errors

    def measures(self) -> list[MeasureConfig]:
        """The measure's sections as a list (a name alone is that measure's defaults)."""
        if isinstance(self.measure, str):
            return [MEASURES[self.measure].Config(kind=self.measure)]
        if isinstance(self.measure, MeasureConfig):
            return [self.measure]
        return list(self.measure)
