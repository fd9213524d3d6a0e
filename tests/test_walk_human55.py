"""The 55-DOF walk: the NLP is well posed (fast); the full solve only with PREDYN_SLOW=1.

The full 55-DOF solve takes minutes on 2 cores (see docs/walking.md), so CI checks the
structure of its NLP instead: dimensions, a guess that respects the schedule, and an equality
Jacobian of full row rank (a rank-deficient one stops IPOPT with "error in step computation").
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from predyn.config import load_config
from predyn.skeleton.human55 import HUMAN55_DOF_GROUPS
from predyn.task.constraints.body_clearance import BodyClearance
from predyn.task.measures.excitation_square import ExcitationSquare
from predyn.tasks.walk import run as walk
from tests.conftest import (
    HUMAN55,
    WALK55_CONFIG,
    config_data,
    human55_walk_data,
    load_script,
    unused_free_unknowns,
    write_config,
)

pytestmark = pytest.mark.skipif(not HUMAN55.is_file(), reason="models/human55.urdf missing")


def _prediction(tmp: Path, nodes: int, **solver: object) -> walk.WalkPrediction:
    data = human55_walk_data(nodes)
    data["solver"] = {**data.get("solver", {}), "progress_every": 0, **solver}
    return walk.build(load_config(write_config(tmp, data, "walk55.yaml")), tmp / "out", log=None)


def test_nlp_is_well_posed(tmp_path: Path) -> None:
    pred = _prediction(tmp_path, nodes=4)
    assert pred.skeleton.nv == 55
    assert len(pred.problem.actuated) == 49  # the 6 pelvis DOF are unactuated
    guess = walk.kinematic_guess(pred)
    nlp = pred.study.transcription.transcribe(pred.problem, guess)
    # the guess: unloaded points carry no force, loaded points carry the body weight
    g0 = guess(np.linspace(0, pred.step_time, 9))
    F = g0[pred.contact.name]
    loaded = pred.contact.loaded(9)
    assert np.all(F[np.repeat(~loaded, 3, axis=0)] == 0)
    np.testing.assert_allclose(F[2::3].sum(axis=0), pred.skeleton.body_weight)
    # the equality constraints have a Jacobian of full row rank at a generic point
    eq = np.flatnonzero(nlp.lbg == nlp.ubg)
    free = np.flatnonzero(nlp.lbx < nlp.ubx)
    J = ca.Function("J", [nlp.x], [ca.jacobian(nlp.g, nlp.x)])
    x = nlp.x0 + 0.01 * np.random.default_rng(0).normal(size=nlp.x0.size)
    J_ref = np.asarray(J(x).full())
    A = J_ref[eq][:, free]
    sv = np.linalg.svd(A, compute_uv=False)
    assert sv[-1] > 1e-9 * sv[0]
    # the Jacobian and Hessian IPOPT gets, assembled from per-point blocks (the RNEA's
    # analytical derivatives, the pelvis quaternion's by AD), are CasADi's to rounding
    J_blocks = nlp.info["jac_g"](x, np.zeros(0))[1].full()
    assert np.max(np.abs(J_blocks - J_ref)) <= 1e-11 * np.max(np.abs(J_ref))
    lam = np.random.default_rng(1).normal(size=nlp.g.shape[0])
    lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", nlp.g.shape[0])
    H_ref = ca.Function("H", [nlp.x, lf, lg], [ca.triu(ca.hessian(
        lf * nlp.f + ca.dot(lg, nlp.g), nlp.x)[0])])(x, 0.7, lam).full()
    H_blocks = nlp.info["hess_lag"](x, np.zeros(0), 0.7, lam).full()
    assert np.max(np.abs(H_blocks - H_ref)) <= 1e-10 * np.max(np.abs(H_ref))
    # and no free unknown enters nothing (a singular KKT matrix at every iterate)
    assert unused_free_unknowns(nlp) == []
    # the lateral force row, ~0 in the guess, is scaled by the body weight, not by 1 N
    ty = pred.skeleton.dof_names.index("pelvis_ty")
    weight = pred.skeleton.body_weight
    assert nlp.info["eom_scale_flat"][ty] == pytest.approx(weight, rel=1e-6)


@pytest.mark.parametrize("rule", ["shipped", "in order"])
def test_stance_rows_are_as_well_conditioned_whichever_way_the_body_faces(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, rule: str) -> None:
    # The stance rows of a loaded set are chosen once, at the guess's pose. Rows that fix a
    # flat foot's yaw through a short lever (the heel's and the first metatarsal's fore-aft
    # rows, 3 cm apart sideways: the previous version's rows in their order, bench_walk's
    # in-order-rows) lose rank when the foot turns out by ~10 deg, and IPOPT's multipliers
    # on them then grew to 3e8 in the cold walk (docs/walking.md, Speed).
    if rule == "in order":
        from predyn.task.contact import element

        monkeypatch.setattr(element, "independent_rows",
                            load_script("bench_walk").in_order_rows)
    pred = _prediction(tmp_path, nodes=12)
    nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
    rows = nlp.constraint_groups["contact_stance"]
    # the rows as the contact element labels them: one normal row per loaded point (but
    # the last point's, the mirror's image of the first's), horizontal ones besides
    q0 = nlp.unpack(nlp.x0)["q"]
    loaded = pred.contact.loaded(q0.shape[1])
    labels = pred.contact.stance_rows(loaded, q0)
    assert len(labels) == rows.stop - rows.start
    assert sum(c == 2 for _, _, c, _ in labels) == loaded[:, :-1].sum()
    free = np.flatnonzero(nlp.lbx < nlp.ubx)
    J = ca.Function("J", [nlp.x], [ca.jacobian(nlp.g[rows], nlp.x)])
    scale = nlp.unpack(np.ones(nlp.x0.size))["q"]
    at = np.rint(nlp.unpack(np.arange(nlp.x0.size, dtype=float))["q"] / scale).astype(int)
    yaw = pred.skeleton.dof_names.index("pelvis_rotation")

    def least_singular_value(turn_deg: float) -> float:
        x = np.array(nlp.x0, float)
        x[at[yaw]] += np.radians(turn_deg) / scale[yaw]
        return np.linalg.svd(np.asarray(J(x).full())[:, free], compute_uv=False)[-1]

    facing = least_singular_value(0.0)
    assert facing > 0.1
    worst = min(least_singular_value(t) for t in (-20.0, -15.0, -10.0, -5.0, 5.0, 10.0, 20.0))
    if rule == "shipped":
        assert worst > 0.8 * facing  # 0.2095 at every turn
    else:
        assert worst < 0.5 * facing  # 0.075 at -15 deg against 0.20 facing forward


def test_the_arms_are_kept_outside_the_trunk(tmp_path: Path) -> None:
    """arm_clearance: true: a row per elbow and wrist at every point but the last (the
    mirror's image of the first), >= 1; off (the schema's default; the shipped 55-DOF walks
    set it), no rows but the check kept for the summary; the kinematic guess's hanging arms
    satisfy them."""
    from predyn.skeleton.human55 import arm_trunk_clearances

    data = human55_walk_data(4, arm_clearance=True)
    data["solver"] = {**data.get("solver", {}), "progress_every": 0}
    pred = walk.build(load_config(write_config(tmp_path, data, "on.yaml")), tmp_path / "on",
                      log=None)
    guess = walk.kinematic_guess(pred)
    nlp = pred.study.transcription.transcribe(pred.problem, guess)
    rows = nlp.constraint_groups["body_clearance"]
    points = {c[0] for c in arm_trunk_clearances()}  # elbows and wrists
    assert len(points) == 4 and rows.stop - rows.start == 4 * (2 * 4 + 1 - 1)
    assert np.all(nlp.lbg[rows] == 1.0) and np.all(np.isinf(nlp.ubg[rows]))
    g0 = np.asarray(ca.Function("g", [nlp.x], [nlp.g])(nlp.x0)).ravel()
    assert g0[rows].min() >= 1.0
    data = human55_walk_data(4, arm_clearance=False)
    data["solver"] = {**data.get("solver", {}), "progress_every": 0}
    off = walk.build(load_config(write_config(tmp_path, data, "off.yaml")), tmp_path / "off",
                     log=None)
    assert not any(isinstance(c, BodyClearance) for c in off.problem.constraints)
    assert off.arm_check is not None and off.arm_check.points == pred.arm_check.points


def test_the_shanks_are_kept_apart_where_the_config_says(tmp_path: Path) -> None:
    """contact.min_shank_distance: two rows >= 1 at every point but the last, in the walk's
    NLP and in its relaxed first problem (they are not the feet's separation), recorded
    with the separation; 0 (the schema's default): no rows and the record as before; none
    on a planar model."""
    from predyn.task.constraints.shank_clearance import ShankClearance

    records = {}
    for d in (0.05, 0.0):
        data = human55_walk_data(4)
        data["contact"] = {**data["contact"], "foot_separation": "distance",
                           "foot_separation_last": True, "min_shank_distance": d}
        data["solver"] = {**data.get("solver", {}), "progress_every": 0}
        cfg = load_config(write_config(tmp_path, data, f"shank_{d}.yaml"))
        pred = walk.build(cfg, tmp_path / "o", log=None)
        records[d] = cfg.contact.separation_record()
        mine = [c for c in pred.problem.constraints if isinstance(c, ShankClearance)]
        if not d:
            assert not mine
            continue
        assert [c.distance for c in mine] == [0.05]
        assert mine[0] in pred.study.relaxed_first.problem.constraints
        nlp = pred.study.transcription.transcribe(pred.problem, walk.kinematic_guess(pred))
        rows = nlp.constraint_groups["shank_clearance"]
        assert rows.stop - rows.start == 2 * (2 * 4 + 1 - 1)
        assert np.all(nlp.lbg[rows] == 1.0) and np.all(np.isinf(nlp.ubg[rows]))
    assert records[0.05] == {**records[0.0], "min_shank_distance_m": 0.05}
    assert "min_shank_distance_m" not in records[0.0]
    # a planar model's legs move in parallel planes: no rows, as no feet's separation
    from tests.conftest import sagittal_walk_data

    data = sagittal_walk_data(4)
    data["contact"] = {**data.get("contact", {}), "min_shank_distance": 0.05}
    planar = walk.build(load_config(write_config(tmp_path, data, "planar.yaml")),
                        tmp_path / "p", log=None)
    assert not any(isinstance(c, ShankClearance) for c in planar.problem.constraints)


def test_a_separation_imposed_last_solves_each_nlp_without_it_first(tmp_path: Path) -> None:
    """contact.foot_separation_last: the walk's NLP has a relaxed first problem, the same
    but for the separation rows; the stages before it (the arms held, a coarse mesh) leave
    the rows out altogether; without the key the study has no relaxed problem."""
    for last in (True, False):
        data = human55_walk_data(4)
        data["contact"] = {**data["contact"], "foot_separation": "distance",
                           "foot_separation_last": last}
        data["solver"] = {**data.get("solver", {}), "progress_every": 0}
        cfg = load_config(write_config(tmp_path, data, f"last_{last}.yaml"))
        pred = walk.build(cfg, tmp_path / "o", log=None)
        assert (pred.study.relaxed_first is not None) is last
        deferred = walk.separation_deferred(cfg)
        held = walk.arms_held_prediction(pred, None, None)
        assert held.study.relaxed_first is None
        assert held.contact.separates() is not last
        if not last:
            assert deferred is cfg
            continue
        assert deferred.contact.min_foot_distance == 0.0
        assert not deferred.contact.foot_separation_last
        relaxed = pred.study.relaxed_first.problem
        [contact] = [f for f in relaxed.forces if f.name == pred.contact.name]
        assert not contact.separates() and pred.contact.separates()
        guess = walk.kinematic_guess(pred)
        a = pred.study.transcription.transcribe(relaxed, guess)
        b = pred.study.transcription.transcribe(pred.problem, guess)
        assert a.x.shape == b.x.shape
        assert set(b.constraint_groups) - set(a.constraint_groups) == {"foot_distance"}


def test_the_arms_held_config_declares_hanging_arms_and_keeps_the_config_s_ranges(
        tmp_path: Path) -> None:
    data = human55_walk_data(4, joint_ranges={"left_elbow_flexion": [5.0, 40.0]})
    cfg = load_config(write_config(tmp_path, data, "w.yaml"))
    held = walk.arms_held_config(cfg)
    assert held.joint_ranges["left_elbow_flexion"] == (5.0, 40.0)  # the config's own
    assert held.joint_ranges["left_shoulder_flexion"] == walk.ARMS_HELD["left_shoulder_flexion"]
    assert "right_shoulder_flexion" not in held.joint_ranges  # a step: the twin applies
    both = walk.arms_held_config(cfg, both_sides=True)  # a stride's ranges have no twins
    assert both.joint_ranges["right_shoulder_abduction"] == (-10.0, 30.0)
    assert cfg.joint_ranges == {"left_elbow_flexion": (5.0, 40.0)}  # the config unchanged
    # the held walk's bounds: both arms within the ranges, the rest of the model as it was
    pred = walk.build(held, tmp_path / "o", log=None)
    free = walk.build(cfg, tmp_path / "f", log=None)
    names = pred.skeleton.dof_names
    for side in ("left", "right"):
        i = names.index(f"{side}_shoulder_abduction")
        assert np.degrees(pred.problem.bounds.q_upper[i]) == pytest.approx(30.0)
        assert np.degrees(free.problem.bounds.q_upper[i]) > 30.0
    j = names.index("left_hip_flexion")
    assert pred.problem.bounds.q_upper[j] == free.problem.bounds.q_upper[j]


def test_the_held_arms_are_priced_dear_and_nothing_else_is(tmp_path: Path) -> None:
    """The held solve prices each arm DOF below the girdle at least HELD_ARM_PRICE, both
    sides named alike (a walk's weights act on twins), but for the long-axis rotations
    (HELD_AT_CONFIG_PRICE); a dearer price of the config's, the clavicles' and the legs'
    weights stay as they are."""
    data = human55_walk_data(4)
    data["measure"] = {**data.get("measure", {}), "kind": "effort",
                       "joint_weights": {"left_shoulder_flexion": 400.0,
                                         "right_wrist_flexion": 5000.0,
                                         "left_hip_flexion": 2.0}}
    cfg = load_config(write_config(tmp_path, data, "w.yaml"))
    weights = walk.arms_held_config(cfg).joint_weights()
    assert weights["left_shoulder_flexion"] == weights["right_shoulder_flexion"] == 1000.0
    assert weights["left_wrist_flexion"] == weights["right_wrist_flexion"] == 5000.0
    assert weights["left_elbow_flexion"] == weights["right_elbow_flexion"] == 1000.0
    for rotation in ("elbow_pronation", "shoulder_rotation"):  # (the config's price: 1)
        assert f"left_{rotation}" not in weights and f"right_{rotation}" not in weights
    assert weights["left_hip_flexion"] == 2.0 and "right_hip_flexion" not in weights
    assert not any("clavicle" in dof for dof in weights)
    assert cfg.joint_weights()["left_shoulder_flexion"] == 400.0  # the config unchanged
    pred = walk.build(walk.arms_held_config(cfg), tmp_path / "o", log=None)  # a valid walk
    effort = next(m for _, m in pred.problem.measure.terms if isinstance(m, ExcitationSquare))
    names = [pred.skeleton.dof_names[i] for i in pred.problem.actuated]
    assert effort.weights[names.index("right_elbow_flexion")] == 1000.0
    assert effort.weights[names.index("left_clavicle_elevation")] == 1.0


def test_a_stride_s_stages_are_strides(tmp_path: Path) -> None:
    """The sagittal stage and the arms-held solve of a stride are strides (its own config
    kind, its torque capacities of DOF the sagittal model has); both arms held."""
    from predyn.tasks.stride.schema import StrideConfig

    data = config_data(WALK55_CONFIG.parent / "stride_weak_ankle.yaml")
    data["model"] = str(HUMAN55)
    data["transcription"] = {"nodes": 8}
    data["torque_capacity"] = {**data["torque_capacity"], "left_elbow_flexion": 0.5}
    cfg = load_config(write_config(tmp_path, data, "s.yaml"))
    pred = walk.build(cfg, tmp_path / "o", log=None)
    stage = walk.sagittal_stage_config(cfg, pred)
    assert isinstance(stage, StrideConfig)
    assert stage.torque_capacity == {"right_ankle_flexion": 0.4}  # no elbow there
    held = walk.arms_held_config(cfg, both_sides=pred.is_stride)
    assert isinstance(held, StrideConfig) and held.torque_capacity == cfg.torque_capacity
    assert {"left_shoulder_flexion", "right_shoulder_flexion"} <= set(held.joint_ranges)


class _Held(Exception):
    pass


@pytest.mark.parametrize(("cold", "speed", "first_nodes"),
                         [(True, 1.3, None), (False, 0.9, None), (True, 1.3, 4)])
def test_a_walk_not_started_from_its_own_gait_holds_its_arms_first(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, cold: bool, speed: float,
        first_nodes: int | None) -> None:
    """human55 from the sagittal stage (--cold: the arms at rest; a task the library does
    not match: the entry's arms lent) is solved with the arms held first; on the coarse
    mesh of a refinement the held solve is the end (the fine mesh releases the arms)."""
    from predyn.tasks.walk import library as gait_library

    reached: list[tuple[str, bool, bool]] = []

    def held(pred, guess, out, log, release=True, warm=False):  # noqa: ANN001, ANN202
        reached.append((pred.study.name, release, warm))
        raise _Held

    monkeypatch.setattr(walk, "solve_arms_held_first", held)
    data = human55_walk_data(4, speed=speed)
    data["solver"] = {**data["solver"], "progress_every": 0}
    if first_nodes is not None:
        data["transcription"] = {**data["transcription"], "nodes": 6,
                                 "first_nodes": first_nodes}
    pred = walk.build(load_config(write_config(tmp_path, data, "p.yaml")), None, log=None)
    assert gait_library.nearest(pred) is None or cold  # 0.9 m/s: no entry matches
    for held_warm in (False, True):
        with pytest.raises(_Held):
            walk.run(pred.config, tmp_path / "out", log=None, cold=cold, plots=False,
                     held_warm=held_warm)
    # (the stage converged; its motion starts the held solve warm only when asked)
    release = first_nodes is None
    assert reached == [("55-DOF model from the sagittal stage", release, False),
                       ("55-DOF model from the sagittal stage", release, True)]


def test_a_walk_ended_at_its_held_solve_is_reported_as_the_held_nlp(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """run(release_arms=False): the held solve is post-processed with the held prediction
    (its arm weights), a released one with the config's."""
    from types import SimpleNamespace

    data = human55_walk_data(4)
    data["solver"] = {**data["solver"], "progress_every": 0, "initial_guess": "pattern"}
    cfg = load_config(write_config(tmp_path, data, "p.yaml"))
    reported: list[dict] = []
    for held in (True, False):
        summary = {walk.ARMS_HELD_KEY: True} if held else {}
        monkeypatch.setattr(walk, "solve_from", lambda *a, s=summary, **k: SimpleNamespace(
            summary=dict(s)))
        monkeypatch.setattr(walk, "postprocess", lambda pred, step, out, t0, plots: (
            reported.append(pred.config.joint_weights()) or (step, None)))
        walk.run(cfg, tmp_path / "out", log=None, release_arms=not held)
    held_weights, own = reported
    assert held_weights["left_shoulder_flexion"] == walk.HELD_ARM_PRICE
    assert own == cfg.joint_weights()


def test_the_held_solve_ends_a_walk_that_does_not_release_its_arms(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """``solve_arms_held_first(release=False)``: the held solve, marked as held, and no
    solve of the walk's own NLP after it; with ``release`` the walk is solved from it."""
    from types import SimpleNamespace

    solved: list[str] = []

    def solution(name: str) -> SimpleNamespace:
        return SimpleNamespace(converged=True, summary={}, status="Solve_Succeeded",
                               iterations=3, solve_time_s=1.0, objective=0.1,
                               resampled_guess=lambda t: f"{name} at {t}")

    def study(name: str) -> SimpleNamespace:
        return SimpleNamespace(solve=lambda guess, **kw: solved.append(name) or solution(name))

    monkeypatch.setattr(walk, "arms_held_prediction",
                        lambda pred, out, log: SimpleNamespace(study=study("held")))
    monkeypatch.setattr(walk, "ground_start", lambda pred, guess: guess)
    pred = SimpleNamespace(study=study("walk"), horizon_time=0.5)
    first = walk.solve_arms_held_first(pred, "guess", None, None, release=False)
    assert solved == ["held"] and first.summary == {walk.ARMS_HELD_KEY: True}
    released = walk.solve_arms_held_first(pred, "guess", None, None)
    assert solved == ["held", "held", "walk"]
    assert walk.ARMS_HELD_KEY not in released.summary
    assert released.summary["earlier_solves"][-1]["stage"] == "the arms held"


def test_the_held_solve_starts_warm_only_when_asked(monkeypatch: pytest.MonkeyPatch) -> None:
    """``solve_arms_held_first(warm=True)`` (``run(held_warm=True)`` from the sagittal stage):
    the held solve as a warm start; by default from IPOPT's own start, as the walk's own
    solve after it is a warm start either way."""
    from types import SimpleNamespace

    calls: list[tuple[str, bool]] = []

    def study(name: str) -> SimpleNamespace:
        def solve(guess, warm_start=False, **kw):  # noqa: ANN001, ANN202
            calls.append((name, warm_start))
            return SimpleNamespace(converged=True, summary={}, status="Solve_Succeeded",
                                   iterations=3, solve_time_s=1.0, objective=0.1,
                                   resampled_guess=lambda t: "held motion")
        return SimpleNamespace(solve=solve)

    monkeypatch.setattr(walk, "arms_held_prediction",
                        lambda pred, out, log: SimpleNamespace(study=study("held")))
    monkeypatch.setattr(walk, "ground_start", lambda pred, guess: guess)
    pred = SimpleNamespace(study=study("walk"), horizon_time=0.5)
    walk.solve_arms_held_first(pred, "guess", None, None)
    walk.solve_arms_held_first(pred, "guess", None, None, warm=True)
    assert calls == [("held", False), ("walk", True), ("held", True), ("walk", True)]
    # solve_from hands its held_warm on as warm
    seen: list[bool] = []
    monkeypatch.setattr(walk, "solve_arms_held_first",
                        lambda *a, warm=False, **k: seen.append(warm))
    skeleton = SimpleNamespace(dof_names=list(walk.ARMS_HELD))
    flat = SimpleNamespace(config=SimpleNamespace(ground=SimpleNamespace(kind="flat")),
                           skeleton=skeleton)
    walk.solve_from(flat, "guess", None, None)
    walk.solve_from(flat, "guess", None, None, held_warm=True)
    assert seen == [False, True]


def test_arm_clearance_on_a_model_without_arms_is_an_error(tmp_path: Path) -> None:
    from predyn.errors import ConfigError
    from tests.conftest import sagittal_walk_data

    quiet = walk.build(load_config(write_config(tmp_path, sagittal_walk_data(4), "s.yaml")),
                       tmp_path / "s", log=None)  # by default: nothing to keep out
    assert not any(isinstance(c, BodyClearance) for c in quiet.problem.constraints)
    path = write_config(tmp_path, sagittal_walk_data(4, arm_clearance=True), "a.yaml")
    with pytest.raises(ConfigError) as err:
        walk.build(load_config(path), tmp_path / "a", log=None)
    assert err.value.key == "arm_clearance" and "human55" in str(err.value)


def test_toes_of_a_rigid_foot_guess_stay_above_the_metatarsals(tmp_path: Path) -> None:
    """settle_toes: where the straight toe tip is below the metatarsals, it is raised to them."""
    from predyn.tasks.walk.guess import settle_toes

    pred = _prediction(tmp_path, nodes=4)
    t = np.linspace(0, pred.step_time, 201)
    q = walk.kinematic_guess(pred)(t)["q"]
    names = pred.skeleton.dof_names
    toes = [names.index(f"{side}_toe_flexion") for side in ("left", "right")]
    q[toes] = 0.0
    frames = [p.frame for p in pred.contact.points]

    def gap(q: np.ndarray, side: str) -> np.ndarray:
        z = pred.contact.positions_at(q)[2]
        return z[:, frames.index(f"{side}_toe")] - z[:, [frames.index(f"{side}_met1"),
                                                         frames.index(f"{side}_met5")]].min(1)

    settled = settle_toes(pred, q, ["left", "right"])
    for side, i in zip(("left", "right"), toes, strict=True):
        low = gap(q, side) < 0
        assert low.any() and not low.all()
        np.testing.assert_allclose(gap(settled, side)[low], 0.0, atol=1e-9)
        assert np.all(settled[i][~low] == 0.0) and np.all(settled[i][low] > 0.0)
        # continuous in time: no jump at the switches on this fine grid
        assert np.max(np.abs(np.diff(settled[i]))) < np.radians(3.0)


def _run_shipped(tmp: Path, name: str):  # noqa: ANN202 - (config, step)
    """configs/<name>.yaml as `predyn predict` runs it, quietly, into ``tmp/out``."""
    data = config_data(WALK55_CONFIG.parent / f"{name}.yaml")
    data["model"] = str(HUMAN55)
    data["solver"]["progress_every"] = 0
    cfg = load_config(write_config(tmp, data, f"{name}.yaml"))
    step = walk.run(cfg, tmp / "out", log=None)
    assert step.converged, step.status
    return cfg, step


def test_shipped_config_converges(tmp_path: Path) -> None:
    """configs/walk.yaml as the README runs it (library start): physics and gait features."""
    cfg, step = _run_shipped(tmp_path, "walk")
    s = step.summary
    weight = s["body_weight_n"]
    # IPOPT's constr_viol_tol (1e-4) on EOM rows scaled by at most ~2 body weights
    assert s["dynamics_residual"] < 1e-4 * 2 * weight
    assert s["symmetry_residual"] < 1e-6
    assert s["max_penetration_m"] < 2e-3
    assert s["max_friction_ratio"] <= cfg.contact.mu + 1e-6
    assert s["cop_inside_support"] is True
    assert s["start"] == "library:human55_walk_1.3"
    # from the entry on the config's own mesh at once: no coarse mesh first
    assert s["nodes"] == cfg.transcription.nodes > cfg.transcription.first_nodes
    assert not (tmp_path / "out" / walk.COARSE_DIR).exists()
    # the separation imposed last: the solve without it stays at the entry, and its rows
    # hold there, so that walk is the problem's (no second solve)
    assert s["relaxed_rows_hold"] == "without the foot separation"
    assert "earlier_solves" not in s and step.iterations <= 1
    # the gait features the physiology brought (docs/walking.md, Results): what is reached,
    # so that a regression shows; the targets not yet reached are not asserted
    from predyn.validation import compare_folder

    result = compare_folder(tmp_path / "out", figure=False)
    f = {x["name"]: x["value"] for x in result["features"] if x["available"]}
    # 26/33 at the entry polished at IPOPT's tolerance 1e-7, 6 % below the one before (28/33,
    # where IPOPT had stopped at the walk's 1e-4; 26 at the cold walk's point, 24 with the
    # arms priced 1000 per DOF, 25 with the arms held back; docs/walking.md, Results)
    assert result["summary"]["features_within_2sd"] >= 26
    # 50.1 deg (55.9 at the previous entry, 50.8 at 12 intervals with the lateral rows, 44.7
    # with the power cost alone), in the band of 50-70 deg, normal 59 +- 6
    assert 50.0 <= f["knee_swing_peak"] <= 70.0
    assert 66.0 <= f["knee_swing_peak_timing"] <= 78.0
    assert f["knee_terminal_swing_min"] < 10.0
    # the ankle pushes off since the toe joint's own spring (-17.2 deg; +5.9 before the
    # spring, normal -20)
    assert f["ankle_pushoff_plantarflexion"] <= -10.0
    # arm_clearance: true keeps elbows and wrists out of the trunk (the smooth minimum at
    # the collocation points; the summary samples a finer grid)
    assert s["arm_clearance_min"] >= 0.95
    # the legs do not pass through each other without the shank rows either (the report's
    # 2 cm): the shanks' axes stay 3.4 cm apart on the fine grid, 4.0 at the collocation
    # points (5.9 at the previous entry; walk_fast's met before it declared the rows)
    assert s["shank_distance_min_m"] >= 0.03
    # the arms hang and swing in antiphase with the legs since they are priced as actuators
    # (shoulder arc 35 deg, abduction <= 20, elbow <= 5; held behind the back before: 8 deg)
    assert f["shoulder_abduction_max"] <= 25.0 and f["elbow_flexion_max"] <= 60.0
    assert 10.0 <= f["shoulder_flexion_arc"] <= 45.0 and f["arm_leg_antiphase_r"] < 0.0
    # the step's width within the band (0.067 m, normal 0.10 +- 0.03; 0.091 at the
    # previous entry, 0.132 on the lateral rows' floor at 12 intervals, 0.19 at 24;
    # docs/walking.md, Mesh study), and the feet 5 cm apart in single support at the nodes,
    # as the rows keep them (4.7 cm at the closest between nodes, 5.9 at the previous entry)
    assert 0.05 <= f["step_width"] <= 0.16
    assert f["min_foot_distance"] >= 0.045
    # known flaw, measured: two GRF peaks and two small maxima more (one more at the
    # previous entry; docs/walking.md, Results)
    assert f["vgrf_local_maxima"] <= 4
    assert 1.0 <= f["vgrf_first_peak"] <= 1.3 and 1.0 <= f["vgrf_second_peak"] <= 1.3
    assert 0.6 <= f["vgrf_valley"] <= 0.9
    assert f["knee_moment_zigzag"] <= 0.2
    assert f["knee_moment_peak"] <= 0.6  # 0.39 N m/kg (normal 0.37 +- 0.23; 0.83 before)
    # the pelvis tilts through 6.5 deg, within 2 SD of 4.6 +- 1.2 (5.3 at the previous
    # entry, 3.5 priced 1000 per DOF; docs/walking.md, Results)
    assert f["pelvic_tilt_range"] <= 7.0
    # known flaws, measured: it rolls 14.3 deg (2 SD: 12.6; 15.0 at the previous entry)
    assert f["pelvic_obliquity_range"] <= 16.0
    # and turns 46 deg (2 SD: 20; 49 at the previous entry, 45 at 48 intervals)
    assert f["pelvic_rotation_range"] <= 51.0
    r = result["summary"]["curve_r"][result["summary"]["primary_set"]]
    # 0.99 / 0.99 / 0.93 / 0.99, the ankle over the 0.90 (0.99 / 0.99 / 0.91 / 0.99
    # at the previous entry: docs/walking.md, Results)
    assert r["vgrf_bw"] >= 0.95 and r["hip_flexion"] >= 0.97 and r["knee_flexion"] >= 0.97
    assert r["ankle_dorsiflexion"] >= 0.90


def test_the_shipped_stair_starts_from_its_entry_and_clears_the_nosings(tmp_path: Path) -> None:
    """configs/stair_step.yaml as `predyn predict` runs it: from its library entry, on the
    entry's own stair (so IPOPT starts at the solution), arms hanging, toes above the
    nosings on the fine grid (docs/tasks.md)."""
    _, step = _run_shipped(tmp_path, "stair_step")
    s = step.summary
    assert s["start"] == "library:human55_stair_0.17" and step.iterations <= 5
    assert s["nosing_clearance_m"] > 0.0 and s["max_penetration_m"] < 1e-3
    abduction = s["joint_range_deg"]["right_shoulder_abduction"]
    assert abduction[1] < 30.0  # hanging, not raised (the cold path: 144-178 deg)


def test_joint_ranges_narrow_a_dof_and_its_twin(tmp_path: Path) -> None:
    from predyn.errors import ConfigError

    data = human55_walk_data(joint_ranges={"left_shoulder_abduction": [-10.0, 30.0]})
    path = write_config(tmp_path, data, "w.yaml")
    pred = walk.build(load_config(path), tmp_path / "out", log=None)
    names = pred.skeleton.dof_names
    b = pred.problem.bounds
    for side in ("left", "right"):
        i = names.index(f"{side}_shoulder_abduction")
        assert (b.q_lower[i], b.q_upper[i]) == pytest.approx((np.radians(-10), np.radians(30)))
    # the sagittal stage keeps only the ranges of DOF it has
    stage = walk.sagittal_stage_config(pred.config, pred)
    assert stage.joint_ranges == {}
    for ranges, expected in (({"left_elbow_twist": [0, 1]}, "no DOF"),
                             ({"left_shoulder_abduction": [30, -10]}, "lower < upper"),
                             ({"left_shoulder_abduction": [-90, 30]}, "inside the model")):
        data["joint_ranges"] = ranges
        write_config(tmp_path, data, "w.yaml")
        with pytest.raises(ConfigError, match=expected) as err:
            walk.build(load_config(path), tmp_path / "out", log=None)
        assert f"joint_ranges.{next(iter(ranges))}" in str(err.value)


def _walk_config(tmp_path: Path, **changes: object) -> Path:
    return write_config(tmp_path, human55_walk_data(**changes), "w.yaml")


def test_joint_weights_apply_to_the_twin_and_the_stage_keeps_its_own(tmp_path: Path) -> None:
    """An arm weight builds; the sagittal stage drops it and says so; twins share weights."""
    import io

    from predyn.errors import ConfigError

    weights = {"left_shoulder_flexion": 10.0, "right_knee_flexion": 2.0}
    path = _walk_config(tmp_path, measure={"kind": "effort", "joint_weights": weights})
    pred = walk.build(load_config(path), tmp_path / "out", log=None)
    act = [pred.skeleton.dof_names[i] for i in pred.problem.actuated]
    effort = pred.problem.measure.terms[0][1]
    w = dict(zip(act, effort.weights, strict=True))
    assert w["left_shoulder_flexion"] == w["right_shoulder_flexion"] == 10.0
    assert w["left_knee_flexion"] == w["right_knee_flexion"] == 2.0
    assert w["left_hip_flexion"] == 1.0
    log = io.StringIO()
    stage_cfg = walk.sagittal_stage_config(pred.config, pred, log)
    assert stage_cfg.measure.joint_weights == {"right_knee_flexion": 2.0}
    assert "left_shoulder_flexion" in log.getvalue()
    stage = walk.build(stage_cfg, tmp_path / "stage", log=None)
    first = stage.study.solve(walk.kinematic_guess(stage))
    assert first.converged, first.status
    # naming both twins with different weights is refused, naming the key
    path = _walk_config(tmp_path, measure={"kind": "effort", "joint_weights": {
        "left_knee_flexion": 2.0, "right_knee_flexion": 3.0}})
    with pytest.raises(ConfigError, match="twin") as err:
        walk.build(load_config(path), tmp_path / "out", log=None)
    assert "measure.joint_weights.left_knee_flexion" in str(err.value)


#: the 55-DOF walking configs that share the level walk's measure (docs/walking.md, Results)
WALKING_CONFIGS = ("walk", "walk_fast", "walk_backpack", "walk_slope", "walk_slope_down",
                   "stride", "stride_knee_brace", "stride_weak_ankle")


def test_the_spine_s_effort_is_counted_once_and_the_arms_priced(tmp_path: Path) -> None:
    """The shipped spine weights are tau_max,i^2 / (4 * 300^2): the four levels together pay
    what the sources' one lumbar actuator of 300 N m pays, whatever the model's limits are;
    the arms below the girdle (shoulder, elbow, wrist; both sides through the twin) are
    priced per N m as PredSim's 150 N m arm actuators against its muscles,
    (1e6 / 8) / (6 * 2000 / 92) * (tau_max,i / 150)^2, the clavicles 1; every 55-DOF
    walking config carries the level walk's measure and keeps the arms out of the trunk."""
    pred = walk.build(load_config(write_config(tmp_path, human55_walk_data(4), "w.yaml")),
                      tmp_path / "out", log=None)
    names = [pred.skeleton.dof_names[i] for i in pred.problem.actuated]
    limits = dict(zip(names, pred.problem.tau_limits, strict=True))
    measure = config_data(WALK55_CONFIG)["measure"]
    weights = measure["joint_weights"]
    spine = HUMAN55_DOF_GROUPS["spine"]
    arm = [dof for part in ("shoulder", "elbow", "wrist")
           for dof in HUMAN55_DOF_GROUPS[f"left_{part}"]]
    assert sorted(weights) == sorted([*spine, *arm]) and len(spine) == 12 and len(arm) == 7
    for name in spine:
        assert weights[name] == pytest.approx(limits[name] ** 2 / (4 * 300.0**2), abs=1e-4)
    per_muscle_dof = 6 * 2000.0 / 92  # PredSim's activation weight of ~6 muscles
    for name in arm:
        assert weights[name] == pytest.approx(
            1e6 / 8 / per_muscle_dof * (limits[name] / 150.0) ** 2, abs=0.05), name
    assert weights["left_shoulder_flexion"] > 400 and weights["left_wrist_flexion"] < 30
    # and the NLP's effort carries them on both sides, weight 1 on every other actuated DOF
    # (the clavicles among them)
    twin = {n: n.replace("right_", "left_") for n in names}
    effort = next(m for _, m in pred.problem.measure.terms if isinstance(m, ExcitationSquare))
    np.testing.assert_allclose(effort.weights, [weights.get(twin[n], 1.0) for n in names])
    assert effort.weights[names.index("right_clavicle_elevation")] == 1.0
    assert effort.weights[names.index("right_elbow_flexion")] == weights["left_elbow_flexion"]
    for name in WALKING_CONFIGS:
        data = config_data(WALK55_CONFIG.parent / f"{name}.yaml")
        assert data["measure"] == measure and data["arm_clearance"] is True, name
