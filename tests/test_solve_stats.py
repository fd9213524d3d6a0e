"""The IPOPT statistics helpers count what IPOPT's log says (predyn.solve.stats)."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.solve import IpoptSolver
from predyn.solve.stats import (
    factorization_wall,
    function_stats,
    line_search_starts,
    log_options,
    parse_ipopt_log,
    perturbed_iterations,
    summarize,
)
from predyn.transcription.base import NLP

LOG = """\
Calling MUMPS-1 for symbolic factorization.
Calling MUMPS-2 for numerical factorization.
Number of doubles for MUMPS to hold factorization (INFO(9)) = 4461911
Number of trial factorizations performed: 1
Calling MUMPS-2 for numerical factorization.
Calling MUMPS-2 for numerical factorization.
Calling MUMPS-2 for numerical factorization.
Number of doubles for MUMPS to hold factorization (INFO(9)) = 4463723
Number of trial factorizations performed: 3
Timing Statistics:

OverallAlgorithm....................:      2.500 (sys:      0.100 wall:      2.600)
 StdAugSystemSolverMultiSolve.......:      1.000 (sys:      0.000 wall:      1.200)
 LinearSystemSymbolicFactorization..:      0.100 (sys:      0.000 wall:      0.100)
 LinearSystemFactorization..........:      0.000 (sys:      0.000 wall:      0.000)
 LinearSystemBackSolve..............:      0.200 (sys:      0.000 wall:      0.300)
  LinearSystemStructureConverterInit:      0.000 (sys:      0.000 wall:      0.000)
Function Evaluations................:      0.500 (sys:      0.000 wall:      0.500)
"""


def test_the_log_is_counted_and_its_timing_read() -> None:
    p = parse_ipopt_log(LOG)
    assert p["numeric_factorizations"] == 4
    assert p["symbolic_factorizations"] == 1
    assert p["search_directions"] == 2 and p["trial_factorizations"] == 4
    assert p["timing"]["OverallAlgorithm"] == {"cpu": 2.5, "wall": 2.6}
    assert p["timing"]["Function Evaluations"]["wall"] == 0.5
    assert "LinearSystemStructureConverterInit" in p["timing"]
    # MUMPS leaves LinearSystemFactorization at 0: the augmented solves less the rest
    assert factorization_wall(p["timing"]) == pytest.approx(1.2 - 0.3 - 0.1)
    assert parse_ipopt_log("")["timing"] == {}
    assert p["factor_doubles"] == 4463723  # the largest of the factorizations'
    assert parse_ipopt_log("")["factor_doubles"] is None


def test_casadi_stats_are_read() -> None:
    stats = {"n_call_nlp_f": 3, "t_wall_nlp_f": 0.5, "t_proc_nlp_f": 0.4,
             "iterations": {"regularization_size": [0.0, 1e-4, 0.0, 3e-5]}}
    f = function_stats(stats)
    assert f["nlp_f"] == {"calls": 3, "cpu_s": 0.4, "wall_s": 0.5}
    assert f["nlp_hess_l"]["calls"] == 0
    assert perturbed_iterations(stats) == 2
    s = summarize(LOG, stats, iterations=2)
    assert s["factorizations_per_iteration"] == 2.0
    assert s["s_per_factorization"] == pytest.approx(0.8 / 4)
    assert s["factor_doubles"] == 4463723
    assert summarize(None, stats, 0)["iterations"] == 0


def test_a_real_solve_is_counted(tmp_path) -> None:
    x = ca.MX.sym("x", 2)
    nlp = NLP(x=x, f=(x[0] - 1) ** 4 + x[0] * x[1], g=x[0] ** 2 + x[1] ** 2,
              lbx=np.array([-5.0, -5]), ubx=np.array([5.0, 5]),
              lbg=np.array([1.0]), ubg=np.array([4.0]),
              x0=np.array([0.5, 0.5]), constraint_groups={},
              unpack=lambda w: {})
    log = tmp_path / "ipopt.txt"
    res = IpoptSolver(options=log_options(log)).solve(nlp)
    s = summarize(log.read_text(), res.stats, res.iterations)
    assert res.iterations > 0 and s["search_directions"] >= res.iterations
    assert s["numeric_factorizations"] >= s["trial_factorizations"] >= res.iterations
    assert s["functions"]["nlp_hess_l"]["calls"] >= res.iterations


def test_the_first_trial_of_each_line_search_is_read() -> None:
    text = """--> Starting line search in iteration 0 <--
Starting checks for alpha (primal) = 7.12e-01
Starting checks for alpha (primal) = 3.56e-01
--> Starting line search in iteration 1 <--
Starting checks for alpha (primal) = 1.00e+00
--> Starting line search in iteration 2 <--
"""
    assert line_search_starts(text) == {0: 0.712, 1: 1.0}
    assert line_search_starts("") == {}


def test_a_step_cut_by_a_row_s_slack_is_seen(tmp_path) -> None:
    """min (x - 2)^2 with x <= 1 as a row, from x = 0: the Newton step to 2 crosses the row,
    so the fraction-to-the-boundary rule cuts the first step short of the full one."""
    x = ca.MX.sym("x", 1)
    nlp = NLP(x=x, f=(x[0] - 2) ** 2, g=x[0], lbx=np.array([-10.0]), ubx=np.array([10.0]),
              lbg=np.array([-np.inf]), ubg=np.array([1.0]), x0=np.array([0.0]),
              constraint_groups={}, unpack=lambda w: {})
    log = tmp_path / "ipopt.txt"
    res = IpoptSolver(options=log_options(log)).solve(nlp)
    starts = line_search_starts(log.read_text())
    assert res.success and res.x[0] == pytest.approx(1.0, abs=1e-6)
    assert sorted(starts) == list(range(res.iterations))
    assert all(0.0 < a <= 1.0 for a in starts.values())
    assert starts[0] < 1.0
