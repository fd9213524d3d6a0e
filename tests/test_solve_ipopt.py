"""IpoptSolver checks its arguments where they are given, naming the argument; a block can
record the iterates of its solves."""

import casadi as ca
import numpy as np
import pytest

from predyn.solve import IpoptSolver
from predyn.solve.ipopt import recording_iterates
from predyn.transcription.base import NLP


@pytest.mark.parametrize("kwargs,name", [
    ({"tolerance": -1}, "tolerance"), ({"tolerance": float("inf")}, "tolerance"),
    ({"tolerance": float("nan")}, "tolerance"), ({"tolerance": True}, "tolerance"),
    ({"max_iterations": 0}, "max_iterations"), ({"max_iterations": 10**12}, "max_iterations"),
    ({"max_iterations": 2.5}, "max_iterations"), ({"progress_every": -1}, "progress_every"),
    ({"hessian": "bfgs"}, "hessian"), ({"options": {1: 2}}, "options"),
])
def test_bad_arguments_are_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=f"IpoptSolver {name}:"):
        IpoptSolver(**kwargs)


def test_good_arguments_pass():
    solver = IpoptSolver(tolerance=1e-6, max_iterations=10, hessian="limited-memory",
                         options={"mu_init": 1e-3})
    assert solver.max_iterations == 10


def _circle_nlp() -> NLP:
    """min x0 + x1 on the unit circle, from (1, 0): the optimum (-1, -1) / sqrt(2)."""
    x = ca.MX.sym("x", 2)
    return NLP(x=x, f=x[0] + x[1], g=x[0] ** 2 + x[1] ** 2, lbx=-np.ones(2) * 2,
               ubx=np.ones(2) * 2, lbg=np.array([1.0]), ubg=np.array([1.0]),
               x0=np.array([1.0, 0.0]), constraint_groups={"circle": slice(0, 1)},
               unpack=lambda w: {})


def test_iterates_are_recorded_inside_the_block_only() -> None:
    nlp = _circle_nlp()
    with recording_iterates() as solves:
        first = IpoptSolver().solve(nlp)
        second = IpoptSolver().solve(nlp)
    after = IpoptSolver().solve(nlp)
    assert first.success and after.success
    assert len(solves) == 2 and all(s.nlp is nlp for s in solves)
    for solve, result in zip(solves, (first, second), strict=True):
        # the start, then one iterate per iteration, the last the solution
        assert len(solve.x) == len(solve.g) == result.iterations + 1
        assert solve.x[0] == pytest.approx(nlp.x0)
        assert solve.x[-1] == pytest.approx(result.x)
        for x, g in zip(solve.x, solve.g, strict=True):
            assert g[0] == pytest.approx(x[0] ** 2 + x[1] ** 2)
    with recording_iterates() as outer, recording_iterates() as inner:
        IpoptSolver().solve(nlp)
    assert len(outer) == len(inner) == 1 and len(outer[0].x) == len(inner[0].x)
