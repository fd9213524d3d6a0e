"""The runner of ``task: trajectory`` (see ``predyn.tasks``): build, solve, compare with the
reference, write the result folder; its report line; a warm-startable prediction."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import TextIO

from predyn.solution import Solution
from predyn.studies.point import Predicted
from predyn.study import with_scales_of
from predyn.task.guess import interpolated_guess
from predyn.tasks.trajectory.build import Prediction, build
from predyn.tasks.trajectory.schema import TrajectoryConfig


def run(cfg: TrajectoryConfig, out: Path, log: TextIO | None = sys.stdout,
        start: Solution | None = None, cold: bool = False) -> Solution:
    """Build, solve, compare with the reference, write ``out`` and plots; return the solution.

    ``start``: a solution of a nearby problem to warm-start from (continuation). ``cold``
    changes nothing: no trajectory starts from a shipped solution.
    """
    t0 = time.perf_counter()
    prediction = build(cfg, log=log)
    solution = prediction.run(keep_failed=out, start=start)
    _write(prediction, solution, out, t0)
    return solution


def predict(cfg: TrajectoryConfig, out: Path | None = None, start: Solution | None = None,
            log: TextIO | None = None) -> Predicted:
    """``run`` as a point of a sweep: with ``start``, the NLP keeps the scales of the cold
    solve's start (see ``predyn.study.with_scales_of``); ``out`` None writes nothing."""
    t0 = time.perf_counter()
    prediction = build(cfg, log=log)
    if start is not None:
        prediction.study = with_scales_of(prediction.study,
                                          interpolated_guess(prediction.study.problem))
    solution = prediction.run(keep_failed=out, start=start)
    if out is None:
        solution.summary["wall_time_s"] = time.perf_counter() - t0
    else:
        _write(prediction, solution, out, t0)
    return Predicted(solution, reference=prediction.reference)


def _write(prediction: Prediction, solution: Solution, out: Path, t0: float) -> None:
    solution.summary["wall_time_s"] = time.perf_counter() - t0
    solution.save(out)
    from predyn.viz.plots import plot_solution

    plot_solution(solution, prediction.reference, out)


def report(solution: Solution) -> str:
    """Status, iterations, solve time, objective, T and the errors against the reference."""
    s = solution.summary
    parts = [("converged" if solution.converged else "NOT converged") + f" ({solution.status})",
             f"{solution.iterations} iterations", f"{solution.solve_time_s:.2f} s solve",
             f"objective {solution.objective:.6g}", f"T = {solution.final_time:.4g} s"]
    for key, label in (("eps", "eps"), ("angle_error", "angle"), ("torque_error", "torque")):
        if key in s:
            parts.append(f"{label} error {100 * s[key]:.2f} %")
    return "; ".join(parts)
