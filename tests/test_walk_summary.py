"""The walk summary's geometry (predyn.tasks.walk.summary)."""

from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull

from predyn.tasks.walk.summary import _inside


def test_inside_agrees_with_scipy_convex_hull_on_random_supports() -> None:
    # 2-6 contact points of a foot, a point near them: the hull's own test as the reference
    rng = np.random.default_rng(11)
    seen = {True: 0, False: 0}
    for _ in range(400):
        pts = rng.normal(size=(int(rng.integers(3, 7)), 2)) * 0.05
        point = rng.normal(size=2) * 0.04
        hull = ConvexHull(pts)
        expected = bool(np.all(hull.equations[:, :2] @ point + hull.equations[:, 2] <= 1e-6))
        assert _inside(point, pts) is expected
        seen[expected] += 1
    assert min(seen.values()) > 50  # both answers were tested


def test_inside_a_segment_and_a_point() -> None:
    seg = np.array([[0.0, 0.0], [0.1, 0.0], [0.05, 0.0]])  # collinear: a segment
    assert _inside(np.array([0.07, 0.00005]), seg)
    assert not _inside(np.array([0.07, 0.001]), seg)
    assert not _inside(np.array([0.12, 0.0]), seg)
    one = np.array([[0.02, 0.03], [0.02, 0.03]])
    assert _inside(np.array([0.02, 0.03]), one)
    assert not _inside(np.array([0.02, 0.031]), one)


def test_inside_the_edges_and_corners_of_a_square() -> None:
    square = np.array([[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1], [0.05, 0.05]])
    assert _inside(np.array([0.1, 0.05]), square)          # on an edge
    assert _inside(np.array([0.1 + 5e-7, 0.05]), square)   # within the tolerance
    assert not _inside(np.array([0.1 + 5e-6, 0.05]), square)
    assert _inside(np.array([0.0, 0.0]), square)           # a corner


def test_the_report_says_when_an_arm_is_inside_the_trunk() -> None:
    from predyn.tasks.walk.run import arm_warning

    assert arm_warning(None) == "" and arm_warning(1.0) == "" and arm_warning(0.97) == ""
    said = arm_warning(0.018)
    assert "through the trunk" in said and "0.02 < 1" in said and "arm_clearance: true" in said


def test_the_report_says_when_the_legs_pass_through_each_other() -> None:
    from predyn.tasks.walk.run import legs_warning

    assert legs_warning(None) == "" and legs_warning(0.059) == "" and legs_warning(0.02) == ""
    said = legs_warning(0.0001)
    assert "legs pass through each other" in said and "0.000 m apart" in said
    assert "contact.min_shank_distance" in said


def test_the_report_counts_the_iterations_of_every_solve_of_a_run() -> None:
    """A cold walk runs the sagittal stage, the held arms and the walk: the report's count
    is their sum, each stage named, a stage that did not converge said so."""
    from types import SimpleNamespace

    from predyn.solution import with_earlier
    from predyn.tasks.walk.run import report

    def solve(iterations: int, converged: bool = True) -> SimpleNamespace:
        return SimpleNamespace(converged=converged, status="Solve_Succeeded",
                               iterations=iterations, solve_time_s=iterations / 10.0,
                               objective=1.0, summary={})

    alone = solve(36)
    assert "; 36 iterations, 3.6 s solve," in report(alone)
    stage, held, last = solve(34), solve(146, converged=False), solve(36)
    held = with_earlier(held, stage, "sagittal stage")  # the order of run and solve_from
    last = with_earlier(last, held, "the arms held")
    assert [e["stage"] for e in last.summary["earlier_solves"]] == [
        "sagittal stage", "the arms held (not converged)"]
    assert ("216 iterations in 3 solves (sagittal stage 34, the arms held (not converged) "
            "146, the last 36), 21.6 s solve,") in report(last)
    # a last solve whose left-out rows held (RelaxedFirst.holds) says so
    last.summary["relaxed_rows_hold"] = "without the foot separation"
    assert ("the last 36), 21.6 s solve (the last solved without the foot separation: the "
            "rows it leaves out hold there),") in report(last)
