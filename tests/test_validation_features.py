"""Gait features of a walk from arrays (predyn.validation.features), on a synthetic walk."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from predyn.solution import Solution
from predyn.validation import features as F
from tests import validation_synthetic as syn

OFFSET = 11.6
DENSE = np.linspace(0.0, 100.0, 100001)


def _cycle(tmp_path, **pelvis):
    folder = syn.write_synthetic_walk(tmp_path / "walk", pelvis)
    cycle = Solution.load(folder / "cycle")
    model = pin.buildModelFromUrdf(str(syn.HUMAN55))
    frames = [f"{s}_{n}" for s in ("left", "right") for n in ("heel", "met1", "met5", "toe")]
    return cycle, model, frames


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    cycle, model, frames = _cycle(tmp_path_factory.mktemp("syn"))
    return cycle, model, frames, F.walk_cycle(cycle, syn.BW, syn.MASS, OFFSET, model, frames)


def _extremum(f, kind: str, lo: float, hi: float) -> tuple[float, float]:
    p = DENSE[(DENSE >= lo) & (DENSE <= hi)]
    y = f(p)
    i = np.argmax(y) if kind == "max" else np.argmin(y)
    return float(y[i]), float(p[i])


def test_events_come_from_the_forces_not_the_labels(walk) -> None:
    *_, wc = walk
    # the summary says the left foot leads; the forces say the right one strikes first
    assert wc.side == "right"
    assert wc.heel_strike_s == pytest.approx(syn.HS, abs=0.002)
    assert wc.stance_pct == pytest.approx(60.0, abs=0.5)
    assert wc.toe_off_pct == pytest.approx(60.0, abs=0.5)
    assert wc.double_support_pct == pytest.approx(20.0, abs=0.5)


def test_curves_are_the_analytic_ones_in_lab_conventions(walk) -> None:
    *_, wc = walk
    # on the phase of the detected heel strike (within 2 ms of the true one, above)
    p = wc.pct + (wc.heel_strike_s - syn.HS) / syn.T2 * 100.0
    np.testing.assert_allclose(wc.curves["knee_flexion"], syn.knee(p), atol=0.05)
    np.testing.assert_allclose(wc.curves["hip_flexion"], syn.hip(p) + OFFSET, atol=0.05)
    np.testing.assert_allclose(wc.curves["pelvic_tilt"], OFFSET, atol=1e-9)
    np.testing.assert_allclose(wc.curves["ankle_dorsiflexion"], syn.ankle(p), atol=0.05)
    np.testing.assert_allclose(wc.curves["shoulder_flexion"], syn.shoulder_flexion(p), atol=0.05)
    np.testing.assert_allclose(wc.curves["elbow_flexion"], syn.elbow(p), atol=0.05)
    np.testing.assert_allclose(wc.curves["knee_extensor_moment"], syn.knee_extensor_moment(p),
                               atol=0.01)
    # forces: 0.5 % of the cycle either side of the jumps at heel strike and toe off is the
    # quadratic interpolant's transition
    away = (np.abs(p - 60.0) > 0.6) & (p > 0.6) & (p < 99.4)
    np.testing.assert_allclose(wc.curves["vgrf_bw"][away], syn.vgrf(p)[away], atol=2e-3)
    np.testing.assert_allclose(wc.curves["apgrf_bw"][away], syn.apgrf(p)[away], atol=2e-3)


def test_curve_features_match_the_analytic_extrema(walk) -> None:
    *_, wc = walk
    p, c = wc.pct, wc.curves
    value, where = F.extremum("max", 50, 100)(p, c["knee_flexion"])
    exp_v, exp_p = _extremum(syn.knee, "max", 50, 100)
    assert value == pytest.approx(exp_v, abs=0.2) and where == pytest.approx(exp_p, abs=0.5)
    value, _ = F.extremum("min", 20, 55)(p, c["knee_flexion"])
    assert value == pytest.approx(_extremum(syn.knee, "min", 20, 55)[0], abs=0.2)
    value, where = F.extremum("max", 60, 100)(p, c["hip_flexion"])
    assert value == pytest.approx(20.0 + OFFSET, abs=0.2) and where == pytest.approx(90, abs=0.5)
    shape = F.vgrf_shape(p, c["vgrf_bw"])
    first = _extremum(syn.vgrf, "max", 0, 30)
    second = _extremum(syn.vgrf, "max", 30, 60 - 1e-9)
    valley = _extremum(syn.vgrf, "min", first[1], second[1])
    for got, exp in ((shape["first"], first), (shape["second"], second),
                     (shape["valley"], valley)):
        assert got[0] == pytest.approx(exp[0], abs=5e-3)
        assert got[1] == pytest.approx(exp[1], abs=0.5)
    assert F.local_maxima(p, c["vgrf_bw"]) == 2
    value, where = F.extremum("min", 0, 30)(p, c["apgrf_bw"])
    assert value == pytest.approx(-0.15, abs=1e-3) and where == pytest.approx(15.0, abs=0.5)
    assert F.peak_abs(p, c["knee_extensor_moment"])[0] == pytest.approx(0.4, abs=0.005)
    assert wc.scalars["knee_moment_zigzag"] < 1e-3  # a smooth curve


def test_model_figures_against_pinocchio(walk) -> None:
    cycle, model, frames, wc = walk
    data = model.createData()
    q = cycle.sample((wc.heel_strike_s + wc.pct / 100.0 * syn.T2) % syn.T2)["q"]
    com = np.array([pin.centerOfMass(model, data, q[:, j]) for j in range(q.shape[1])]).T
    assert wc.scalars["com_vertical_excursion"] == pytest.approx(np.ptp(com[2]), abs=1e-9)
    assert wc.scalars["com_lateral_excursion"] == pytest.approx(np.ptp(com[1]), abs=1e-9)
    assert wc.scalars["com_vertical_excursion"] > 0.01  # the pelvis bobs 4 cm

    def foot(side, qj):
        pin.framesForwardKinematics(model, data, qj)
        return np.array([data.oMf[model.getFrameId(f)].translation for f in frames
                         if f.startswith(side)])

    # the pelvis does not roll or turn, so the heels' lateral distance is the model's own
    q0 = np.zeros(model.nq)
    y = {s: foot(s, q0)[0, 1] for s in ("left", "right")}
    assert wc.scalars["step_width"] == pytest.approx(abs(y["left"] - y["right"]), abs=1e-9)
    single = (wc.pct > 10.5) & (wc.pct < 49.5) | (wc.pct > 60.5) & (wc.pct < 99.5)
    d = min(np.min(np.linalg.norm(foot("left", q[:, j])[:, None] - foot("right", q[:, j])[None],
                                  axis=2)) for j in np.flatnonzero(single))
    assert wc.scalars["min_foot_distance"] == pytest.approx(d, abs=1e-3)


def test_pelvis_signs_follow_the_lab(tmp_path) -> None:
    """Right limb: obliquity (ipsilateral up +) = -pelvis_list, rotation (ipsilateral
    forward +) = +pelvis_rotation; the planar check: no pelvis_ty, no lateral excursion."""
    cycle, model, frames = _cycle(tmp_path, pelvis_list=4.0, pelvis_rotation=6.0)
    wc = F.walk_cycle(cycle, syn.BW, syn.MASS, OFFSET, model, frames)
    assert wc.side == "right"
    expected = np.sin(2 * np.pi * (wc.pct / 100.0 + (wc.heel_strike_s - syn.HS) / syn.T2))
    np.testing.assert_allclose(wc.curves["pelvic_obliquity"], -4.0 * expected, atol=0.05)
    np.testing.assert_allclose(wc.curves["pelvic_rotation"], 6.0 * expected, atol=0.05)
    # with the pelvis list, the right (ipsilateral) hip joint really is higher
    data = model.createData()
    qj = cycle.sample(np.array([syn.HS + 0.75 * syn.T2]))["q"][:, 0]  # list = -4 deg there
    pin.framesForwardKinematics(model, data, qj)
    z = {s: data.oMf[model.getFrameId(f"{s}_thigh")].translation[2] for s in ("left", "right")}
    assert z["right"] > z["left"] and wc.curves["pelvic_obliquity"][300] > 0  # 75 %
    # ... and with the pelvis turned (rotation +6 deg at 25 %) the right hip is ahead
    qj = cycle.sample(np.array([syn.HS + 0.25 * syn.T2]))["q"][:, 0]
    pin.framesForwardKinematics(model, data, qj)
    x = {s: data.oMf[model.getFrameId(f"{s}_thigh")].translation[0] for s in ("left", "right")}
    assert x["right"] > x["left"] and wc.curves["pelvic_rotation"][100] > 0  # 25 %


def test_no_model_says_so(tmp_path) -> None:
    cycle, _, frames = _cycle(tmp_path)
    wc = F.walk_cycle(cycle, syn.BW, syn.MASS, OFFSET, None, frames)
    assert "step_width" not in wc.scalars and "could not be loaded" in wc.missing["step_width"]


def test_no_heel_strike_is_an_input_error(tmp_path) -> None:
    cycle, model, frames = _cycle(tmp_path)
    cycle.extras["grf_left"] = np.zeros_like(cycle.extras["grf_left"])
    with pytest.raises(F.InputError, match="no heel strike of the left foot"):
        F.walk_cycle(cycle, syn.BW, syn.MASS, OFFSET, model, frames)


def test_small_functions() -> None:
    assert F.zigzag(np.array([0.0, 1.0, 0.0, 1.0, 0.0])) == pytest.approx(1.0)
    assert F.zigzag(np.linspace(0, 1, 9)) == pytest.approx(0.0, abs=1e-12)
    x = np.linspace(0, 2 * np.pi, 50)
    assert F.correlation(np.sin(x), -np.sin(x)) == pytest.approx(-1.0)
    assert np.isnan(F.correlation(np.ones(5), np.arange(5.0)))
    t = np.linspace(0, 1, 100, endpoint=False)
    strikes, offs = F.foot_events(t, np.where((t >= 0.2) & (t < 0.7), 1.0, 0.0))
    assert strikes == [pytest.approx(0.2, abs=0.01)] and offs == [pytest.approx(0.7, abs=0.01)]
