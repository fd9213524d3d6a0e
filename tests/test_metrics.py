import numpy as np
import pytest

from predyn.metrics import relative_error


def _traj(t, scale_q=1.0, scale_tau=1.0):
    q = np.vstack([np.sin(t), np.cos(t)]) * scale_q
    return {"q": q, "v": np.gradient(q, t, axis=1), "tau": np.vstack([t, -t]) * scale_tau}


def test_identical_trajectories_have_zero_error():
    t = np.linspace(0, 2, 101)
    e = relative_error(t, _traj(t), _traj(t))
    assert e.eps == e.angle == e.velocity == e.torque == 0.0


def test_errors_on_known_inputs():
    t = np.linspace(0, 2, 2001)
    ref = _traj(t)
    pred = _traj(t, scale_q=1.1, scale_tau=0.5)
    e = relative_error(t, pred, ref)
    assert e.angle == pytest.approx(0.1, rel=1e-9)
    assert e.velocity == pytest.approx(0.1, rel=1e-6)
    assert e.torque == pytest.approx(0.5, rel=1e-9)
    # eq. 3 mixes both: (0.1 |q| + 0.5 |tau|) / (|q| + |tau|)
    iq = np.trapezoid(np.abs(ref["q"]).sum(0), t)
    it = np.trapezoid(np.abs(ref["tau"]).sum(0), t)
    assert e.eps == pytest.approx((0.1 * iq + 0.5 * it) / (iq + it), rel=1e-9)
