"""The shanks kept apart (predyn.task.constraints.shank_clearance)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from predyn.task.constraints.body_clearance import SMOOTH_MIN_SHARPNESS
from predyn.task.constraints.shank_clearance import (
    SHANK_SAMPLES,
    ShankClearance,
    segment_distance,
    shank_clearance_function,
    shank_distances,
    shank_ends,
)
from tests.conftest import human55_model, imposed_rows

D = 0.05  # m


@pytest.fixture(scope="module")
def model():
    return human55_model()


def _pose(model, **deg: float) -> np.ndarray:  # noqa: ANN001
    q = np.zeros(model.nq)
    for name, value in deg.items():
        q[model.joints[model.getJointId(name)].idx_q] = np.radians(value)
    return q


def _sampled_distances(model, q: np.ndarray) -> np.ndarray:  # noqa: ANN001
    """Every left-right pair of the SHANK_SAMPLES points per shank, by Pinocchio (m)."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    s = np.linspace(0.0, 1.0, SHANK_SAMPLES)
    pts = {}
    for side in ("left", "right"):
        k = data.oMf[model.getFrameId(f"{side}_shank")].translation
        a = data.oMf[model.getFrameId(f"{side}_rearfoot")].translation
        pts[side] = k[None] + s[:, None] * (a - k)[None]
    return np.linalg.norm(pts["left"][:, None] - pts["right"][None], axis=2)


def test_legs_side_by_side_are_clear_and_crossed_legs_are_not(model) -> None:
    """Standing, the shanks are the hip width apart (rows well above 1); the left leg
    adducted 20 deg puts its shank through the right one: a row below 1, as the sampled
    distances say."""
    f = shank_clearance_function(model, D)
    rest = np.asarray(f(np.zeros(model.nq))).ravel()
    apart = _sampled_distances(model, np.zeros(model.nq)).min()
    assert apart > 0.15 and np.all(rest > (0.15 / D) ** 2 - 1.0)
    crossed = _pose(model, left_hip_adduction=20.0)
    d = _sampled_distances(model, crossed).min()
    rows = np.asarray(f(crossed)).ravel()
    assert d < D and rows.min() < 1.0


def test_the_rows_are_the_smooth_minimum_of_the_sampled_distances(model) -> None:
    """Each row is within log(pairs)/beta below the least (d_ij / D)^2 of its half of the
    left shank, and not above it."""
    f = shank_clearance_function(model, D)
    rng = np.random.default_rng(5)
    half = SHANK_SAMPLES // 2
    for _ in range(4):
        q = _pose(model, left_hip_flexion=rng.uniform(-20, 30),
                  left_hip_adduction=rng.uniform(-5, 15), left_knee_flexion=rng.uniform(0, 60),
                  right_hip_flexion=rng.uniform(-20, 30))
        c = (_sampled_distances(model, q) / D) ** 2
        rows = np.asarray(f(q)).ravel()
        for row, part in zip(rows, (c[:half], c[half:]), strict=True):
            slack = np.log(part.size) / SMOOTH_MIN_SHARPNESS
            assert part.min() - slack - 1e-9 <= row <= part.min() + 1e-9


def test_rows_at_every_point_but_the_last_under_a_cyclic_end(model) -> None:
    for cyclic, points in ((True, 6), (False, 7)):
        rows = imposed_rows(ShankClearance(model, D, cyclic_end=cyclic), model.nq)
        assert rows == [("shank_clearance", 2 * points, 1.0, np.inf)]


def test_no_distance_or_no_shanks_is_refused(model) -> None:
    with pytest.raises(ValueError, match="distance > 0"):
        ShankClearance(model, 0.0)
    pendulum = pin.Model()
    with pytest.raises(ValueError, match="lacks a left_shank, right_shank or ankle frame"):
        ShankClearance(pendulum, D)


def test_segment_distance_is_the_least_distance_between_two_segments() -> None:
    """segment_distance: crossed, parallel and end-to-end segments by hand, and random
    pairs against a dense sampling of both segments."""
    dist = segment_distance
    o = np.zeros(3)
    d, s, t = dist(np.array([-1.0, 0, 0]), np.array([1.0, 0, 0]),
                   np.array([0, -1.0, 0.3]), np.array([0, 1.0, 0.3]))
    assert (d, s, t) == pytest.approx((0.3, 0.5, 0.5))
    d, _, _ = dist(o, np.array([0, 0, 1.0]), np.array([0.2, 0, 0.5]), np.array([0.2, 0, 2.0]))
    assert d == pytest.approx(0.2)
    d, s, t = dist(o, np.array([1.0, 0, 0]), np.array([3.0, 0, 0]), np.array([2.0, 0, 0]))
    assert (d, s, t) == pytest.approx((1.0, 1.0, 1.0))
    rng = np.random.default_rng(3)
    grid = np.linspace(0.0, 1.0, 801)
    for _ in range(20):
        a1, b1, a2, b2 = rng.normal(size=(4, 3))
        d, s, t = dist(a1, b1, a2, b2)
        p = a1 + grid[:, None] * (b1 - a1)
        r = a2 + grid[:, None] * (b2 - a2)
        brute = np.linalg.norm(p[:, None] - r[None], axis=2).min()
        assert brute - 1e-4 <= d <= brute + 1e-12
        assert np.linalg.norm(a1 + s * (b1 - a1) - a2 - t * (b2 - a2)) == pytest.approx(d)


def test_shank_distances_see_a_crossing_between_the_sampled_points(model) -> None:
    """shank_distances: standing, the shanks' axes are the hip width apart; a leg adducted
    until its shank crosses the other's has them meet (0 m, where the sampled points of the
    rows stay some mm apart)."""
    q = np.stack([np.zeros(model.nq), _pose(model, left_hip_adduction=0.3 * 180 / np.pi)], 1)
    (stand, _, _), (crossed, s, t) = shank_distances(shank_ends(model, q))
    assert stand == pytest.approx(_sampled_distances(model, q[:, 0]).min())
    assert crossed < 1e-9 and 0.0 < s < 1.0 and 0.0 < t < 1.0
    assert _sampled_distances(model, q[:, 1]).min() > crossed
