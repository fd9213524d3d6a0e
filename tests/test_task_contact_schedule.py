"""The general contact schedule and the gait schedule that produces it."""

from __future__ import annotations

import numpy as np
import pytest

from predyn.task.contact import ContactSchedule
from predyn.tasks.walk.schedule import GaitSchedule


def test_intervals_snap_to_points_and_close_at_the_end() -> None:
    sched = ContactSchedule({"a": ((0.0, 0.32),), "b": ((0.58, 1.0),), "c": ()})
    L = sched.loaded_at(["a", "b", "c", "unknown"], 11)
    s = np.linspace(0, 1, 11)
    assert np.array_equal(s[L[0]], s[:3])  # 0.32 snaps to 0.3: [0, 0.3)
    assert L[1, -1] and s[L[1]].min() == pytest.approx(0.6)  # closed at the horizon's end
    assert not L[2].any() and not L[3].any()


@pytest.mark.parametrize("bad", [(-0.1, 0.5), (0.5, 0.5), (0.2, 1.2)])
def test_an_interval_outside_the_horizon_is_refused(bad: tuple[float, float]) -> None:
    with pytest.raises(ValueError, match="0 <= start < end <= 1"):
        ContactSchedule({"a": (bad,)})


def test_clearance_windows_are_closed() -> None:
    sched = ContactSchedule({"a": ()}, {"a": ((0.4, 0.8),)})
    c = sched.clearance_at(["a"], 11)[0]
    assert np.array_equal(np.flatnonzero(c), np.arange(4, 9))


def test_stride_schedule_wraps_the_other_foot_around_the_cycle() -> None:
    """A full cycle from the leading heel strike: the other foot is half a cycle behind."""
    gait = GaitSchedule(0.08, 0.31, 0.60)
    pts = [("right_heel", "right", "heel"), ("right_toe", "right", "forefoot"),
           ("left_heel", "left", "heel"), ("left_toe", "left", "forefoot")]
    sched = gait.contact_schedule(pts, "right", span="stride")
    assert sched.loaded["right_heel"] == ((0.0, 0.31),)
    assert sched.loaded["left_heel"] == ((0.5, 0.81),)
    # the other toe: loaded until its toe off at 10 % and again from 58 %
    (a0, b0), (a1, b1) = sched.loaded["left_toe"]
    assert (a0, a1, b1) == pytest.approx((0.0, 0.58, 1.0)) and b0 == pytest.approx(0.10)
    # each foot's clearance window is the middle half of its swing
    assert sched.clearance["right_toe"][0] == pytest.approx((0.7, 0.9))
    assert sched.clearance["left_toe"][0] == pytest.approx((0.2, 0.4))
    # a step of the same gait is the first half of the stride, twice as fast
    step = gait.contact_schedule(pts, "right", span="step")
    M = 41
    frames = [p[0] for p in pts]
    assert np.array_equal(step.loaded_at(frames, M)[:, :-1],
                          sched.loaded_at(frames, 2 * M - 1)[:, :M - 1])
