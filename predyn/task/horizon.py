"""The time horizon [0, T] of a prediction: T fixed, or T an unknown within bounds."""

from __future__ import annotations

from dataclasses import dataclass

from predyn.errors import InputError


@dataclass(frozen=True)
class Horizon:
    """Final time T (s).

    A fixed horizon has ``lower == upper == guess``; a free one (minimum-time problems,
    eq. 19) is an unknown of the NLP within ``[lower, upper]``, started from ``guess``.
    """

    guess: float
    lower: float
    upper: float

    def __post_init__(self) -> None:
        if not (0.0 < self.lower <= self.guess <= self.upper):
            raise InputError(
                f"horizon needs 0 < lower <= guess <= upper, got lower={self.lower}, "
                f"guess={self.guess}, upper={self.upper}", key="horizon")

    @classmethod
    def fixed(cls, final_time: float) -> Horizon:
        return cls(final_time, final_time, final_time)

    @classmethod
    def free(cls, lower: float, upper: float, guess: float | None = None) -> Horizon:
        return cls(guess if guess is not None else 0.5 * (lower + upper), lower, upper)

    @property
    def is_free(self) -> bool:
        return self.upper > self.lower
