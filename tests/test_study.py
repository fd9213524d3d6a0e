"""Study options: feasibility first, multistart, failures."""

import dataclasses

import numpy as np
import pytest

from predyn.errors import SolverFailure
from predyn.solution import Solution
from predyn.solve import IpoptSolver
from predyn.study import Study
from predyn.task import BoundaryCondition, Bounds, Horizon, Problem, TorqueSquare
from predyn.task.guess import interpolated_guess
from predyn.transcription import HermiteSimpson


def _problem(pendulum, true_motion, T, bounds=None):
    q, v = true_motion.state(np.array([T]))
    cons = [BoundaryCondition("start", [0.0], [0.0]), BoundaryCondition("end", q[:, 0], v[:, 0])]
    return Problem(pendulum, Horizon.fixed(T), TorqueSquare(), cons, bounds=bounds)


def test_default_guess_is_deterministic(pendulum, true_motion):
    p = _problem(pendulum, true_motion, 1.79)
    t = np.linspace(0, 1.79, 11)
    a, b = interpolated_guess(p)(t), interpolated_guess(p)(t)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert a["q"][0, 0] == 0.0 and a["q"][0, -1] == pytest.approx(-2.4004, abs=1e-3)


def test_feasibility_first_reaches_the_same_optimum(pendulum, true_motion):
    p = _problem(pendulum, true_motion, 0.43)
    direct = Study(p, HermiteSimpson(30), IpoptSolver(), log=None).solve()
    staged = Study(p, HermiteSimpson(30), IpoptSolver(), feasibility_first=True,
                   log=None).solve()
    assert staged.converged
    assert staged.objective == pytest.approx(direct.objective, rel=1e-6)


def test_multistart_finds_the_lower_of_several_local_optima(pendulum, true_motion):
    p = _problem(pendulum, true_motion, 1.79)
    single = Study(p, HermiteSimpson(40), IpoptSolver(), log=None)
    objectives = set()
    from predyn.task.guess import perturbed_guess

    base = interpolated_guess(p)
    for k in range(0, 7):
        g = base if k == 0 else perturbed_guess(p, base, k)
        s = single._solve_once(p, g, "")
        if s.converged:
            objectives.add(round(s.objective, 6))
    assert len(objectives) >= 2, "case 2 has more than one local optimum"
    best = Study(p, HermiteSimpson(40), IpoptSolver(), multistart=6, log=None).solve()
    assert best.objective == pytest.approx(min(objectives), abs=1e-6)
    assert best.summary["starts"] == 7
    seen = {round(o, 6) for o in best.summary["start_objectives"] if o is not None}
    assert len(seen) >= 2 and min(seen) == pytest.approx(best.objective, abs=1e-6)


def test_infeasible_problem_fails_with_reason_and_keeps_last_iterate(pendulum, true_motion,
                                                                     tmp_path):
    p0 = _problem(pendulum, true_motion, 0.43)
    b = Bounds.from_skeleton(pendulum, p0.actuated)
    b.tau_lower[:], b.tau_upper[:] = -1e-3, 1e-3  # too weak to slow the fall as the truth did
    p = _problem(pendulum, true_motion, 0.43, bounds=b)
    study = Study(p, HermiteSimpson(20), IpoptSolver(max_iterations=200), log=None)
    with pytest.raises(SolverFailure) as err:
        study.solve(keep_failed=tmp_path / "failed", raise_on_failure=True)
    assert "infeasib" in str(err.value).lower() or "restoration" in str(err.value).lower()
    kept = Solution.load(tmp_path / "failed")
    assert not kept.converged and kept.q.shape == (1, 41)


class _FailsFirst(IpoptSolver):
    """IPOPT that gives up after a few iterations on its first solve, reporting a failed line
    search (what a restart is for); later solves run normally."""

    calls: int = 0

    def solve(self, nlp):  # noqa: ANN001, ANN201
        type(self).calls += 1
        if type(self).calls > 1:
            return super().solve(nlp)
        import dataclasses

        result = dataclasses.replace(self, max_iterations=3).solve_plain(nlp)
        return dataclasses.replace(result, status="Restoration_Failed", success=False)

    def solve_plain(self, nlp):  # noqa: ANN001, ANN201
        return IpoptSolver.solve(self, nlp)


@pytest.mark.parametrize("restarts", [0, 1])
def test_restart_from_the_last_iterate_after_a_failed_line_search(pendulum, true_motion,
                                                                 restarts):
    p = _problem(pendulum, true_motion, 0.43)
    _FailsFirst.calls = 0
    direct = Study(p, HermiteSimpson(30), IpoptSolver(), log=None).solve()
    sol = Study(p, HermiteSimpson(30), _FailsFirst(), restarts=restarts, log=None).solve()
    if restarts == 0:
        assert not sol.converged and sol.status == "Restoration_Failed"
        assert "restarts" not in sol.summary
        return
    assert sol.converged and sol.summary["restarts"] == 1
    assert sol.objective == pytest.approx(direct.objective, rel=1e-6)
    assert sol.iterations > 3  # the failed attempt's 3 iterations are counted too


