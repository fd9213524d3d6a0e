"""Grounds: heights, smooth envelopes and contact frames; the element's rows on them."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from predyn.task.contact import (
    FlatGround,
    InclinedPlane,
    Stairs,
    ground_from_description,
)


@pytest.mark.parametrize("ground", [FlatGround(0.1), InclinedPlane(np.radians(5.0)),
                                    InclinedPlane(np.radians(-5.0), 0.2),
                                    Stairs(0.17, 0.3, count=3, start=0.1)])
def test_frame_is_a_rotation_with_the_normal_off_the_surface(ground) -> None:
    R = ground.frame
    assert np.allclose(R.T @ R, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
    n, t1 = R[:, 2], R[:, 0]
    assert n[2] > 0
    # the tangent t_1 runs along the surface: h rises by t1_z per t1_x
    x = np.array([0.05, 0.2])
    if not isinstance(ground, Stairs):
        dh = ground.height(x[1], 0.0) - ground.height(x[0], 0.0)
        assert dh / (x[1] - x[0]) == pytest.approx(t1[2] / t1[0])
    assert ground_from_description(ground.describe()) == ground


def test_incline_height_and_slope() -> None:
    g = InclinedPlane(np.radians(5.0))
    assert g.height(1.0, 0.3) == pytest.approx(np.tan(np.radians(5.0)))
    with pytest.raises(ValueError, match="45 deg"):
        InclinedPlane(np.radians(50.0))


def test_stairs_envelope_lies_on_or_above_the_stair_and_meets_the_treads() -> None:
    g = Stairs(0.17, 0.3, count=3, start=0.0)
    x = np.linspace(-0.5, 1.5, 4001)
    h, e = g.height(x, 0.0), g.envelope(x, 0.0)
    assert np.all(e >= h - 5e-5 * g.rise)  # never below the stair (5e-5 rise at a nosing)
    on_tread = np.ones_like(x, bool)
    for xk in g.nosings():
        on_tread &= np.abs(x - xk + g.edge) > 2 * g.edge
    assert np.max(np.abs(e - h)[on_tread]) < 1e-3  # meets the treads away from the edges
    assert h[x < 0].max() == 0.0 and h[x > 0.9].min() == pytest.approx(3 * 0.17)
    # the envelope is smooth: CasADi differentiates it
    xs = ca.SX.sym("x")
    d = ca.Function("d", [xs], [ca.jacobian(g.envelope(xs, 0.0), xs)])
    assert np.isfinite(float(d(-0.02)))
    with pytest.raises(ValueError):
        Stairs(0.5, 0.3)
