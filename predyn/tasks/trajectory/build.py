"""A ``task: trajectory`` config made into a study: skeleton, reference motion, terms from
the registries of ``predyn.task``, bounds, transcription and solver."""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

import numpy as np

from predyn.config.loader import config_path
from predyn.errors import ConfigError, InputError
from predyn.metrics import RelativeError, relative_error
from predyn.skeleton import Skeleton
from predyn.solution import Solution
from predyn.solve import IpoptSolver
from predyn.solve.ipopt import check_ipopt_options
from predyn.study import Study
from predyn.task import (
    CONSTRAINTS,
    FORCE_ELEMENTS,
    MEASURES,
    Bounds,
    BuildContext,
    Horizon,
    PerformanceMeasure,
    Problem,
    WeightedSum,
)
from predyn.task.measures import MeasureConfig
from predyn.tasks.trajectory.schema import CONSTRAINT_SECTIONS, TrajectoryConfig
from predyn.transcription import HermiteSimpson

if TYPE_CHECKING:
    from predyn.simulation import ReferenceMotion

#: Points of the uniform grid on which errors against the reference are integrated.
ERROR_GRID_POINTS = 2001


@dataclass
class Prediction:
    """A config made into a study, plus the reference motion it can be compared with."""

    config: TrajectoryConfig
    study: Study
    reference: ReferenceMotion | None

    def run(self, keep_failed: Path | None = None, start: Solution | None = None) -> Solution:
        """Solve (warm-started from ``start``, a solution of a nearby problem, when given)."""
        guess = None
        if start is not None:
            guess = start.resampled_guess(self.study.problem.horizon.guess)
        # (with the start's multipliers when they fit: a sweep's neighbour's NLP)
        solution = self.study.solve(guess, keep_failed=keep_failed, warm_start=start is not None,
                                    multipliers=None if start is None else start.multipliers)
        if self.reference is not None:
            err = errors_against(solution, self.reference)
            solution.summary.update(eps=err.eps, angle_error=err.angle,
                                    velocity_error=err.velocity, torque_error=err.torque)
        if self.config.name:
            solution.summary["name"] = self.config.name
        return solution


def errors_against(solution: Solution, reference: ReferenceMotion) -> RelativeError:
    """eq. 3 and its parts over [0, T_predicted], on a fine uniform grid."""
    t = np.linspace(0.0, solution.final_time, ERROR_GRID_POINTS)
    return relative_error(t, solution.sample(t), reference.sample(t))


def build(cfg: TrajectoryConfig, log: TextIO | None = sys.stdout) -> Prediction:
    """The study of ``cfg``; every problem with the model is a :class:`ConfigError` naming
    the key."""
    file = str(config_path(cfg))
    check_ipopt_options(cfg.solver.ipopt, file)
    model_path = (config_path(cfg).parent / cfg.model).resolve()
    try:
        skeleton = Skeleton.from_urdf(model_path, root=cfg.root)
    except InputError as exc:
        raise ConfigError(f"{exc.detail} ({model_path})", file=file, key="model") from None
    names = skeleton.dof_names
    nv = skeleton.nv
    T = cfg.horizon.final_time
    actuated = np.arange(nv)
    context = BuildContext(dof_names=names, file=file, final_time=T, actuated=actuated,
                           skeleton=skeleton)
    # the bounds (joint names only) before the reference's forward dynamics (1.1 s for the
    # pendulum), which a config naming a joint the model lacks need not wait for
    bounds = Bounds.from_skeleton(skeleton, actuated)
    for kind, table in (("q", cfg.bounds.q), ("v", cfg.bounds.v), ("a", cfg.bounds.a),
                        ("tau", cfg.bounds.tau)):
        for joint, (lo, hi) in table.items():
            i = context.joint_index(joint, f"bounds.{kind}.{joint}")
            getattr(bounds, f"{kind}_lower")[i] = lo
            getattr(bounds, f"{kind}_upper")[i] = hi
    reference = reference_motion(cfg, skeleton, file)
    if reference is not None:
        context = replace(context, known_state=_state_of(reference))

    constraints = [CONSTRAINTS[c.kind].from_config(c, context.at(f"{section}.{i}"))
                   for section in CONSTRAINT_SECTIONS
                   for i, c in enumerate(getattr(cfg, section))]
    forces = [FORCE_ELEMENTS[f.kind].from_config(f, context.at(f"forces.{i}"))
              for i, f in enumerate(cfg.forces)]

    if cfg.horizon.free:
        horizon = Horizon.free(cfg.horizon.lower or 1e-3 * T, cfg.horizon.upper or T, T)
    else:
        horizon = Horizon.fixed(T)

    measure = build_measure(cfg.measures(), context, indexed=isinstance(cfg.measure, list))
    if measure.needs_free_time and not horizon.is_free:
        raise ConfigError("the min-time measure needs horizon.free: true", file=file,
                          key="horizon.free")
    problem = Problem(skeleton, horizon, measure, constraints, forces=forces,
                      actuated=actuated, bounds=bounds)
    s = cfg.solver
    study = Study(problem, HermiteSimpson(cfg.transcription.nodes),
                  IpoptSolver(tolerance=s.tolerance, max_iterations=s.max_iterations,
                              hessian=s.hessian, progress_every=s.progress_every if log else 0,
                              options=dict(s.ipopt)),
                  feasibility_first=s.feasibility_first, multistart=s.multistart, log=log)
    return Prediction(cfg, study, reference)


def reference_motion(cfg: TrajectoryConfig, skeleton: Skeleton,
                     file: str) -> ReferenceMotion | None:
    """The true motion of the ``reference:`` section (forward dynamics), or None."""
    if cfg.reference is None:
        return None
    # Here: SciPy's integrators take ~0.4 s to import, which a bad config need not wait.
    from predyn.simulation import simulate, sine_torque

    ref = cfg.reference
    for key, vals in (("q0", ref.q0), ("v0", ref.v0)):
        if len(vals) != skeleton.nv:
            raise ConfigError(f"expected {skeleton.nv} values, got {len(vals)}", file=file,
                              key=f"reference.{key}")
    return simulate(skeleton, sine_torque(ref.torque.amplitude, ref.torque.frequency,
                                          skeleton.nv), ref.q0, ref.v0,
                    max(cfg.horizon.final_time, cfg.horizon.upper or 0.0))


def _state_of(reference: ReferenceMotion):  # noqa: ANN202 - a predyn.task.context.KnownState
    def state(t: float) -> tuple[np.ndarray, np.ndarray]:
        q, v = reference.state(np.array([t]))
        return q[:, 0], v[:, 0]

    return state


def build_measure(measures: list[MeasureConfig], context: BuildContext,
                  indexed: bool = True) -> PerformanceMeasure:
    """The measures as one: each from its ``MEASURES`` class, weighted; ``indexed``: the
    config gave a list (errors at ``measure.<i>.<key>``, else ``measure.<key>``)."""
    built: list[tuple[float, PerformanceMeasure]] = []
    for i, m in enumerate(measures):
        where = context.at(f"measure.{i}" if indexed else "measure")
        built.append((m.weight, MEASURES[m.kind].from_config(m, where)))
    if len(built) == 1 and built[0][0] == 1.0:
        return built[0][1]
    return WeightedSum(built)
