"""The arms' clearance from the trunk (predyn.task.constraints.body_clearance)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from predyn.errors import ModelError
from predyn.skeleton.human55 import DEFAULT_STATURE, arm_trunk_clearances
from predyn.task.constraints.body_clearance import (
    SMOOTH_MIN_SHARPNESS,
    BodyClearance,
    Clearance,
    clearance_function,
)
from tests.conftest import human55_model, imposed_rows


@pytest.fixture(scope="module")
def model():
    return human55_model()


@pytest.fixture(scope="module")
def clearances():
    return [Clearance(*c) for c in arm_trunk_clearances(DEFAULT_STATURE)]


def _pinocchio_values(model, clearances, q):  # noqa: ANN001, ANN202
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    out = []
    for c in clearances:
        seg = data.oMf[model.getFrameId(c.segment)]
        r = seg.actInv(data.oMf[model.getFrameId(c.point)].translation)
        out.append((r[0] / c.half_depth) ** 2 + (r[1] / c.half_width) ** 2)
    return np.array(out)


def _pose(model, **deg: float) -> np.ndarray:  # noqa: ANN001
    q = np.zeros(model.nq)
    for name, value in deg.items():
        q[model.joints[model.getJointId(name)].idx_q] = np.radians(value)
    return q


def test_values_match_pinocchio_at_random_poses(model, clearances) -> None:
    f = clearance_function(model, clearances)
    rng = np.random.default_rng(3)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    for _ in range(5):
        q = lo + rng.random(model.nq) * (hi - lo)
        np.testing.assert_allclose(np.asarray(f(q)).ravel(),
                                   _pinocchio_values(model, clearances, q), rtol=1e-10)


def test_hanging_arms_are_clear_and_arms_across_the_body_are_not(model, clearances) -> None:
    f = clearance_function(model, clearances)
    rest = np.asarray(f(np.zeros(model.nq))).ravel()
    assert rest.min() >= 1.0
    # the wrist hangs 0.110 H from the midline, the grown pelvis box reaches 0.105 H
    wrist_pelvis = [i for i, c in enumerate(clearances)
                    if c.point == "left_hand" and c.segment == "pelvis"][0]
    assert rest[wrist_pelvis] == pytest.approx((0.110 / 0.105) ** 2, rel=0.02)
    # the left arm swung 30 deg inward (the shipped walk did this) reaches into the pelvis
    across = np.asarray(f(_pose(model, left_shoulder_abduction=-30.0))).ravel()
    left = [i for i, c in enumerate(clearances) if c.point.startswith("left_")]
    right = [i for i, c in enumerate(clearances) if c.point.startswith("right_")]
    assert across[left].min() < 0.5
    np.testing.assert_allclose(across[right], rest[right])
    # abducted outward, or swung forward with the elbow bent, it is clear
    assert np.asarray(f(_pose(model, left_shoulder_abduction=10.0))).min() > 1.0
    forward = _pose(model, left_shoulder_flexion=40.0, left_shoulder_abduction=-30.0,
                    left_elbow_flexion=60.0)
    assert np.asarray(f(forward)).ravel()[left].min() > 1.0


def test_rows_at_every_point_but_the_last_under_a_cyclic_end(model, clearances) -> None:
    for cyclic, points in ((True, 6), (False, 7)):
        rows = imposed_rows(BodyClearance(model, clearances, cyclic_end=cyclic), model.nq)
        # one row a limb point (the smooth minimum over its segments)
        assert rows == [("body_clearance", 4 * points, 1.0, np.inf)]


def test_a_missing_frame_or_an_empty_size_is_refused(model) -> None:
    with pytest.raises(ModelError, match="no frame 'left_paw'"):
        clearance_function(model, [Clearance("left_paw", "pelvis", 0.1, 0.1)])
    with pytest.raises(ValueError, match="must be > 0 m"):
        Clearance("left_hand", "pelvis", 0.0, 0.1)


def test_a_point_s_row_is_the_smooth_minimum_over_its_segments(model, clearances) -> None:
    each = clearance_function(model, clearances)
    constraint = BodyClearance(model, clearances)
    assert constraint.points == ["left_forearm", "left_hand", "right_forearm", "right_hand"]
    rng = np.random.default_rng(5)
    lo, hi = model.lowerPositionLimit, model.upperPositionLimit
    q = (lo[:, None] + rng.random((model.nq, 6)) * (hi - lo)[:, None])
    q = np.hstack([q, np.zeros((model.nq, 1))])
    rows = constraint.values(q)
    per_pair = np.asarray(each.map(q.shape[1])(q))
    for i, point in enumerate(constraint.points):
        mine = per_pair[[k for k, c in enumerate(clearances) if c.point == point]]
        lowest = mine.min(axis=0)
        # a lower bound within log(n) / beta, and equal when one segment is much the nearest
        assert np.all(rows[i] <= lowest + 1e-12)
        assert np.all(rows[i] >= lowest - np.log(len(mine)) / SMOOTH_MIN_SHARPNESS - 1e-12)
