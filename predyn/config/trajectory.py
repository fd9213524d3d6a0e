"""Schema of a generic prediction (``task: trajectory``): any skeleton, boundary conditions,
state responses, bounds, a performance measure. The pendulum study's configs use it."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    StrictFloat,
    StrictInt,
    StrictStr,
    field_validator,
    model_validator,
)

from predyn.config.loader import register_schema

PositiveFloat = Annotated[float, Field(gt=0)]
#: Joint values: a list (one per DOF), a mapping joint name -> value, or "reference" (take them
#: from the reference motion at that time).
Values = list[float] | dict[str, float] | Literal["reference"]


class Strict(BaseModel):
    """Unknown keys are errors; values are immutable; ``_source`` is the file read."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    _source: Path | None = PrivateAttr(default=None)


class HorizonConfig(Strict):
    """T fixed (``final_time``) or free within [lower, upper] (``free: true``)."""

    final_time: PositiveFloat
    free: bool = False
    lower: PositiveFloat | None = None
    upper: PositiveFloat | None = None

    @model_validator(mode="after")
    def _order(self) -> HorizonConfig:
        lo = self.lower if self.lower is not None else self.final_time
        hi = self.upper if self.upper is not None else self.final_time
        if lo > hi:
            raise ValueError(f"lower ({lo}) <= upper ({hi})")
        return self


class MeasureConfig(Strict):
    kind: Literal["torque-square", "min-max", "min-time", "constant"]
    weight: Annotated[float, Field(ge=0)] = 1.0
    #: torque-square only: p_i of eq. 5 by joint name (others 1).
    joint_weights: dict[str, Annotated[float, Field(ge=0)]] | None = None
    #: divide torques by their limits (dimensionless effort).
    normalize: bool = False


class BoundaryConditionConfig(Strict):
    at: Literal["start", "end"]
    q: Values | None = None
    v: Values | None = None


class StateResponseConfig(Strict):
    time: Annotated[float, Field(ge=0)]
    q: Values | None = None
    v: Values | None = None


class SineTorque(Strict):
    kind: Literal["sine"] = "sine"
    amplitude: float
    frequency: float  # rad/s


class ReferenceConfig(Strict):
    """The true motion: forward dynamics of the model from (q0, v0) under a torque law."""

    torque: SineTorque
    q0: list[float]
    v0: list[float]


class BoundsConfig(Strict):
    """Per-joint [lower, upper] overrides of the model's limits (SI units, rad)."""

    q: dict[str, tuple[float, float]] = {}
    v: dict[str, tuple[float, float]] = {}
    a: dict[str, tuple[float, float]] = {}
    tau: dict[str, tuple[float, float]] = {}

    @field_validator("q", "v", "a", "tau")
    @classmethod
    def _ordered(cls, value: dict[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
        for joint, (lo, hi) in value.items():
            if lo > hi:
                raise ValueError(f"lower <= upper for {joint}, got [{lo}, {hi}]")
        return value


class TranscriptionConfig(Strict):
    method: Literal["hermite-simpson"] = "hermite-simpson"
    nodes: Annotated[int, Field(ge=2, le=2000)] = 40


class SolverConfig(Strict):
    tolerance: PositiveFloat = 1e-8
    max_iterations: Annotated[int, Field(ge=1)] = 3000
    hessian: Literal["exact", "limited-memory"] = "exact"
    feasibility_first: bool = False
    multistart: Annotated[int, Field(ge=0, le=50)] = 0
    progress_every: Annotated[int, Field(ge=0)] = 10
    #: further IPOPT options, passed as they are (``{mumps_pivot_order: 5}``); each is
    #: checked by IPOPT itself when the config is read
    ipopt: dict[str, StrictStr | StrictInt | StrictFloat] = {}


@register_schema("trajectory")
class TrajectoryConfig(Strict):
    task: Literal["trajectory"]
    name: str | None = None
    model: str
    root: Literal["fixed", "free-flyer"] = "fixed"
    horizon: HorizonConfig
    measure: Literal["torque-square", "min-max", "min-time", "constant"] | MeasureConfig | \
        list[MeasureConfig] = "torque-square"
    boundary_conditions: list[BoundaryConditionConfig] = []
    state_responses: list[StateResponseConfig] = []
    reference: ReferenceConfig | None = None
    bounds: BoundsConfig = BoundsConfig()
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
        if isinstance(self.measure, str):
            return [MeasureConfig(kind=self.measure)]
        if isinstance(self.measure, MeasureConfig):
            return [self.measure]
        return list(self.measure)
