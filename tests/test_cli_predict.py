"""`predyn predict` on pendulum configs: success, bad input (exit 2), solver failure (exit 1)."""

import json
import shutil

import pytest

from predyn.cli import main
from tests.conftest import CONFIGS, MODELS

CASE1 = (CONFIGS / "pendulum" / "case1.yaml").read_text()


def _write(tmp_path, text):
    path = tmp_path / "task.yaml"
    path.write_text(text.replace("../../models/pendulum.urdf", str(MODELS / "pendulum.urdf")))
    return path


def test_predict_case1_writes_outputs(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["predict", str(CONFIGS / "pendulum" / "case1.yaml"), "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] and summary["angle_error"] < 0.01
    assert (out / "trajectories.csv").read_text().startswith("time[s],q_pivot[rad],v_pivot[rad/s]")
    text = capsys.readouterr().out
    assert "iter" in text and "objective" in text  # progress lines
    assert text.splitlines()[-2].startswith("converged")
    html = out / "motion.html"
    assert html.stat().st_size > 100_000 and f"wrote {html}" in text.splitlines()[-1]


@pytest.mark.parametrize("edit,key,expected", [
    (lambda t: t + "colour: blue\n", "colour", "unknown key"),
    (lambda t: t.replace("final_time: 0.43", "final_time: soon"), "horizon.final_time",
     "number"),
    (lambda t: t.replace("nodes: 40", "nodes: -3"), "transcription.nodes", "greater"),
    (lambda t: t + "state_responses:\n  - {time: 0.9, q: reference}\n",
     "state_responses.0.time", "inside the horizon"),
    (lambda t: t + "bounds:\n  tau: {pivot: [5, -5]}\n", "bounds.tau", "lower <= upper"),
    (lambda t: t + "bounds:\n  q: {elbow: [0, 1]}\n", "bounds.q.elbow",
     "model has no joint 'elbow'"),
    (lambda t: t.replace("q: [0.0], v: [0.0]", "q: [0.0, 1.0], v: [0.0]"),
     "boundary_conditions.0.q", "expected 1 values"),
    (lambda t: t.replace(str(MODELS / "pendulum.urdf"), "/nonexistent/robot.urdf"), "model",
     "not found"),
    (lambda t: t + "solver:\n  ipopt: {mumps_pivot_orderr: 5}\n",
     "solver.ipopt.mumps_pivot_orderr", "unknown option"),
    (lambda t: t + "solver:\n  ipopt: {mumps_pivot_order: 9}\n",
     "solver.ipopt.mumps_pivot_order", "out of its range"),
    # the terms' from_config: keys below the term's section, as written
    (lambda t: t.replace("measure: torque-square", "measure: {kind: torque-square, "
                         "joint_weights: {knee: 2}}"), "measure.joint_weights",
     "model has no joint 'knee'"),
    (lambda t: t.replace("measure: torque-square", "measure: [{kind: min-max}, {kind: "
                         "torque-square, joint_weights: {knee: 2}}]"),
     "measure.1.joint_weights", "model has no joint 'knee'"),
    (lambda t: t.replace("measure: torque-square", "measure: [{kind: min-max, weight: 2, "
                         "joint_weights: {pivot: 2}}]"), "measure.0.joint_weights",
     "unknown key"),
    (lambda t: t + "forces: [{kind: passive-moments, scale: -1}]\n", "forces.0.scale",
     "greater than or equal to 0"),
    (lambda t: t + "forces: [{kind: springs}]\n", "forces.0.kind",
     "expected 'passive-moments', got 'springs'"),
    (lambda t: t + "state_responses:\n  - {time: 0.2, q: {knee: 0.1}}\n",
     "state_responses.0.q", "model has no joint 'knee'"),
])
def test_bad_input_is_one_line_naming_file_and_key_exit_2(tmp_path, capsys, edit, key,
                                                          expected):
    path = _write(tmp_path, CASE1)
    path.write_text(edit(path.read_text()))
    out = tmp_path / "out"
    assert main(["predict", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert str(path) in err and key in err and expected in err
    assert not out.exists()


def test_missing_config_file_exit_2(tmp_path, capsys):
    assert main(["predict", str(tmp_path / "nope.yaml"), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "nope.yaml" in err and "not found" in err


def test_infeasible_problem_exit_1_keeps_last_iterate(tmp_path, capsys):
    text = CASE1.replace("transcription: {nodes: 40}",
                         "transcription: {nodes: 20}\nbounds:\n  tau: {pivot: [-0.001, 0.001]}\n"
                         "solver: {max_iterations: 200}")
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["predict", str(path), "--out", str(out), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "solver failed" in err and str(out) in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is False
    assert (out / "solution.npz").is_file()


def test_pendulum_command_selects_cases_and_measures(tmp_path, capsys):
    out = tmp_path / "p"
    assert main(["pendulum", "--out", str(out), "--case", "1", "--measure", "torque-square",
                 "--measure", "min-max"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [(r["case"], r["measure"]) for r in summary] == [(1, "torque-square"), (1, "min-max")]
    assert "torque-square" in capsys.readouterr().out
    shutil.rmtree(out)


def test_predict_export_writes_opensim_files(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["predict", str(CONFIGS / "pendulum" / "case1.yaml"), "--out", str(out),
                 "--quiet", "--no-html", "--export", "mot", "--export", "osim"]) == 0
    text = capsys.readouterr().out
    for name in ("model.osim", "coordinates.mot", "torques.sto"):
        assert f"wrote {out / 'export' / name}" in text
    mot = (out / "export" / "coordinates.mot").read_text()
    assert "inDegrees=yes" in mot and "time\tpivot" in mot


def test_export_of_a_folder_without_prediction_exits_2(tmp_path, capsys):
    assert main(["export", str(tmp_path), "--format", "mot"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "not a predyn output folder" in err


def test_an_identify_file_is_not_a_prediction(capsys):
    """``identify`` is a task of the table (its files validate like any task file), but
    ``predyn predict`` names the command that runs it instead of guessing."""
    path = CONFIGS / "identify" / "pendulum_case1.yaml"
    assert main(["predict", str(path), "--out", "unused"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err
    assert f"{path}: task: expected a prediction (trajectory, walk, stride)" in err
    assert "`predyn identify`" in err
