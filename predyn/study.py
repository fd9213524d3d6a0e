"""A study holds a problem, a transcription and a solver, and turns them into a solution.

Like OpenSim Moco's ``MocoStudy``: the user composes the problem; the study transcribes it,
solves it (optionally feasibility first, optionally from several starts) and returns a
:class:`~predyn.solution.Solution` that knows nothing of how it was made.
"""

from __future__ import annotations

import copy
import dataclasses
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

import numpy as np

from predyn.errors import SolverFailure
from predyn.solution import Solution, with_earlier
from predyn.solve import IpoptSolver, SolverResult
from predyn.solve.multipliers import fitted as multipliers_fitted
from predyn.solve.multipliers import with_layout as multipliers_with_layout
from predyn.solve.stop import STOP
from predyn.task.guess import GuessProvider, interpolated_guess, perturbed_guess
from predyn.task.measures import Constant
from predyn.task.problem import Problem
from predyn.transcription import NLP, HermiteSimpson, Transcription


@dataclass(frozen=True)
class RelaxedFirst:
    """A continuation in the constraints: ``problem`` (the study's problem without a set of
    constraints, e.g. the feet's separation) solved first, and the study's problem then
    warm from its solution and its multipliers, the rows it adds started at zero
    (:mod:`predyn.solve.multipliers`).

    For a non-convex constraint set (two feet kept apart) the path decides which optimum a
    solve ends in: where the relaxed optimum meets the rows, it is a KKT point of the full
    problem (the rows inactive, their multipliers zero) and the second solve stays there.
    ``holds(solution)``, when given, tells whether the left-out constraints hold at the
    relaxed solution; then that solution is the problem's (the same KKT point) and the
    second solve is skipped (``summary["relaxed_rows_hold"]`` names the stage). ``stage``
    names the first solve in the progress and in ``summary["earlier_solves"]``.
    """

    problem: Problem
    stage: str
    holds: Callable[[Solution], bool] | None = None


