"""Transcription: from the continuous problem (eq. 2) to a finite NLP (eqs. 10-13).

A :class:`Transcription` turns a :class:`~predyn.task.Problem` and an initial guess into an
:class:`NLP`. While it builds, it hands measures, constraints and force elements a
:class:`SymbolicTrajectory`: the unknowns in physical units at the collocation points, an
integral, an interpolant, and ways to add variables and constraint rows.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from predyn.task.guess import GuessProvider


class SymbolicTrajectory(ABC):
    """The interface measures and constraints build on (units SI, angles rad)."""

    nv: int
    n_tau: int
    n_points: int
    q: ca.MX            # (nq, n_points)
    v: ca.MX            # (nv, n_points)
    a: ca.MX            # (nv, n_points)
    tau: ca.MX          # (n_tau, n_points), actuated DOF only
    controls: dict[str, ca.MX]
    final_time: ca.MX | float
    final_time_guess: float
    q_scale: np.ndarray
    v_scale: np.ndarray
    a_scale: np.ndarray
    tau_scale: np.ndarray
    #: the torque magnitudes that weigh the objective (its nominal, the midpoint smoothing)
    tau_weight_scale: np.ndarray
    tau_limits: np.ndarray
    guess: dict[str, np.ndarray]

    def interpolated(self, name: str) -> np.ndarray:
        """(n, n_points) bool: entries of ``tau`` or of a force element's unknowns that are
        the mean of two neighbouring entries (linear midpoints) rather than unknowns.

        A constraint that is convex in those unknowns (a friction cone) holds there when it
        holds at the neighbours, and imposing it again would add rows that are linearly
        dependent on the neighbours' whenever those are active.
        """
        u = self.tau if name == "tau" else self.controls[name]
        return np.zeros(u.shape, dtype=bool)

    @abstractmethod
    def integrate(self, row: ca.MX) -> ca.MX:
        """Quadrature of a 1 x n_points row of point values over [0, T]."""

    @abstractmethod
    def control_quadrature(self, u: ca.MX) -> tuple[ca.MX, ca.MX, ca.MX]:
        """The interpolant of a control matrix u (n x n_points) inside the intervals.

        Returns (values, rates, weights): u(t_g) and du/dt(t_g) (n x G) at G quadrature
        points t_g, and the quadrature weights (1 x G, s) so that sum_g w_g y(t_g)
        integrates y over [0, T], exactly for polynomials of the degree the scheme needs
        (the square of the control interpolant and of its rate).
        """

    @abstractmethod
    def state_at(self, time: float) -> tuple[ca.MX, ca.MX]:
        """(q(t), qdot(t)) from the interpolant at any t in [0, T] (fixed T)."""

    @abstractmethod
    def point_times(self) -> ca.MX | np.ndarray:
        """Times of the collocation points (s)."""

    @abstractmethod
    def add_variable(self, name: str, n: int, *, lower: float | np.ndarray,
                     upper: float | np.ndarray, guess: float | np.ndarray,
                     scale: float | np.ndarray = 1.0) -> ca.MX:
        """A new unknown (n x 1) in physical units; returns its expression."""

    @abstractmethod
    def add_constraint(self, name: str, expr: ca.MX, *, lower: float | np.ndarray,
                       upper: float | np.ndarray) -> None:
        """Rows lower <= expr <= upper; expr should already be scaled to O(1)."""


@dataclass
class NLP:
    """min f(x) s.t. lbg <= g(x) <= ubg, lbx <= x <= ubx: what the solver sees (scaled x)."""

    x: ca.MX
    f: ca.MX
    g: ca.MX
    lbx: np.ndarray
    ubx: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    x0: np.ndarray
    #: name -> slice of g, for reporting which constraints are violated.
    constraint_groups: dict[str, slice]
    #: scaled x -> {"q": ..., "v": ..., "a": ..., "tau": ..., "t": ..., controls, variables}
    unpack: Callable[[np.ndarray], dict[str, np.ndarray]]
    #: True when every function inside can be expanded to SX (faster for small problems).
    expandable: bool = True
    info: dict[str, object] = field(default_factory=dict)

    def constraint_violation(self, g: np.ndarray) -> float:
        """Largest violation max(lbg - g, g - ubg, 0) of the scaled constraints."""
        g = np.asarray(g, dtype=float).reshape(-1)
        if g.size == 0:
            return 0.0
        return float(np.max(np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0)))

    def regularization(self, x: np.ndarray) -> float:
        """The transcription's own regularization in f at scaled x (0 when it adds none)."""
        reg = self.info.get("regularization")
        return float(reg(x)) if reg is not None else 0.0

    def measure_value(self, x: np.ndarray, f: float) -> float:
        """The performance measure in its physical units at scaled x, from the solver's f:
        J = (f - regularization(x)) * objective_nominal (what ``summary.json`` reports)."""
        return (float(f) - self.regularization(x)) * float(self.info.get("objective_nominal", 1.0))

    def worst_constraints(self, g: np.ndarray, count: int = 3) -> list[tuple[str, float]]:
        g = np.asarray(g, dtype=float).reshape(-1)
        viol = np.maximum(np.maximum(self.lbg - g, g - self.ubg), 0.0)
        per_group = [(name, float(np.max(viol[s])) if s.stop > s.start else 0.0)
                     for name, s in self.constraint_groups.items()]
        return sorted(per_group, key=lambda p: -p[1])[:count]


class Transcription(ABC):
    """Turns a problem into an NLP."""

    @abstractmethod
    def transcribe(self, problem: object, guess: GuessProvider) -> NLP:
        """Build the NLP of ``problem`` started from ``guess``."""
