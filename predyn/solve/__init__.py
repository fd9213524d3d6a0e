"""Solving the transcribed NLP."""

from predyn.solve.ipopt import IpoptSolver, SolverResult

__all__ = ["IpoptSolver", "SolverResult"]
