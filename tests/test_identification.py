"""Identification of the performance measure (predyn.identification): the measure's
parametrization and h(p), reference readers, eps, the outer methods on the pendulum, the CLI's
bad input. The sagittal recovery test (~1 min) runs with PREDYN_SLOW=1."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
import yaml

from predyn.cli import main
from predyn.config import load_config
from predyn.errors import InputError
from predyn.identification import identify, prepare
from predyn.identification import reference as refs
from predyn.identification.config import ParametersConfig
from predyn.identification.outer import projected
from predyn.identification.parameters import MeasureParameters
from tests.conftest import CONFIGS

CASE1 = CONFIGS / "pendulum" / "case1.yaml"


@pytest.fixture(scope="module")
def client():
    from predyn.cluster import open_client

    with open_client(workers=2) as c:
        yield c


def _identify_file(tmp_path, **edits):
    data = yaml.safe_load((CONFIGS / "identify" / "pendulum_case1.yaml").read_text())
    data["predict"] = str(CASE1)
    for k, v in edits.items():
        data[k] = v
    path = tmp_path / "identify.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_terms_map_to_measures_zero_weights_dropped_min_time_frees_the_horizon():
    par = MeasureParameters.from_config(ParametersConfig(
        kind="terms", terms=["torque-square", "min-max", "min-time"]))
    base = load_config(CASE1)
    cfg = par.apply(base, np.array([1.0, 0.0, 0.0]))
    assert [m.kind for m in cfg.measures()] == ["torque-square"] and not cfg.horizon.free
    cfg = par.apply(base, np.array([0.5, 0.3, 0.2]))
    assert [(m.kind, m.weight) for m in cfg.measures()] == [
        ("torque-square", 0.5), ("min-max", 0.3), ("min-time", 0.2)]
    assert cfg.horizon.free and cfg.horizon.upper == 0.43


def test_joint_groups_weigh_every_dof_of_a_group_and_h_of_p():
    par = MeasureParameters.from_config(ParametersConfig(
        kind="joint-groups", groups={"hip": ["left_hip_flexion", "right_hip_flexion"],
                                     "knee": ["left_knee_flexion", "right_knee_flexion"]},
        upper={"hip": 0.8}))
    cfg = par.apply(load_config(CONFIGS / "walk_sagittal.yaml"), np.array([0.7, 0.3]))
    assert cfg.measure.joint_weights == {"left_hip_flexion": 0.7, "right_hip_flexion": 0.7,
                                         "left_knee_flexion": 0.3, "right_knee_flexion": 0.3}
    assert par.violation(par.full(np.array([0.9]))) == pytest.approx(0.1)
    assert par.violation(par.full(np.array([0.5]))) == 0.0
    # p = (1.2, -0.2): 0.4 above the hip bound, 0.2 below the knee one; the worst counts
    assert par.violation(par.full(np.array([1.2]))) == pytest.approx(0.4)
    assert np.allclose(projected(np.array([2.0, -1.0, 2.0])), [0.5, 0.0, 0.5])
    assert projected(np.array([-1.0, 0.0])) is None


def test_eps_is_eq3_and_its_residual_sums_to_it(tmp_path):
    t = np.linspace(0.0, 1.0, 201)
    (tmp_path / "ref.csv").write_text(
        "time_s,q_pivot,tau_pivot\n" + "\n".join(f"{x},{np.sin(x)},{1 + x}" for x in t))
    ref = refs.from_csv(tmp_path / "ref.csv")
    from predyn.solution import Solution

    tt = np.linspace(0.0, 1.0, 41)
    sol = Solution(t=tt, q=np.sin(tt)[None] * 1.1, v=np.cos(tt)[None] * 1.1,
                   a=-np.sin(tt)[None] * 1.1, tau=(1 + tt)[None], dof_names=["pivot"],
                   tau_names=["pivot"])
    c = refs.compare(sol, ref)
    # |0.1 sin t| integrated over |sin t| + |1 + t|: 0.1 (1 - cos 1) / ((1 - cos 1) + 1.5)
    expected = 0.1 * (1 - np.cos(1)) / ((1 - np.cos(1)) + 1.5)
    assert c.eps == pytest.approx(expected, rel=1e-3)
    assert c.angle == pytest.approx(0.1, rel=1e-3) and c.torque == pytest.approx(0, abs=1e-4)
    assert np.sum(np.abs(c.residual)) == pytest.approx(c.eps, rel=1e-3)
    c2 = refs.compare(sol, ref, angle_weight=1.0, torque_weight=0.0)
    assert c2.eps == pytest.approx(c2.angle, rel=1e-9)


def test_reference_readers_name_the_file_and_the_missing_dof(tmp_path):
    (tmp_path / "r.csv").write_text("percent,right_knee_flexion\n0,5\n50,10\n100,5\n")
    ref = refs.from_csv(tmp_path / "r.csv", angle_unit="deg")
    assert ref.axis == "percent" and ref.q["right_knee_flexion"][1] == pytest.approx(
        np.radians(10))
    with pytest.raises(InputError, match="r.csv: reference.dofs: no curve of DOF 'hip'"):
        refs.from_csv(tmp_path / "r.csv", dofs=["hip"])
    (tmp_path / "n.json").write_text(json.dumps({"curves": {"s": {
        "pct": [0, 50, 100], "knee_flexion": {"mean": [5, 60, 5]}}}}))
    ref = refs.from_normative(tmp_path / "n.json", "s", {"right_knee_flexion": "-knee_flexion"})
    assert ref.q["right_knee_flexion"][1] == pytest.approx(-np.radians(60))
    with pytest.raises(InputError, match="has no curve 'hip_flexion' for DOF"):
        refs.from_normative(tmp_path / "n.json", "s", {"right_hip_flexion": "hip_flexion"})
    with pytest.raises(InputError, match="no curve set 'x'"):
        refs.from_normative(tmp_path / "n.json", "x", {"right_hip_flexion": "hip_flexion"})


def test_pendulum_gauss_newton_beats_the_best_single_measure(tmp_path, client):
    path = _identify_file(tmp_path, method={"kind": "gauss-newton", "max_evaluations": 12})
    out = tmp_path / "out"
    result = identify(path, out, client=client, log=None)
    rec = json.loads((out / "identify.json").read_text())
    best_single = min(b["eps"] for b in rec["baselines"])
    torque_square = rec["baselines"][0]
    assert torque_square["p"]["torque-square"] == 1.0 and torque_square["eps"] == best_single
    assert result.best_eps <= best_single
    assert rec["best"]["eps"] == result.best_eps and rec["initial"]["eps"] > 10 * best_single
    # the best is the search's lowest eps (baselines are only compared with), and its p and
    # its index are the ones recorded for it
    searched = [e for e in rec["evaluations"] if e["stage"] != "baseline"]
    lowest = min(searched, key=lambda e: e["eps"])
    assert rec["best"]["evaluation"] == lowest["index"] and lowest["eps"] == result.best_eps
    assert lowest["p"] == list(result.best_p) == list(rec["best"]["p"].values())
    e = rec["evaluations"][-1]
    assert {"p", "eps", "angle_error", "torque_error", "status", "iterations",
            "wall_time_s", "warm_from"} <= set(e)
    assert any(e["warm_from"] is not None for e in rec["evaluations"])
    assert rec["iterations"] and (out / "convergence.png").stat().st_size > 10_000
    best = json.loads((out / "best" / "summary.json").read_text())
    assert best["converged"] and best["eps"] == pytest.approx(result.best_eps, rel=1e-3)


def test_failed_inner_solves_are_recorded_and_penalized_not_fatal(tmp_path, client):
    # 8 IPOPT iterations: torque-square alone converges (6), min-max (16) does not
    path = _identify_file(tmp_path, set={"solver.max_iterations": 8},
                          method={"kind": "nelder-mead", "max_evaluations": 6})
    result = identify(path, tmp_path / "out", client=client, log=None)
    rec = result.record
    failed = [e for e in rec["evaluations"] if e["penalized"]]
    assert failed and rec["failed_inner_solves"] == len(failed)
    assert all(e["eps"] == 10.0 and not e["converged"] for e in failed)
    assert all("Maximum_Iterations" in e["status"] for e in failed)
    torque_square, min_max = rec["baselines"][:2]
    assert torque_square["converged"] and torque_square["eps"] < 0.01
    assert not min_max["converged"] and min_max["eps"] == 10.0
    assert len(rec["evaluations"]) >= 6 and (tmp_path / "out" / "identify.json").is_file()


def test_warm_start_solves_the_same_nlp_as_the_cold_one():
    """The NLP's scales come from the cold guess, so a warm start at the same p lands on the
    cold solution (with scales from its own start it would solve another problem)."""
    from predyn.studies.point import predict

    setup = prepare(CONFIGS / "identify" / "pendulum_case1.yaml")
    cfg = setup.parameters.apply(setup.base, np.array([0.4, 0.4, 0.2]))
    cold = predict(cfg).solution
    warm = predict(cfg, start=cold).solution
    assert cold.converged and warm.converged
    assert warm.objective == pytest.approx(cold.objective, rel=1e-6)
    assert np.max(np.abs(warm.q - cold.q)) < 1e-5


@pytest.mark.parametrize("edit,key,expected", [
    ({"colour": "blue"}, "colour", "unknown key"),
    ({"parameters": {"kind": "terms", "terms": ["torque-square"]}}, "parameters",
     "at least two"),
    ({"reference": {"kind": "csv", "path": "ref.csv", "dofs": ["pivot", "elbow"]}},
     "reference.dofs", "no curve of DOF 'elbow'"),
    ({"reference": {"kind": "csv", "path": "nothere.csv"}}, "reference.path", "not found"),
    ({"method": {"kind": "newton"}}, "method.kind", "expected"),
])
def test_identify_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, edit, key,
                                                           expected):
    (tmp_path / "ref.csv").write_text("time_s,q_pivot\n0,0\n0.43,-2.4\n")
    path = _identify_file(tmp_path, **edit)
    out = tmp_path / "out"
    assert main(["identify", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err and expected in err
    assert not out.exists()


@pytest.mark.skipif(not os.environ.get("PREDYN_SLOW"), reason="~1 min; set PREDYN_SLOW=1")
def test_sagittal_recovery_of_known_joint_weights(tmp_path, client):
    """Predict with p* = (hip 0.5, knee 0.2, ankle 0.3), identify from uniform weights."""
    from predyn.studies.point import predict

    truth = load_config(CONFIGS / "identify" / "walk_sagittal_pstar.yaml")
    assert predict(truth, tmp_path / "pstar").solution.converged
    data = yaml.safe_load((CONFIGS / "identify" / "walk_sagittal_recovery.yaml").read_text())
    data["predict"] = str(CONFIGS / "walk_sagittal.yaml")
    data["reference"]["path"] = str(tmp_path / "pstar")
    path = tmp_path / "recovery.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result = identify(path, tmp_path / "out", client=client, log=None)
    p = dict(zip(result.names, result.best_p, strict=True))
    assert max(abs(p["hip"] - 0.5), abs(p["knee"] - 0.2), abs(p["ankle"] - 0.3)) < 0.05
    assert result.best_eps < 1e-3
    assert result.record["initial"]["eps"] > 0.1
