"""Contact schedule, contact kinematics, mirror map and loads: fast unit tests."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from predyn.dynamics.mirror import mirror_map
from predyn.skeleton import Skeleton
from predyn.task.contact import (
    ContactPoint,
    PointContact,
    Separation,
    independent_rows,
)
from predyn.task.loads import PointLoad, add_loads
from predyn.tasks.walk.schedule import GaitSchedule
from tests.conftest import HUMAN55, SAGITTAL

MODELS = {"human55": HUMAN55, "sagittal": SAGITTAL}
POINTS = [ContactPoint(f"{s}_{n}", s) for s in ("left", "right")
          for n in ("heel", "met1", "met5", "toe")]
KINDS = [(p.frame, p.group, "heel" if p.frame.endswith("heel") else "forefoot")
         for p in POINTS]


def _step_schedule(sched: GaitSchedule | None = None, leading: str = "right",
                   points: list[ContactPoint] = POINTS):
    kinds = [k for k in KINDS if k[0] in {p.frame for p in points}]
    return (sched or GaitSchedule()).contact_schedule(kinds, leading, span="step")


def _skeleton(name: str) -> Skeleton:
    if not MODELS[name].is_file():
        pytest.skip(f"models/{name}.urdf missing")
    return Skeleton.from_urdf(MODELS[name])


def test_schedule_fractions() -> None:
    """Perry's events on a 21-point step: heel strike, foot flat, opposite toe off, heel off."""
    sched = GaitSchedule(foot_flat=0.08, heel_off=0.31, toe_off=0.60)
    assert sched.double_support == pytest.approx(0.10)
    L = _step_schedule(sched).loaded_at([p.frame for p in POINTS], 21)
    s = np.linspace(0, 1, 21)
    right_heel, right_toe = L[4], L[7]
    left_heel, left_toe = L[0], L[3]
    assert not left_heel.any()  # the trailing heel is already off at the step's start
    assert right_heel[0] and not right_heel[-1]
    assert s[~right_heel].min() == pytest.approx(0.60)  # heel off at 31 % of the cycle
    assert s[right_toe].min() == pytest.approx(0.15)  # foot flat at 8 % (snapped)
    assert right_toe[-1]
    assert s[~left_toe].min() == pytest.approx(0.20)  # opposite toe off at 10 % = 20 % step
    with pytest.raises(ValueError):
        GaitSchedule(foot_flat=0.3, heel_off=0.2)


def test_independent_rows() -> None:
    J = np.array([[1.0, 0, 0], [2.0, 0, 0], [0, 1.0, 0], [1.0, 1.0, 0], [0, 0, 0]])
    kept = independent_rows(J)
    assert len(kept) == 2 and np.linalg.matrix_rank(J[kept]) == 2
    # classes are taken in turn: the first keeps all its independent rows
    assert independent_rows(J, classes=[[0], [1, 2, 3, 4]]) == [0, 2]


def test_independent_rows_keep_the_best_conditioned_set() -> None:
    # a foot on the ground moving in (x, y, yaw): heel at the origin, toe 0.2 m ahead and
    # 0.03 m to the side. Taken in order, heel x, heel y and toe x are independent but fix
    # the yaw only through the 0.03 m; the pivoted choice uses the toe's sideways row.
    L, d = 0.2, 0.03
    J = np.array([[1.0, 0, 0], [0, 1.0, 0], [1.0, 0, -d], [0, 1.0, L]])
    in_order = [0, 1, 2]
    assert np.linalg.matrix_rank(J[in_order]) == 3
    kept = independent_rows(J)
    assert len(kept) == 3 and 3 in kept
    smallest = lambda rows: np.linalg.svd(J[rows], compute_uv=False).min()  # noqa: E731
    assert smallest(kept) > 4 * smallest(in_order)