@dataclass
class Study:
    """Problem + transcription + solver.

    Args:
        problem: what to predict.
        transcription: how to discretize it (Hermite-Simpson, 40 intervals by default).
        solver: IPOPT settings.
        feasibility_first: solve the constant-measure problem first (sec. 4.1) and start the
            real one from its solution.
        multistart: number of extra deterministic starts (see ``perturbed_guess``); the
            converged solution with the lowest objective wins.
        restarts: how many times a solve that IPOPT abandoned near a feasible point (its
            line search failed: restoration failed, search direction too small, error in the
            step computation) is started again from its last iterate, with fresh
            multipliers and barrier parameter. Iterations and solve time add up over the
            restarts; ``summary["restarts"]`` counts them.
        log: where progress lines go (stdout by default; None for silence).
        name: what the progress calls this study (a stage of a longer run: "sagittal stage").
        relaxed_first: a continuation in the constraints (:class:`RelaxedFirst`): each start
            solves that problem (``problem`` without a constraint set) first, and
            ``problem`` from its solution and multipliers.
    """

    problem: Problem
    transcription: Transcription = field(default_factory=HermiteSimpson)
    solver: IpoptSolver = field(default_factory=IpoptSolver)
    feasibility_first: bool = False
    multistart: int = 0
    restarts: int = 0
    log: TextIO | None = field(default_factory=lambda: sys.stdout)
    name: str = ""
    relaxed_first: RelaxedFirst | None = None

    def solve(self, guess: GuessProvider | None = None,
              keep_failed: str | Path | None = None, raise_on_failure: bool = False,
              warm_start: bool = False,
              multipliers: dict[str, np.ndarray] | None = None) -> Solution:
        """Solve and return the solution (``converged`` tells whether IPOPT succeeded).

        ``keep_failed``: a folder where a failed solve's last iterate is written.
        ``raise_on_failure``: raise :class:`SolverFailure` (after keeping the iterate).
        ``warm_start``: the guess is a solution of a nearby problem (``Solution.
        resampled_guess``): IPOPT starts with a small barrier parameter and keeps the
        unknowns near their bounds where the guess has them (:data:`WARM_START_OPTIONS`,
        under the solver's own options). From the default mu = 0.1 IPOPT first pushes a
        converged start far from its active bounds and loses most of the benefit.
        ``multipliers`` (with ``warm_start``): ``lam_x``, ``lam_g`` of an earlier solve of the
        same NLP (``Solution.multipliers``), or of an NLP of the same unknowns whose
        constraints differ by whole blocks (matched by name, the new rows from zero:
        :mod:`predyn.solve.multipliers`); IPOPT starts from them when they fit, else they
        are ignored (``summary["multipliers_warm_start"]`` says which).
        """
        if warm_start:
            return self._warm_started()._solve(guess, keep_failed, raise_on_failure,
                                               multipliers)
        return self._solve(guess, keep_failed, raise_on_failure, None)

    def _solve(self, guess: GuessProvider | None, keep_failed: str | Path | None,
               raise_on_failure: bool, multipliers: dict[str, np.ndarray] | None) -> Solution:
        if guess is not None and not callable(guess):
            raise ValueError("Study.solve guess: expected a function of the times (s) that "
                             "returns q, v, a, tau (e.g. Solution.resampled_guess(T)), got "
                             f"{type(guess).__name__}")
        base = checked_guess(self.problem, guess) if guess else interpolated_guess(self.problem)
        starts = [base] + [perturbed_guess(self.problem, base, k)
                           for k in range(1, self.multistart + 1)]
        best: Solution | None = None
        objectives: list[float | None] = []
        for k, start in enumerate(starts):
            if self.feasibility_first:
                feas = self._solve_once(dataclasses.replace(self.problem, measure=Constant()),
                                        start, label=f"feasibility (start {k})")
                if feas.converged:
                    start = feas.resampled_guess(feas.final_time)
            sol = self._solve_staged(start, label=f"start {k}" if self.multistart else "",
                                     multipliers=None if k or self.feasibility_first
                                     else multipliers)
            sol.summary["start"] = k
            objectives.append(sol.objective if sol.converged else None)
            if best is None or _better(sol, best):
                best = sol
            if STOP.requested:  # no further starts; the best so far is kept
                break
        assert best is not None
        if self.multistart:
            best.summary["starts"] = len(starts)
            # Objective of every start (None: not converged): the local optima it met.
            best.summary["start_objectives"] = objectives
        if not best.converged:
            where = None
            if keep_failed is not None:
                best.save(keep_failed)
                where = str(keep_failed)
            if raise_on_failure:
                raise SolverFailure(best.summary.get("reason", best.status), status=best.status,
                                    path=where)
        return best

    def _warm_started(self) -> Study:
        """This study with IPOPT's warm-start options (:data:`WARM_START_OPTIONS`, under the
        solver's own)."""
        return dataclasses.replace(self, solver=dataclasses.replace(
            self.solver, options={**WARM_START_OPTIONS, **self.solver.options}))

    def _solve_staged(self, start: GuessProvider, label: str,
                      multipliers: dict[str, np.ndarray] | None) -> Solution:
        """The problem from ``start``, through :attr:`relaxed_first` when there is one."""
        relaxed = self.relaxed_first
        if relaxed is None:
            return self._solve_once(self.problem, start, label, multipliers)
        # both NLPs scaled from one guess (the start's, unless set): the first's multipliers
        # are then the second's
        study = self if self.transcription.scale_guess is not None else with_scales_of(self,
                                                                                       start)
        stage = relaxed.stage
        first = study._solve_once(relaxed.problem, start,
                                  " · ".join(p for p in (label, stage) if p), multipliers)
        if not first.converged:
            if self.log is not None and self.solver.progress_every:
                print(f"[{stage}] did not converge; solving the problem from the start",
                      file=self.log)
            return with_earlier(self._solve_once(self.problem, start, label), first, stage)
        if relaxed.holds is not None and relaxed.holds(first):
            if self.log is not None and self.solver.progress_every:
                print(f"[{stage}] the constraints it leaves out hold at its optimum: the "
                      "problem's solution (its rows inactive)", file=self.log)
            first.summary["relaxed_rows_hold"] = stage
            return first
        return with_earlier(study._warm_started()._solve_once(self.problem,
                                             first.resampled_guess(first.final_time), label,
                                             first.multipliers), first, stage)

    def _solve_once(self, problem: Problem, guess: GuessProvider, label: str,
                    multipliers: dict[str, np.ndarray] | None = None) -> Solution:
        sol = self._solve_nlp(problem, guess, label, multipliers)
        done = 0
        while (not sol.converged and done < self.restarts and sol.status in RESTARTABLE
               and sol.summary["constraint_violation"] <= RESTART_MAX_VIOLATION
               and not STOP.requested):
            done += 1
            if self.log is not None and self.solver.progress_every:
                print(f"[restart {done}] IPOPT stopped: {sol.summary['reason']}; starting "
                      f"again from its last iterate", file=self.log)
            again = self._solve_nlp(problem, sol.resampled_guess(sol.final_time),
                                    label=f"restart {done}")
            again.iterations += sol.iterations
            again.solve_time_s += sol.solve_time_s
            sol = again
        if done:
            sol.summary["restarts"] = done
        return sol

    def _solve_nlp(self, problem: Problem, guess: GuessProvider, label: str,
                   multipliers: dict[str, np.ndarray] | None = None) -> Solution:
        t0 = time.perf_counter()
        nlp = self.transcription.transcribe(problem, guess)
        build_s = time.perf_counter() - t0
        title = " · ".join(p for p in (self.name, label, problem.measure.name) if p)
        if self.log is not None and self.solver.progress_every:
            print(f"[{title}] {nlp.info['n_variables']} variables, "
                  f"{nlp.info['n_constraints']} constraints", file=self.log)
        solver = dataclasses.replace(self.solver, stream=self.log, title=title) if self.log \
            else self.solver
        blocks = nlp.info.get("constraint_blocks")
        # the same NLP's multipliers, or another's of the same unknowns matched block by
        # block (a continuation that adds a constraint set): the rows it adds start at 0
        lam, new_rows = multipliers_fitted(multipliers, nlp.x.shape[0], nlp.g.shape[0],
                                           blocks)
        result = (solver.solve(nlp, lam["lam_x"], lam["lam_g"]) if lam is not None
                  else solver.solve(nlp))
        sol = self._to_solution(problem, nlp, result, build_s)
        sol.summary["multipliers_warm_start"] = lam is not None
        if lam is not None and new_rows:
            sol.summary["multipliers_new_rows"] = new_rows
        if result.lam_x is not None:
            sol.multipliers = multipliers_with_layout(result.lam_x, result.lam_g, blocks)
        return sol

    def _to_solution(self, problem: Problem, nlp: NLP, result: SolverResult,
                     build_s: float) -> Solution:
        parts = nlp.unpack(result.x)
        controls = {e.name: parts[e.name] for e in problem.forces}
        # The objective in the measure's physical units (the NLP saw it divided by a nominal,
        # plus any regularization of the transcription, which is reported apart).
        reg = nlp.info.get("regularization")
        reg_value = nlp.regularization(result.x)
        objective = nlp.measure_value(result.x, result.objective)
        sk = problem.skeleton
        summary = {
            "measure": problem.measure.name,
            "reason": result.reason,
            "constraint_violation": result.constraint_violation,
            "worst_constraints": result.worst_constraints,
            "transcription_s": build_s,
            "nodes": nlp.info.get("nodes"),
            "dynamics_residual": _dynamics_residual(nlp, result.g),
            # what IPOPT minimized: objective / objective_nominal + midpoint_smoothing
            "objective_nominal": float(nlp.info.get("objective_nominal", 1.0)),
        }
        if reg is not None:
            summary["midpoint_smoothing"] = reg_value
        if not nlp.info.get("torque_bounds", True):
            # the transcription did not impose the torque limits: how far past them (N m)
            b = problem.bounds
            tau = np.asarray(parts["tau"], float)
            excess = np.maximum(tau - b.tau_upper[:, None], b.tau_lower[:, None] - tau)
            summary["torque_limit_excess"] = float(max(0.0, np.max(excess, initial=0.0)))
        return Solution(
            t=parts["t"], q=parts["q"], v=parts["v"], a=parts["a"], tau=parts["tau"],
            dof_names=list(sk.dof_names), tau_names=problem.tau_names, controls=controls,
            translations=sk.translations, model_path=str(sk.path) if sk.path else None,
            root=sk.root,
            converged=result.success, status=result.status, objective=objective,
            iterations=result.iterations, solve_time_s=result.solve_time_s, summary=summary)


