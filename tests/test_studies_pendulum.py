"""The paper's qualitative findings of the pendulum study, as numbers (sec. 6)."""

import json

import pytest

from predyn.studies.pendulum import run_study


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("pendulum")
    records = run_study(out, log=None)
    return out, {(r.case, r.measure): r for r in records}


def test_all_sixteen_predictions_run_and_are_summarized(study):
    out, rec = study
    assert len(rec) == 16
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary) == 16
    keys = {"case", "measure", "eps", "angle_error", "velocity_error", "torque_error",
            "objective", "final_time", "converged", "iterations", "solve_time_s"}
    assert all(set(r) == keys for r in summary)
    assert all(r["converged"] for r in summary)
    for case in (1, 2, 3, 4):
        for q in ("angle", "velocity", "torque"):
            assert (out / f"case{case}_{q}.png").stat().st_size > 10_000


def test_case1_torque_square_recovers_angle_velocity_and_torque(study):
    r = study[1][(1, "torque-square")]
    assert r.angle_error < 0.01
    assert r.velocity_error < 0.01
    assert r.torque_error < 0.05


def test_case1_min_max_recovers_angle_and_velocity_but_not_torque(study):
    r = study[1][(1, "min-max")]
    assert r.angle_error < 0.01 and r.velocity_error < 0.02
    assert r.torque_error > 0.2


def test_case1_min_time_and_constant_fail(study):
    mt, c = study[1][(1, "min-time")], study[1][(1, "constant")]
    assert mt.final_time < 0.5 * 0.43
    assert mt.eps > 1.0 and c.eps > 0.5
    assert c.angle_error > 0.1 and c.torque_error > 1.0


def test_boundary_conditions_alone_are_not_enough_for_the_oscillation(study):
    rec = study[1]
    assert rec[(2, "torque-square")].torque_error > 5 * rec[(1, "torque-square")].torque_error


def test_state_responses_bring_the_prediction_closer_to_the_truth(study):
    rec = study[1]
    e2, e3, e4 = (rec[(c, "torque-square")] for c in (2, 3, 4))
    assert e3.eps < e2.eps and e4.eps < e3.eps
    assert e3.torque_error < e2.torque_error and e4.torque_error < e3.torque_error
    # and the objective rises towards that of the true motion, which is not its optimum
    assert e2.objective < e3.objective < e4.objective
