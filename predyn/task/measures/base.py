"""Performance measures J (paper sec. 3): what the predicted motion minimizes.

A measure turns the symbolic trajectory of a transcription into a scalar expression. Measures
compose: ``2.0 * TorqueSquare() + MinimumTime()`` is a :class:`WeightedSum`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, ClassVar

import casadi as ca

from predyn.config.base import Strict, Weight

if TYPE_CHECKING:
    from predyn.task.context import BuildContext
    from predyn.transcription.base import SymbolicTrajectory


class MeasureConfig(Strict):
    """The keys of every measure's config section: ``kind`` (its name in ``MEASURES``) and
    ``weight`` (w_i >= 0 of the term in a weighted sum, see :class:`WeightedSum`)."""

    kind: str
    weight: Weight = 1.0


class PerformanceMeasure(ABC):
    """A scalar J(q, tau, t) to minimize, in the physical units of its docstring."""

    #: Name used in configs, summaries and plots (``torque-square``, ``min-max``, ...).
    name: str = "measure"

    #: True when the measure needs the final time T as an unknown (minimum time).
    needs_free_time: bool = False

    #: The measure's config section (a registered measure defines its own, with ``kind``).
    Config: ClassVar[type[MeasureConfig]]

    @classmethod
    def from_config(cls, cfg: MeasureConfig, context: BuildContext) -> PerformanceMeasure:
        """The measure its config section describes (without the weight, which the caller's
        :class:`WeightedSum` applies). Default: the class without arguments."""
        return cls()

    @abstractmethod
    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        """The measure as a CasADi expression of the transcription's unknowns."""

    def nominal(self, traj: SymbolicTrajectory) -> float:
        """A typical magnitude of J, used to scale the objective to O(1) (eq. 13)."""
        return 1.0

    def __rmul__(self, weight: float) -> WeightedSum:
        return WeightedSum([(float(weight), self)])

    def __add__(self, other: PerformanceMeasure) -> WeightedSum:
        return WeightedSum([(1.0, self)]) + other


class WeightedSum(PerformanceMeasure):
    """J = sum_i w_i J_i / n_i, w_i >= 0: several measures at once (multi-objective by weights).

    With ``normalize_terms`` (the default) each term is divided by its nominal n_i, a typical
    magnitude taken from the initial guess, so that weights compare O(1) quantities of
    different units (the paper's weighted measures). Without it n_i = 1: the terms must share
    a unit, and the measure, its optimum and its value do not depend on the start (a warm
    start from another solution then solves the same problem).
    """

    def __init__(self, terms: list[tuple[float, PerformanceMeasure]],
                 normalize_terms: bool = True):
        for w, _ in terms:
            if w < 0:
                raise ValueError(f"measure weights must be >= 0, got {w}")
        self.terms = list(terms)
        self.normalize_terms = bool(normalize_terms)

    @property
    def needs_free_time(self) -> bool:  # type: ignore[override]
        return any(m.needs_free_time for _, m in self.terms)

    @property
    def name(self) -> str:  # type: ignore[override]
        """The terms as a config reads them: ``effort + 0.001*contact-force-square``."""
        return " + ".join(m.name if w == 1 else f"{w:g}*{m.name}" for w, m in self.terms)

    def expression(self, traj: SymbolicTrajectory) -> ca.MX:
        if not self.normalize_terms:
            return sum(w * m.expression(traj) for w, m in self.terms)
        # Each term is divided by its own nominal so that weights compare O(1) quantities.
        return sum(w * m.expression(traj) / m.nominal(traj) for w, m in self.terms)

    def nominal(self, traj: SymbolicTrajectory) -> float:
        if not self.normalize_terms:
            return float(sum(w * m.nominal(traj) for w, m in self.terms)) or 1.0
        return 1.0

    def __add__(self, other: PerformanceMeasure) -> WeightedSum:
        extra = other.terms if isinstance(other, WeightedSum) else [(1.0, other)]
        return WeightedSum(self.terms + extra, self.normalize_terms)

    def __rmul__(self, weight: float) -> WeightedSum:
        return WeightedSum([(weight * w, m) for w, m in self.terms], self.normalize_terms)