def test_a_loaded_set_keeps_the_horizontal_rows_of_the_set_before() -> None:
    # At heel off the forefoot set follows foot flat. A horizontal row foot flat imposed
    # and the forefoot set dropped would be tied to its anchor once more at heel off, and
    # that row all but repeats the rows that keep the forefoot still (docs/walking.md).
    sk = _skeleton("human55")
    fc = PointContact(sk, POINTS, _step_schedule())
    q = np.zeros(sk.nq)
    q[sk.dof_names.index("pelvis_rotation")] = np.radians(15.0)
    index = {p.frame: i for i, p in enumerate(POINTS)}
    forefoot = tuple(index[f"right_{n}"] for n in ("met1", "met5", "toe"))
    alone = fc.loaded_set_rows(forefoot, q)
    assert len(alone) == 6 and [c for _, c in alone].count(2) == 3
    before = next((i, c) for i in forefoot for c in (0, 1) if (i, c) not in alone)
    rows = fc.loaded_set_rows(forefoot, q, (before,))
    assert before in rows and len(rows) == 6
    assert np.linalg.matrix_rank(fc.stance_jacobian(rows, q), tol=1e-8) == 6


@pytest.mark.parametrize("name", ["human55", "sagittal"])
def test_contact_kinematics_match_pinocchio(name: str) -> None:
    sk = _skeleton(name)
    fc = PointContact(sk, POINTS, _step_schedule())
    rng = np.random.default_rng(1)
    q = rng.normal(size=(sk.nq, 3)) * 0.3
    v = rng.normal(size=(sk.nv, 3))
    x, xd = fc.positions_at(q), fc.velocities_at(q, v)
    data = sk.model.createData()
    for j in range(3):
        pin.forwardKinematics(sk.model, data, q[:, j], v[:, j])
        pin.updateFramePlacements(sk.model, data)
        for i, p in enumerate(POINTS):
            fid = sk.model.getFrameId(p.frame)
            np.testing.assert_allclose(x[:, j, i], data.oMf[fid].translation, atol=1e-12)
            vel = pin.getFrameVelocity(sk.model, data, fid,
                                       pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
            np.testing.assert_allclose(xd[:, j, i], vel, atol=1e-10)
    # generalized force = J^T f, against Pinocchio's frame Jacobians
    f = rng.normal(size=3 * len(POINTS))
    Q = np.asarray(fc.generalized(q[:, 0], f)).ravel()
    pin.computeJointJacobians(sk.model, data, q[:, 0])
    pin.updateFramePlacements(sk.model, data)
    ref = sum(pin.getFrameJacobian(sk.model, data, sk.model.getFrameId(p.frame),
                                   pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3].T
              @ f[3 * i:3 * i + 3] for i, p in enumerate(POINTS))
    np.testing.assert_allclose(Q, ref, atol=1e-9)


def test_points_on_ground_at_standing() -> None:
    sk = _skeleton("human55")
    fc = PointContact(sk, POINTS, _step_schedule())
    x = fc.positions_at(np.zeros((sk.nq, 1)))
    np.testing.assert_allclose(x[2], 0.0, atol=1e-12)


@pytest.mark.parametrize("name", ["human55", "sagittal"])
def test_mirror_map(name: str) -> None:
    """mirror(q) moves the contact points of one foot onto the mirrored points of the other."""
    sk = _skeleton(name)
    m = mirror_map(sk)
    fc = PointContact(sk, POINTS, _step_schedule())
    rng = np.random.default_rng(2)
    lo, hi = sk.position_limits
    q = np.clip(rng.normal(size=(sk.nq, 1)) * 0.2, lo[:, None], hi[:, None])
    x, xm = fc.positions_at(q), fc.positions_at(m.mirror_q(q))
    frames = [p.frame for p in POINTS]
    for i, p in enumerate(POINTS):
        twin = frames.index(p.frame.replace("left_", "X").replace("right_", "left_")
                            .replace("X", "right_"))
        np.testing.assert_allclose(xm[:, 0, twin], x[:, 0, i] * np.array([1, -1, 1]),
                                   atol=1e-12)
    np.testing.assert_allclose(m.mirror_q(m.mirror_q(q)), q)
    sym = ca.MX.sym("q", sk.nq)
    np.testing.assert_allclose(ca.Function("f", [sym], [m.mirror_q(sym)])(q[:, 0]).full(),
                               m.mirror_q(q))


def test_point_load_adds_mass_and_moves_com() -> None:
    sk = _skeleton("human55")
    m0 = sk.total_mass
    com0 = pin.centerOfMass(sk.model, sk.model.createData(), np.zeros(sk.nq)).copy()
    add_loads(sk, [PointLoad("thorax", 20.0, (-0.2, 0.0, 0.1))])
    assert sk.total_mass == pytest.approx(m0 + 20.0)
    com = pin.centerOfMass(sk.model, sk.model.createData(), np.zeros(sk.nq))
    assert com[0] < com0[0]
    with pytest.raises(KeyError):
        add_loads(sk, [PointLoad("backpack", 1.0)])


def test_mirrored_end_loads_the_last_point_as_the_twin_of_the_first() -> None:
    """The other foot's heel strike at T is the mirror image of this one's at 0."""
    sk = _skeleton("human55")
    plain = PointContact(sk, POINTS, _step_schedule())
    mirrored = PointContact(sk, POINTS, _step_schedule(), end="mirror")
    twin = mirrored.twin_indices()
    L = mirrored.loaded(21)
    assert np.array_equal(L[:, -1], L[twin, 0])
    assert np.array_equal(L[:, :-1], plain.loaded(21)[:, :-1])
    assert L[0, -1] and not plain.loaded(21)[0, -1]  # the left heel strikes at T
    P = mirrored.mirror_matrix()
    assert np.allclose(P @ P, np.eye(P.shape[0]))  # an involution
    u = np.arange(P.shape[0], dtype=float)
    # the left heel (point 0) takes the right heel's force (point 4) with f_y flipped
    assert np.allclose((P @ u)[0:3], u[12:15] * np.array([1, -1, 1]))


def test_foot_distance_rows_of_the_distance_kind_are_squared_distances() -> None:
    """Separation(kind="distance"): |p_l - p_r|^2 >= d^2 for every left/right pair (scaled
    by POSITION_SCALE^2), as many rows as the lateral kind; another kind is an error."""
    from predyn.task import Horizon, Problem, TorqueSquare
    from predyn.transcription import HermiteSimpson

    sk = _skeleton("human55")
    pts = [p for p in POINTS if sk.model.existFrame(p.frame)]
    contact = PointContact(sk, pts, _step_schedule(points=pts), end="mirror",
                           separation=Separation("left", "right", 0.05, kind="distance"))
    problem = Problem(sk, Horizon.fixed(0.5), TorqueSquare(), forces=[contact])
    nlp = HermiteSimpson(4).transcribe(problem, lambda t: {
        k: np.zeros((sk.nv, t.size)) for k in ("q", "v", "a", "tau")})
    rows = nlp.constraint_groups["foot_distance"]
    n_left = sum(p.group == "left" for p in pts)
    assert rows.stop - rows.start == (2 * 4 + 1 - 1) * n_left * (len(pts) - n_left)
    g = np.asarray(ca.Function("g", [nlp.x], [nlp.g])(nlp.x0)).ravel()[rows]
    xyz = contact.positions_at(np.zeros((sk.nq, 1)))[:, 0]
    left = [i for i, p in enumerate(pts) if p.group == "left"]
    right = [i for i, p in enumerate(pts) if p.group == "right"]
    squared = np.array([np.sum((xyz[:, i] - xyz[:, k]) ** 2) for i in left for k in right])
    assert np.allclose(g[:squared.size] * 0.05**2, squared)
    assert nlp.lbg[rows][0] == pytest.approx(1.0)
    margin = contact.separation_margin(np.zeros((sk.nq, 9)))
    assert margin == pytest.approx(np.sqrt(squared.min()) - 0.05)
    with pytest.raises(ValueError, match="expected one of"):
        Separation("left", "right", 0.05, kind="sideways")


def test_foot_distance_rows_of_the_horizontal_kind_leave_the_height_out() -> None:
    """Separation(kind="horizontal"): the squared distance in the ground's plane, so a foot
    lifted over the other is no farther from it; margin as the rows state it."""
    from predyn.task import Horizon, Problem, TorqueSquare
    from predyn.transcription import HermiteSimpson

    sk = _skeleton("human55")
    pts = [p for p in POINTS if sk.model.existFrame(p.frame)]
    contact = PointContact(sk, pts, _step_schedule(points=pts), end="mirror",
                           separation=Separation("left", "right", 0.05, kind="horizontal"))
    q = np.zeros((sk.nq, 9))
    for name, angle in (("left_knee_flexion", 1.2), ("left_hip_flexion", 0.6)):
        q[sk.model.idx_qs[sk.model.getJointId(name)]] = angle
    problem = Problem(sk, Horizon.fixed(0.5), TorqueSquare(), forces=[contact])
    nlp = HermiteSimpson(4).transcribe(problem, lambda t: {
        "q": q[:, :t.size]} | {k: np.zeros((sk.nv, t.size)) for k in ("v", "a", "tau")})
    rows = nlp.constraint_groups["foot_distance"]
    g = np.asarray(ca.Function("g", [nlp.x], [nlp.g])(nlp.x0)).ravel()[rows]
    xyz = contact.positions_at(q[:, :1])[:, 0]
    left = [i for i, p in enumerate(pts) if p.group == "left"]
    right = [i for i, p in enumerate(pts) if p.group == "right"]
    d = np.array([xyz[:, i] - xyz[:, k] for i in left for k in right])
    assert np.ptp(d[:, 2]) > 0.05  # the left foot is lifted: height would count
    assert np.allclose(g[:len(d)] * 0.05**2, np.sum(d[:, :2] ** 2, axis=1))
    assert contact.separation_margin(q) == pytest.approx(
        np.sqrt(np.sum(d[:, :2] ** 2, axis=1).min()) - 0.05)


def test_foot_distance_rows_keep_the_feet_apart() -> None:
    """y_l - y_r >= d for every left/right pair; none on a planar model."""
    from predyn.task import Horizon, Problem, TorqueSquare
    from predyn.transcription import HermiteSimpson

    for name, expected in (("human55", True), ("sagittal", False)):
        sk = _skeleton(name)
        pts = [p for p in POINTS if sk.model.existFrame(p.frame)]
        contact = PointContact(sk, pts, _step_schedule(points=pts), end="mirror",
                               separation=Separation("left", "right", 0.05))
        problem = Problem(sk, Horizon.fixed(0.5), TorqueSquare(), forces=[contact])
        nlp = HermiteSimpson(4).transcribe(problem, lambda t, sk=sk: {
            k: np.zeros((sk.nv, t.size)) for k in ("q", "v", "a")} | {
            "tau": np.zeros((sk.nv, t.size))})
        assert ("foot_distance" in nlp.constraint_groups) is expected
        assert contact.separates() is expected
        if not expected:
            continue
        # without them: the same unknowns and the other rows, the element itself unchanged
        relaxed = contact.without_separation()
        assert not relaxed.separates() and contact.separates()
        other = HermiteSimpson(4).transcribe(
            Problem(sk, Horizon.fixed(0.5), TorqueSquare(), forces=[relaxed]),
            lambda t, sk=sk: {k: np.zeros((sk.nv, t.size)) for k in ("q", "v", "a", "tau")})
        assert other.x.shape == nlp.x.shape
        assert set(nlp.constraint_groups) - set(other.constraint_groups) == {"foot_distance"}
        rows = nlp.constraint_groups["foot_distance"]
        n_left = sum(p.group == "left" for p in pts)
        assert rows.stop - rows.start == (2 * 4 + 1 - 1) * n_left * (len(pts) - n_left)
        g = np.asarray(ca.Function("g", [nlp.x], [nlp.g])(nlp.x0)).ravel()[rows]
        y = contact.positions_at(np.zeros((sk.nq, 1)))[1, 0]
        left = [i for i, p in enumerate(pts) if p.group == "left"]
        right = [i for i, p in enumerate(pts) if p.group == "right"]
        gaps = np.array([y[i] - y[k] for i in left for k in right])
        assert np.allclose(g[:gaps.size] * 0.05, gaps)  # rows scaled by POSITION_SCALE
        assert nlp.lbg[rows][0] == pytest.approx(0.05 / 0.05)
        # the rows' least margin, as the rows state it (the last point left out)
        q = np.zeros((sk.nq, 9))
        g_all = np.asarray(ca.Function("g", [nlp.x], [nlp.g])(nlp.x0)).ravel()[rows]
        assert contact.separation_margin(q) == pytest.approx(g_all.min() * 0.05 - 0.05)
        assert relaxed.separation_margin(q) == np.inf
