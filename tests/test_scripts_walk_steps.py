"""scripts/walk_steps.py: the fine solve of a refined walk again, each step's unknowns named."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from predyn.config.loader import CONFIG_COPY, config_from_data, write_config_copy
from predyn.solution import Solution
from predyn.tasks.walk import run as walk
from tests.conftest import SMALL_WALK_SOLVER, WALK_SAGITTAL_CONFIG, load_script, sagittal_walk_data


def _refined_run(tmp: Path) -> Path:
    """A sagittal walk on 8 intervals refined from 4, kept as bench_walk.py --keep keeps one."""
    data = sagittal_walk_data(8, solver=SMALL_WALK_SOLVER)
    data["transcription"] = {"nodes": 8, "first_nodes": 4}
    run = tmp / "run"
    write_config_copy(data, WALK_SAGITTAL_CONFIG, run / CONFIG_COPY)
    step = walk.run(config_from_data(data, run / CONFIG_COPY), run / "out", log=None,
                    cold=True, plots=False)
    assert step.converged and (run / "out" / walk.COARSE_DIR / "solution.npz").is_file()
    return run


def test_every_step_of_the_fine_solve_is_named_and_the_solve_is_the_cold_walk_s(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _refined_run(tmp_path)
    steps = load_script("walk_steps")
    assert steps.main([str(run), "--top", "3", "--json", str(tmp_path / "s.json")]) == 0
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert result == json.loads((tmp_path / "s.json").read_text())
    # the re-solve is the cold walk's own fine solve: the same optimum from the same start
    fine = Solution.load(run / "out")
    assert result["status"] == "Solve_Succeeded"
    assert result["objective"] == pytest.approx(fine.objective, rel=1e-9)
    assert result["iterations"] == fine.iterations == len(result["steps"])
    # (counted from the re-solve's own IPOPT log: one factorization per step at least)
    assert result["numeric_factorizations"] >= result["iterations"]
    assert (run / "steps_ipopt.txt").is_file()
    dofs = set(fine.dof_names)
    for step in result["steps"]:
        assert len(step["top"]) == 3
        # the named components are the step's largest, in order
        sizes = [abs(v) for _, v in step["top"]]
        assert sizes == sorted(sizes, reverse=True) and step["max"] == pytest.approx(sizes[0])
        for name, _ in step["top"]:
            kind, _, rest = name.partition(":")
            who, _, point = rest.rpartition("@")
            assert int(point) >= 0
            if kind in ("q", "v", "a", "tau"):
                assert who in dofs, name


def test_a_hold_is_declared_on_the_re_solve(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    run = _refined_run(tmp_path)
    steps = load_script("walk_steps")
    assert steps.main([str(run), "--top", "1", "--hold", "l5s1_flexion=-1,1"]) == 0
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    held = Solution.load(run / "steps")
    q = np.degrees(held.q[held.dof_names.index("l5s1_flexion")])
    assert result["holds"] == ["l5s1_flexion=-1,1"] and result["status"] == held.status
    assert q.min() >= -1.0 - 1e-6 and q.max() <= 1.0 + 1e-6
    free = np.degrees(Solution.load(run / "out").q[held.dof_names.index("l5s1_flexion")])
    assert np.ptp(free) > 2.0  # (the hold changed the walk: the free trunk moves more)


@pytest.mark.parametrize("hold", ["l5s1_flexion", "l5s1_flexion=1", "=1,2", "x=a,b"])
def test_a_bad_hold_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                     hold: str) -> None:
    run = tmp_path / "run"
    (run / "out" / walk.COARSE_DIR).mkdir(parents=True)
    (run / CONFIG_COPY).write_text("task: walk\n")
    (run / "out" / walk.COARSE_DIR / "solution.npz").write_bytes(b"")
    with pytest.raises(SystemExit) as exit_info:
        load_script("walk_steps").main([str(run), "--hold", hold])
    assert exit_info.value.code == 2
    assert "--hold: expected DOF=LO,HI" in capsys.readouterr().err


def test_a_folder_without_a_coarse_solve_is_a_usage_error(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exit_info:
        load_script("walk_steps").main([str(tmp_path)])
    assert exit_info.value.code == 2
    assert "expected config.yaml and out/coarse/solution.npz" in capsys.readouterr().err


def test_a_set_key_reaches_the_re_solve_and_the_steps_report_their_cut(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _refined_run(tmp_path)
    steps = load_script("walk_steps")
    assert steps.main([str(run), "--top", "1", "--limits", "2",
                       "--set", "solver.max_iterations=2"]) == 0
    result = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert result["sets"] == ["solver.max_iterations=2"]
    assert result["iterations"] == 2 and result["status"] == "Maximum_Iterations_Exceeded"
    for step in result["steps"]:
        assert 0.0 < step["alpha_max"] <= 1.0
        for name, linear, _ in step["limits"]:
            # a row of a named constraint group (not the fallback g[i]) or a named unknown's
            # bound, left with less than 20 %
            row = re.fullmatch(r"[a-z_]+\[\d+\]", name) and not name.startswith("g[")
            bound = re.fullmatch(r"(q|v|a|tau):\w+@\d+ \((lower|upper)\)", name)
            assert (row or bound) and linear < steps.LIMIT_FRACTION, name


def test_the_bounds_a_step_runs_into_are_named() -> None:
    """Outside the unit circle, x0^2 + x1^2 >= 1: from (1.1, 0) to (1.0, 0.5) the row's
    linearization falls below its bound (1.21 - 0.22 = 0.99) while the row rises to 1.25;
    x0 >= 0.98 keeps 0.02 / 0.12 of its distance."""
    import casadi as ca

    from predyn.transcription.base import NLP

    x = ca.MX.sym("x", 2)
    g = ca.vertcat(x[0] ** 2 + x[1] ** 2, x[0] - x[1])
    nlp = NLP(x=x, f=x[0], g=g, lbx=np.array([0.98, -5.0]), ubx=np.ones(2) * 5,
              lbg=np.array([1.0, 0.0]), ubg=np.array([np.inf, 0.0]), x0=np.zeros(2),
              constraint_groups={"outside": slice(0, 1), "line": slice(1, 2)},
              unpack=lambda w: {})
    limits = load_script("walk_steps").RowLimits(nlp)
    x0, x1 = np.array([1.1, 0.0]), np.array([1.0, 0.5])
    values = ca.Function("g", [x], [g])
    g0, g1 = (np.asarray(values(v)).reshape(-1) for v in (x0, x1))
    [(name, linear, real), (unknown, left, same)] = limits.closest(x0, x1, g0, g1, 3)
    assert name == "outside[0]"  # (the equality row is not an inequality)
    assert linear == pytest.approx(-0.01 / 0.21) and real == pytest.approx(0.25 / 0.21)
    assert unknown == "x[0] (lower)" and left == same == pytest.approx(0.02 / 0.12)
    assert len(limits.closest(x0, x1, g0, g1, 1)) == 1
    assert limits.closest(x0, x0, g0, g0, 3) == []  # no step, nothing closer


def test_a_bad_set_is_a_usage_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = tmp_path / "run"
    (run / "out" / walk.COARSE_DIR).mkdir(parents=True)
    (run / CONFIG_COPY).write_text("task: walk\n")
    (run / "out" / walk.COARSE_DIR / "solution.npz").write_bytes(b"")
    with pytest.raises(SystemExit) as exit_info:
        load_script("walk_steps").main([str(run), "--set", "arm_clearance"])
    assert exit_info.value.code == 2
    assert "--set: expected KEY=VALUE" in capsys.readouterr().err


def test_a_set_value_the_schema_refuses_is_one_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run = _refined_run(tmp_path)
    # (YAML reads 1e6 without a sign in its exponent as a string)
    code = load_script("walk_steps").main([str(run), "--set",
                                           "solver.ipopt.constr_mult_init_max=1e6"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert "solver.ipopt.constr_mult_init_max" in err[0] and "config.yaml" in err[0]
