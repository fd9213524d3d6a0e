"""scripts/walk_probes.py: the probe that reads a walk folder for the DOF held on bounds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from predyn.cli import main
from predyn.solution import Solution
from tests.conftest import SMALL_WALK_SOLVER, load_script, sagittal_walk_data, write_config


def _walk_probes():  # noqa: ANN202 - the script as a module
    return load_script("walk_probes")


def test_at_bounds_reports_a_dof_pinned_by_a_declared_range(tmp_path: Path) -> None:
    """A trunk held to +-1 deg (declared) sits on a bound: at-bounds reports it with its range
    and the NLP's bounds, and reports no DOF that keeps clear of both of its bounds."""
    data = sagittal_walk_data(10, solver=SMALL_WALK_SOLVER,
                              joint_ranges={"l5s1_flexion": [-1.0, 1.0]})
    config = write_config(tmp_path, data, "held.yaml")
    assert main(["predict", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    step = Solution.load(tmp_path / "out")
    probes = _walk_probes()
    rows = probes.at_bounds(tmp_path / "out")
    assert "l5s1_flexion" in rows
    row = rows["l5s1_flexion"]
    assert row["bounds_deg"] == [-1.0, 1.0]
    assert -1.0 - 1e-6 <= row["range_deg"][0] <= row["range_deg"][1] <= 1.0 + 1e-6
    assert 0.0 < row["share_of_points_at_bound"] <= 1.0
    # every DOF not reported keeps clear of its bounds by the probe's margin
    pred = probes.walk_of(tmp_path / "out")
    names = pred.skeleton.dof_names
    for i in pred.skeleton.rotational_dofs:
        if names[i] in rows:
            continue
        q = np.degrees(step.q[i])
        assert q.min() - np.degrees(pred.problem.bounds.q_lower[i]) >= probes.AT_BOUND_DEG
        assert np.degrees(pred.problem.bounds.q_upper[i]) - q.max() >= probes.AT_BOUND_DEG


def test_girdle_load_is_the_arm_s_weight_moment_at_the_clavicle(tmp_path: Path,
                                                                monkeypatch) -> None:
    """The clavicle torque that holds an arm still: equal for the walk's posture and the
    hanging arm when the arm already hangs; larger when the arm is held out sideways."""
    from tests import validation_synthetic as syn

    probes = _walk_probes()
    abducted = syn.write_synthetic_walk(tmp_path / "abducted") / "cycle"  # 6-10 deg out
    for part in ("shoulder_flexion", "shoulder_abduction", "elbow"):
        monkeypatch.setattr(syn, part, lambda p: 0.0 * p)
    hanging = syn.write_synthetic_walk(tmp_path / "hanging") / "cycle"
    out, down = probes.girdle_load(abducted), probes.girdle_load(hanging)
    for side in ("left", "right"):
        assert down[side]["static_at_posture_mean_abs_Nm"] == \
            pytest.approx(down[side]["static_arm_hanging_mean_abs_Nm"], rel=1e-9)
        assert down[side]["static_arm_hanging_mean_abs_Nm"] > 1.0  # an arm weighs on it
        assert out[side]["static_at_posture_mean_abs_Nm"] > \
            out[side]["static_arm_hanging_mean_abs_Nm"] + 0.1
        assert out[side]["active_mean_abs_Nm"] == 0.0  # the synthetic walk's clavicles


def test_yaw_chain_sums_the_axial_rotations(tmp_path: Path) -> None:
    """A pelvis turning +-10 deg with a still spine, neck and head: the thorax and the head
    turn with it, the spine and the neck not at all."""
    from tests import validation_synthetic as syn

    folder = syn.write_synthetic_walk(tmp_path / "w", pelvis={"pelvis_rotation": 10.0})
    rows = _walk_probes().yaw_chain(folder / "cycle")
    assert rows["pelvis"]["range_deg"] == pytest.approx(20.0, abs=0.5)
    for still in ("spine", "neck and head"):
        assert rows[still]["range_deg"] == 0.0
    for carried in ("thorax", "head"):
        assert rows[carried] == rows["pelvis"]


def test_springs_go_on_the_named_dof_only(tmp_path: Path, monkeypatch) -> None:
    """with_springs: a tuple names the DOF exactly (the spine levels' rotations, not the
    hips' or the pelvis'), a string matches part of a name; the springs are in place while
    the walk is predicted and gone after."""
    from predyn.skeleton.human55 import human55_dofs
    from predyn.task import passive as passive_task

    probes = _walk_probes()
    dofs = [d.name for d in human55_dofs()]
    seen: dict[str, dict[str, float]] = {}

    def fake_predict(config, out, changes):  # noqa: ANN001, ANN202
        joints = passive_task.human55_passive_joints(dofs)
        seen[out.name] = {p.dof: p.stiffness for p in joints}
        return {}

    monkeypatch.setattr(probes, "predict", fake_predict)
    probes.with_springs(tmp_path, probes.SPINE_ROTATIONS, (75.0,), "{:g}")
    sprung = {d for d, k in seen["k75"].items() if k == 75.0}
    assert sprung == set(probes.SPINE_ROTATIONS) and len(sprung) == 4
    probes.with_springs(tmp_path, "_hip_rotation", (20.0,), "{:g}")
    assert {d for d, k in seen["k20"].items() if k == 20.0} == {"left_hip_rotation",
                                                                  "right_hip_rotation"}
    assert all(p.stiffness != 75.0 for p in passive_task.human55_passive_joints(dofs))


def test_trunk_intrusions_find_an_arm_swung_into_the_trunk(tmp_path: Path,
                                                           monkeypatch) -> None:
    """arm-clearance: the synthetic walk's arms, held out 6-10 deg, stay outside the trunk;
    adducted 25 deg with the elbows straight, the wrists are inside it all the cycle, near
    the pelvis's midline."""
    from predyn.config import load_config
    from predyn.tasks.walk import run as walk
    from tests import validation_synthetic as syn
    from tests.conftest import human55_walk_data

    probes = _walk_probes()
    pred = walk.build(load_config(write_config(tmp_path, human55_walk_data(4), "w.yaml")),
                      None, log=None)
    out = probes.trunk_intrusions(pred, Solution.load(
        syn.write_synthetic_walk(tmp_path / "out") / "cycle"))
    assert set(out) == {"left_forearm", "left_hand", "right_forearm", "right_hand"}
    for point, row in out.items():
        assert row["least"] >= 1.0 and row["share_inside"] == 0.0, point
        assert row["pelvis_frame_m"][1] * (1 if point.startswith("left") else -1) > 0.1
    monkeypatch.setattr(syn, "shoulder_abduction", lambda p: -25.0 + 0.0 * p)
    monkeypatch.setattr(syn, "elbow", lambda p: 0.0 * p)
    inside = probes.trunk_intrusions(pred, Solution.load(
        syn.write_synthetic_walk(tmp_path / "in") / "cycle"))
    for side in ("left", "right"):
        row = inside[f"{side}_hand"]
        assert row["least"] < 0.5 and row["share_inside"] == 1.0
        assert abs(row["pelvis_frame_m"][1]) < 0.06


def test_arm_prices_change_only_the_arms_below_the_girdle(tmp_path: Path,
                                                          monkeypatch) -> None:
    """arm-prices: 1000 on all seven arm DOF, or on the forearm and wrist alone (PredSim's
    four actuated DOF keep the shipped per-N m price); every other weight is the config's."""
    from predyn.config.loader import read_yaml

    probes = _walk_probes()
    shipped = read_yaml(probes.WALK)["measure"]["joint_weights"]
    seen: dict[str, dict[str, float]] = {}

    def fake_predict(config, out, changes):  # noqa: ANN001, ANN202
        seen[out.name] = changes["measure.joint_weights"]
        return {}

    monkeypatch.setattr(probes, "predict", fake_predict)
    probes.arm_prices(tmp_path)
    changed = {name: {k for k in shipped if w[k] != shipped[k]} for name, w in seen.items()}
    forearm_wrist = {"left_elbow_pronation", "left_wrist_flexion", "left_wrist_deviation"}
    assert changed["x1000"] == set(probes.PREDSIM_ARM_DOFS) | forearm_wrist
    assert changed["welded_x1000"] == forearm_wrist
    assert all(seen["x1000"][k] == 1000.0 for k in changed["x1000"])
    assert all(set(w) == set(shipped) for w in seen.values())


def test_the_ground_turns_the_body_by_its_fore_aft_forces_on_the_feet_s_width() -> None:
    """ground-yaw: feet 0.2 m apart, the trailing (left) one pushing 100 N forward, the
    leading one braking 100 N: 2 x 0.1 m x 100 N = 20 N m clockwise (seen from above), twice
    that with the feet twice as wide; a lateral force on a point ahead of the CoM turns it
    the other way; vertical forces do not turn it."""
    probes = _walk_probes()
    com = np.array([[0.0], [0.0], [0.9]])

    def moment(width: float, fy: float = 0.0) -> dict[str, float]:
        points = np.array([[[-0.3, 0.3]], [[width / 2, -width / 2]], [[0.0, 0.0]]])
        forces = np.array([[[100.0, -100.0]], [[0.0, fy]], [[400.0, 300.0]]])
        return {k: float(v[0]) for k, v in probes.yaw_moment_parts(points, forces,
                                                                     com).items()}

    assert moment(0.2) == pytest.approx({"fore-aft forces": -20.0, "lateral forces": 0.0,
                                         "both": -20.0})
    assert moment(0.4)["fore-aft forces"] == pytest.approx(-40.0)
    turned = moment(0.2, fy=50.0)  # 50 N to the left at 0.3 m ahead of the CoM
    assert turned["lateral forces"] == pytest.approx(15.0)
    assert turned["both"] == pytest.approx(-5.0)


def test_midpoint_smoothing_changes_the_one_transcription_key(tmp_path: Path,
                                                              monkeypatch) -> None:
    """midpoint-smoothing: one walk per weight, each with only the smoothing's key set."""
    probes = _walk_probes()
    seen: dict[str, dict[str, object]] = {}

    def fake_predict(config, out, changes):  # noqa: ANN001, ANN202
        seen[out.name] = changes
        return {}

    monkeypatch.setattr(probes, "predict", fake_predict)
    monkeypatch.setattr(probes, "vgrf_maxima_at", lambda folder: [])
    rows = probes.midpoint_smoothing(tmp_path)
    assert len(rows) == len(probes.MIDPOINT_SMOOTHINGS) >= 2
    assert 1.0 not in probes.MIDPOINT_SMOOTHINGS  # (the shipped weight is the reference)
    for w in probes.MIDPOINT_SMOOTHINGS:
        assert seen[f"midpoint_smoothing_{w:g}"] == {"transcription.midpoint_smoothing": w}


def test_toe_price_prices_the_toe_as_the_arms_and_nothing_else(tmp_path: Path,
                                                              monkeypatch) -> None:
    """toe-price: the toe's weight 959 (50/150)^2 (the arms' per N m price on its 50 N m),
    every other weight the config's; one run from the library entry, one cold."""
    from predyn.config.loader import read_yaml

    probes = _walk_probes()
    shipped = read_yaml(probes.WALK)["measure"]["joint_weights"]
    seen: dict[str, tuple[dict, object]] = {}

    def fake_predict(config, out, changes, start=None):  # noqa: ANN001, ANN202
        seen[out.name] = (changes, start)
        return {}

    monkeypatch.setattr(probes, "predict", fake_predict)
    probes.toe_price(tmp_path)
    assert probes.TOE_PRICE == pytest.approx(106.56, abs=0.01)
    for changes, _ in seen.values():
        assert changes["measure.joint_weights"] == {**shipped, "left_toe_flexion":
                                                    probes.TOE_PRICE}
    assert seen["library"][1].name == "human55_walk_1.3" and seen["cold"][1] is None
    assert seen["cold"][0]["solver.initial_guess"] == "sagittal"


def test_feet_between_nodes_reads_a_folder_alone(tmp_path: Path) -> None:
    """feet-between-nodes: the least foot distance at the collocation points is the
    contact element's own positions' (the walk built again), the lowest height between
    nodes is no higher than at the nodes, and the largest |q''| is the solution's."""
    config = write_config(tmp_path, sagittal_walk_data(10, solver=SMALL_WALK_SOLVER), "w.yaml")
    assert main(["predict", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    probes = _walk_probes()
    rows = probes.feet_between_nodes(tmp_path / "out")
    step = Solution.load(tmp_path / "out")
    pred = probes.walk_of(tmp_path / "out")
    x = pred.contact.positions_at(step.q)  # (3, collocation points, contact points)
    left, right = pred.contact.group_indices("left"), pred.contact.group_indices("right")
    apart = min(np.linalg.norm(x[:, j, a] - x[:, j, b]) for j in range(x.shape[1])
                for a in left for b in right)
    feet = rows["contact points"]
    assert feet["least_distance_m"] == pytest.approx(apart, abs=1e-9)
    assert feet["least_lateral_gap_m"] <= feet["least_distance_m"] + 1e-12
    assert feet["lowest_height_between_nodes_m"] <= float(x[2].min()) + 1e-9
    k = step.dof_names.index(rows["accelerations"]["dof"])
    assert rows["accelerations"]["largest_rad_s2"] == pytest.approx(np.abs(step.a).max())
    assert np.abs(step.a[k]).max() == pytest.approx(np.abs(step.a).max())


def test_a_walk_studies_row_is_a_folder_the_probes_read(tmp_path: Path) -> None:
    """walk_studies.py writes the config each row was solved from into the row's folder
    (its model path absolute), so the probes build that walk again from the folder alone."""
    studies = load_script("walk_studies")
    data = sagittal_walk_data(8, solver=SMALL_WALK_SOLVER)
    data["model"] = "../models/sagittal.urdf"  # as the shipped config names it
    config = Path(__file__).resolve().parents[1] / "configs" / "walk_sagittal.yaml"
    row = studies.predict(config, data, tmp_path / "row")
    assert row["converged"]
    pred = _walk_probes().walk_of(tmp_path / "row")
    assert pred.study.transcription.nodes == 8
    assert Path(str(pred.config.model)).is_absolute()


def test_leg_distance_of_a_sagittal_walk_is_its_hip_width(tmp_path: Path) -> None:
    """leg-distance on the sagittal model, whose legs move in two parallel planes: the
    shanks never come closer than the planes' distance and reach it where the swing shank
    passes the stance one; the knees and ankles are never closer either."""
    import pinocchio as pin

    config = write_config(tmp_path, sagittal_walk_data(10, solver=SMALL_WALK_SOLVER), "w.yaml")
    assert main(["predict", str(config), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    rows = _walk_probes().leg_distance(tmp_path / "out", samples=401)
    step = Solution.load(tmp_path / "out")
    model = pin.buildModelFromUrdf(str(step.model_path))
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    width = abs(data.oMf[model.getFrameId("left_shank")].translation[1]
                - data.oMf[model.getFrameId("right_shank")].translation[1])
    assert rows["shanks"]["least_distance_m"] == pytest.approx(width, abs=2e-3)
    assert rows["shanks"]["least_distance_m"] >= width - 1e-9
    assert 0.0 < rows["shanks"]["at_s"] < step.final_time
    assert rows["joints"]["least_knee_distance_m"] >= width - 1e-9
    assert rows["joints"]["least_ankle_distance_m"] >= width - 1e-9


def test_vgrf_maxima_reads_a_compared_folder(tmp_path: Path) -> None:
    """vgrf-maxima: the stance maxima of the validation.json curve, where they are (a
    synthetic double hump at 15 and 45 % of the cycle, stance ending at 60 %)."""
    import json

    pct = np.arange(0.0, 100.5, 1.0)
    bw = np.where(pct <= 60.0, 1.1 * np.exp(-((pct - 15) / 7) ** 2)
                  + 1.1 * np.exp(-((pct - 45) / 7) ** 2) + 0.3 * np.sin(np.pi * pct / 60), 0.0)
    (tmp_path / "validation.json").write_text(json.dumps(
        {"curves": {"vgrf_bw": {"pct": pct.tolist(), "predicted": bw.tolist()}}}))
    rows = _walk_probes().vgrf_maxima(tmp_path)
    assert rows == {"vertical GRF maxima": {"count": 2, "at_pct": [15, 45]}}