#: IPOPT options of a warm start (see ``Study.solve``). Measured on the 55-DOF walks from the
#: library gait (docs/walking.md, Speed): against mu 1e-4 and pushes of 1e-6, these reach
#: lower optima in fewer iterations (walk_fast 49 instead of 60, walk_backpack 55 instead of
#: 58), and the stride from two library steps stays near them (-1.4 % instead of +2.0 %).
#: A start without multipliers sets each bound multiplier to mu / (distance to its bound),
#: on the central path of that small mu, not to 1 (IPOPT's default, meant for mu = 0.1, far
#: off it): the cold walk's fine solve 26 iterations instead of 36, the pendulum's warm
#: starts as few as with the start's multipliers (a start with them ignores this option).
WARM_START_OPTIONS: dict[str, object] = {"mu_init": 1e-6, "bound_push": 1e-8,
                                         "bound_frac": 1e-8,
                                         "bound_mult_init_method": "mu-based"}

#: IPOPT stops that a restart from the last iterate can get past: the line search failed.
RESTARTABLE = {"Restoration_Failed", "Search_Direction_Becomes_Too_Small",
               "Error_In_Step_Computation"}
#: Largest scaled constraint violation of a last iterate worth restarting from.
RESTART_MAX_VIOLATION = 1e-2