def test_warm_start_from_a_nearby_solution_takes_fewer_iterations(pendulum, true_motion):
    first = Study(_problem(pendulum, true_motion, 0.43), HermiteSimpson(30), IpoptSolver(),
                  log=None).solve()
    nearby = _problem(pendulum, true_motion, 0.45)
    study = Study(nearby, HermiteSimpson(30), IpoptSolver(), log=None)
    cold = study.solve()
    warm = study.solve(first.resampled_guess(0.45), warm_start=True)
    plain = study.solve(first.resampled_guess(0.45))
    assert cold.converged and warm.converged and plain.converged
    assert warm.objective == pytest.approx(cold.objective, rel=1e-6)
    assert warm.iterations < plain.iterations
    assert warm.iterations < cold.iterations


@pytest.mark.parametrize("make,message", [
    (lambda g: (lambda t: {**g(t), "q": np.zeros((2, np.size(t)))}), r"guess\['q'\]: expected "
     r"shape \(1, "),
    (lambda g: (lambda t: {k: v for k, v in g(t).items() if k != "tau"}), "expected key 'tau'"),
    (lambda g: (lambda t: {**g(t), "v": np.full((1, np.size(t)), np.nan)}), "finite"),
])
def test_a_bad_guess_names_what_is_wrong(pendulum, true_motion, make, message):
    p = _problem(pendulum, true_motion, 0.43)
    with pytest.raises(ValueError, match=message):
        Study(p, HermiteSimpson(10), IpoptSolver(), log=None).solve(
            make(interpolated_guess(p)), warm_start=True)


def test_a_guess_that_is_not_a_function(pendulum, true_motion):
    p = _problem(pendulum, true_motion, 0.43)
    with pytest.raises(ValueError, match="expected a function of the times"):
        Study(p, HermiteSimpson(10), IpoptSolver(), log=None).solve(np.zeros(3))


def test_warm_start_with_multipliers(pendulum, true_motion):
    """A start from a solution and its multipliers stays there; other shapes are ignored."""
    q, v = true_motion.state(np.array([1.79]))
    problem = Problem(pendulum, Horizon.fixed(1.79), TorqueSquare(),
                      [BoundaryCondition("start", q=[0.0], v=[0.0]),
                       BoundaryCondition("end", q=q[:, 0], v=v[:, 0])])
    study = Study(problem, HermiteSimpson(60), IpoptSolver(), log=None)
    cold = study.solve()
    assert cold.multipliers is not None and np.all(np.isfinite(cold.multipliers["lam_g"]))
    plain = study.solve(cold.resampled_guess(1.79), warm_start=True)
    warm = study.solve(cold.resampled_guess(1.79), warm_start=True,
                       multipliers=cold.multipliers)
    assert warm.summary["multipliers_warm_start"] is True
    # at a solution both stay: its multipliers, or bound multipliers set from the barrier
    # parameter (WARM_START_OPTIONS), leave IPOPT one or two iterations from the stop
    assert warm.converged and plain.converged
    assert max(warm.iterations, plain.iterations) <= 2 < cold.iterations
    assert warm.objective == pytest.approx(cold.objective, rel=1e-6)
    other = Study(problem, HermiteSimpson(30), IpoptSolver(), log=None).solve(
        cold.resampled_guess(1.79), warm_start=True, multipliers=cold.multipliers)
    assert other.converged and other.summary["multipliers_warm_start"] is False


def test_relaxed_first_solves_without_a_constraint_set_then_with_it(pendulum, true_motion):
    """A continuation in the constraints: the relaxed optimum that meets the added rows is
    kept (the second solve starts at a KKT point with their multipliers at zero); one that
    does not is moved to the full problem's optimum."""
    from predyn.study import RelaxedFirst
    from predyn.task import StateResponse

    relaxed = _problem(pendulum, true_motion, 1.0)
    free = Study(relaxed, HermiteSimpson(30), IpoptSolver(), log=None).solve()
    assert free.converged
    q_mid = free.resampled_guess(1.0)(np.array([0.5]))["q"][:, 0]
    for target, kept in ((q_mid, True), (q_mid + 0.3, False)):
        full = dataclasses.replace(relaxed, constraints=[*relaxed.constraints,
                                                         StateResponse(0.5, q=target)])
        direct = Study(full, HermiteSimpson(30), IpoptSolver(), log=None).solve()
        staged = Study(full, HermiteSimpson(30), IpoptSolver(), log=None,
                       relaxed_first=RelaxedFirst(relaxed, "without the state response")
                       ).solve()
        assert staged.converged and direct.converged
        assert staged.objective == pytest.approx(direct.objective, rel=1e-6)
        [record] = staged.summary["earlier_solves"]
        assert record["stage"] == "without the state response"
        assert record["objective"] == pytest.approx(free.objective, rel=1e-6)
        assert staged.summary["multipliers_warm_start"] is True
        assert staged.summary["multipliers_new_rows"] == 1
        if kept:
            assert staged.iterations <= 2
            assert staged.objective == pytest.approx(free.objective, rel=1e-6)
        else:
            assert staged.objective > free.objective * 1.01
        # told when the left-out row holds, the study keeps the relaxed solution itself
        def holds(sol, target=target):  # noqa: ANN001, ANN202
            q = sol.resampled_guess(1.0)(np.array([0.5]))["q"][0, 0]
            return abs(q - target[0]) <= 1e-6
        told = Study(full, HermiteSimpson(30), IpoptSolver(), log=None,
                     relaxed_first=RelaxedFirst(relaxed, "relaxed", holds=holds)).solve()
        assert told.converged
        assert told.objective == pytest.approx(direct.objective, rel=1e-6)
        assert ("relaxed_rows_hold" in told.summary) is kept
        assert ("earlier_solves" in told.summary) is not kept
