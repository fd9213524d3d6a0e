"""Schema of a full gait cycle (``task: stride``): both steps predicted, no symmetry assumed.

A stride is two steps, from heel strike of the leading foot to its next heel strike; it ends
where it began, a stride length ahead (q(T) = q(0) + 2 L e_x). Everything a walk declares
(subject, speed, step length or step time, contact, ground, physiology, solver) means the
same here. What a stride adds are changes to one side of the body, each declared as
available information about the subject:

* ``joint_ranges``: a narrower range of the named DOF only (a knee brace: ``right_knee_flexion:
  [0, 20]`` deg);
* ``torque_capacity``: a factor on the torque limit of the named DOF (a weak ankle:
  ``right_ankle_flexion: 0.4``); the effort counts its torque against the reduced limit;
* ``loads``: point masses on any segment, one side included (a prosthesis).

Unlike a walk's, none of them applies to the left-right twin.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from predyn.config.base import Real
from predyn.tasks.walk.schema import WalkConfig, WalkTranscriptionConfig


class StrideTranscriptionConfig(WalkTranscriptionConfig):
    #: intervals over the whole stride (two steps)
    nodes: Annotated[int, Field(ge=8, le=400, strict=True)] = 24


class StrideConfig(WalkConfig):
    task: Literal["stride"]  # type: ignore[assignment]
    #: factor (0, 1] on the torque limit of each named actuated DOF
    torque_capacity: dict[str, Annotated[Real, Field(gt=0.0, le=1.0)]] = {}
    transcription: StrideTranscriptionConfig = StrideTranscriptionConfig()

    def condition(self) -> dict[str, object]:
        """A walk's condition (:meth:`WalkConfig.condition`) and the torque capacities."""
        out = super().condition()
        if self.torque_capacity:
            out["torque_capacity"] = {k: float(v)
                                      for k, v in sorted(self.torque_capacity.items())}
        return out