def checked_guess(problem: Problem, guess: GuessProvider) -> GuessProvider:
    """``guess`` with its output checked: q (nq, M), v and a (nv, M), tau (n_tau, M), each
    force element's unknowns (n, M) when given, all finite; else a ValueError naming it.

    A wrong shape would otherwise surface deep in the transcription as a CasADi error.
    """
    sk = problem.skeleton
    rows = {"q": sk.nq, "v": sk.nv, "a": sk.nv, "tau": len(problem.actuated)}
    optional = {e.name: e.n_controls for e in problem.forces}

    def provider(times: np.ndarray) -> dict[str, np.ndarray]:
        out = guess(times)
        if not isinstance(out, dict):
            raise ValueError(f"guess: expected a dict of arrays, got {type(out).__name__}")
        m = np.size(times)
        for name, n in {**rows, **optional}.items():
            if name not in out:
                if name in rows:
                    raise ValueError(f"guess: expected key {name!r} (keys: {sorted(out)})")
                continue
            value = np.asarray(out[name], dtype=float)
            if value.shape != (n, m):
                raise ValueError(f"guess[{name!r}]: expected shape ({n}, {m}) (one row per "
                                 f"{'DOF' if name in rows else 'unknown'}, one column per "
                                 f"time), got {value.shape}")
            if not np.all(np.isfinite(value)):
                raise ValueError(f"guess[{name!r}]: expected finite values, got NaN or inf")
        return out

    return provider


def _dynamics_residual(nlp: NLP, g: np.ndarray) -> float:
    """Largest equation-of-motion residual over the points (N m), unscaled from the solver's g."""
    scale = nlp.info.get("eom_scale_flat")
    if scale is None or "dynamics" not in nlp.constraint_groups:
        return float("nan")
    rows = nlp.constraint_groups["dynamics"]
    # (eliminated torques satisfy their rows by definition: a fully actuated body has none)
    return float(np.max(np.abs(np.asarray(g).reshape(-1)[rows] * scale), initial=0.0))


def _better(a: Solution, b: Solution) -> bool:
    if a.converged != b.converged:
        return a.converged
    return a.objective < b.objective


def with_scales_of(study: Study, guess: GuessProvider) -> Study:
    """``study`` whose NLP takes its scales from ``guess`` (the cold solve's start).

    A walk's objective weights come from its kinematic pattern whatever the scales
    (``HermiteSimpson.weight_guess``), so for a walk this sets only the conditioning; a
    transcription without ``weight_guess`` weighs its objective by these scales too, and a
    warm start with scales from its own start would then solve another NLP than the cold
    solve of the same config (measured on the sagittal walk, before the walk had its own
    weights: objective 0.325 instead of 0.0817 at the same p).
    """
    transcription = copy.copy(study.transcription)
    transcription.scale_guess = guess
    return dataclasses.replace(study, transcription=transcription)
