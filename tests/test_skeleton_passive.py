"""Passive joint moments: signs and sizes at the range ends, the mirror rule, the model."""

from __future__ import annotations

import typing

import casadi as ca
import numpy as np
import pytest

from predyn.skeleton.passive import (
    DEFAULT_MTP,
    MTP_JOINTS,
    PassiveJoint,
    PassiveMomentModel,
    RienerEdrichLeg,
    human55_passive_joints,
    riener_edrich_legs,
)
from predyn.tasks.walk.schema import PassiveConfig

DEG = np.pi / 180


def _by_dof(names: list[str]) -> dict[str, PassiveJoint]:
    return {j.dof: j for j in human55_passive_joints(names)}


def test_limit_torques_restore_at_both_range_ends() -> None:
    """Past the upper threshold the moment is negative, below the lower one positive."""
    j = _by_dof(["right_hip_flexion", "right_knee_flexion", "right_ankle_flexion",
                 "right_toe_flexion", "l5s1_flexion"])
    hip, knee, ankle, toe = (j[f"right_{n}"] for n in ("hip_flexion", "knee_flexion",
                                                        "ankle_flexion", "toe_flexion"))
    # hip flexed to 120 deg: -2.44 exp(5.05 (2.094 - 1.81)) = -10.2 N m (extending)
    assert hip.moment(120 * DEG, 0.0) == pytest.approx(-2.44 * np.exp(5.05 * (
        120 * DEG - 1.81)) + 1.51 * np.exp(-21.88 * (120 * DEG + 0.6981)), rel=1e-12)
    assert hip.moment(120 * DEG, 0.0) < -10.0
    # knee, flexion positive: hyperextended 5 deg -> a flexing moment of a few N m; deep
    # flexion (130 deg) -> extending
    assert 1.0 < knee.moment(-5 * DEG, 0.0) < 3.0
    assert knee.moment(130 * DEG, 0.0) == pytest.approx(
        -11.03 * np.exp(11.33 * (130 * DEG - 2.4)), rel=1e-3)
    assert knee.moment(130 * DEG, 0.0) < -2.0
    assert abs(knee.moment(40 * DEG, 0.0)) < 0.1  # mid-range: nearly nothing
    # ankle dorsiflexed 35 deg (past theta2 = 29.8 deg) -> plantarflexing
    assert ankle.moment(35 * DEG, 0.0) < -10.0
    # toe: a near-hard stop at plantarflexion, the MTP spring pulling back from dorsiflexion
    assert toe.moment(-5 * DEG, 0.0) > 50.0
    assert -2.0 < toe.moment(60 * DEG, 0.0) < -1 * 60 * DEG + 1e-9
    # damping opposes the motion
    assert hip.moment(0.3, 2.0) - hip.moment(0.3, 0.0) == pytest.approx(-0.1 * 2.0)


def test_the_mtp_spring_is_chosen_by_its_source() -> None:
    """D'Hondt et al. 2024 (the joint's own spring, 1 N m/rad, PredSim's damping) by default;
    Falisse et al. 2022's 25 N m/rad and 2 N m s/rad on request; the limit torque is the
    same; anything else is an error that names the choices."""
    names = ["left_toe_flexion", "left_knee_flexion"]
    own = {j.dof: j for j in human55_passive_joints(names)}["left_toe_flexion"]
    lumped = {j.dof: j for j in human55_passive_joints(names, mtp="falisse2022")}[
        "left_toe_flexion"]
    assert (own.stiffness, own.damping) == (1.0, 0.1)
    assert (lumped.stiffness, lumped.damping) == (25.0, 2.0)
    # at 45 deg of dorsiflexion (a toe-off) the lumped spring holds the toes down with
    # 19.6 N m, the joint's own with 0.8 N m; both moving at 5 rad/s add -10 and -0.5 N m
    q = 45 * DEG
    assert lumped.moment(q, 0.0) - own.moment(q, 0.0) == pytest.approx(-24.0 * q, rel=1e-12)
    assert lumped.moment(q, 5.0) - lumped.moment(q, 0.0) == pytest.approx(-10.0)
    assert own.moment(q, 5.0) - own.moment(q, 0.0) == pytest.approx(-0.5)
    assert "D'Hondt" in own.source and "Falisse" in lumped.source
    knee = [j for j in human55_passive_joints(names, mtp="falisse2022") if "knee" in j.dof]
    assert knee == [j for j in human55_passive_joints(names) if "knee" in j.dof]
    with pytest.raises(ValueError, match="dhondt2024"):
        human55_passive_joints(names, mtp="stiff")
    # the walk schema spells the choices out (config loading does not import CasADi)
    field = PassiveConfig.model_fields["mtp"]
    assert set(typing.get_args(field.annotation)) == set(MTP_JOINTS)
    assert field.default == DEFAULT_MTP


def test_mirror_rule_gives_the_published_flexion_positive_knee() -> None:
    """Anderson's extension-positive knee, mirrored, is the Rajagopal (flexion +) row."""
    knee = _by_dof(["left_knee_flexion"])["left_knee_flexion"]
    assert (knee.k1, knee.k2, knee.k3, knee.k4) == (-11.03, 11.33, 6.09, -33.94)
    assert (knee.theta1, knee.theta2) == (-0.13, 2.4)
    q = np.linspace(-0.1, 2.3, 7)
    assert np.allclose(knee.mirrored().moment(-q, 0.0), -knee.moment(q, 0.0))
    with pytest.raises(ValueError, match="restoring"):
        PassiveJoint("x", k1=1.0, k2=1.0)


def test_spine_levels_share_the_lumbar_curve() -> None:
    """Four levels each bent by q/4 give together the one-joint lumbar moment."""
    levels = ["l5s1_flexion", "l3l4_flexion", "t12l1_flexion", "t6t7_flexion"]
    split = _by_dof(levels)["l3l4_flexion"]
    one = _by_dof(["l5s1_flexion"])["l5s1_flexion"]  # a model with one lumbar joint
    for q in (-0.3, 0.0, 0.4, 0.6):
        assert split.moment(q / 4, 0.0) == pytest.approx(one.moment(q, 0.0), rel=1e-12)


def test_riener_edrich_values() -> None:
    leg = RienerEdrichLeg("h", "k", "a")
    m_h, m_k, m_a = leg.moments(0.0, 0.0, 0.0)
    assert (m_h, m_k, m_a) == pytest.approx((8.58, 10.42, -6.39), abs=0.01)
    # the hip's passive equilibrium with a straight knee lies near 27 deg of flexion
    assert abs(leg.moments(27 * DEG, 0.0, 0.0)[0]) < 0.2
    # a dorsiflexed ankle is pulled back (plantarflexing), more with the knee straight
    assert leg.moments(0.0, 0.0, 20 * DEG)[2] < leg.moments(0.0, 60 * DEG, 20 * DEG)[2] < 0


def test_model_function_and_input_checks() -> None:
    names = ["pelvis_tx", "left_hip_flexion", "left_knee_flexion", "left_ankle_flexion",
             "left_shoulder_flexion"]
    legs = riener_edrich_legs(names)
    coupled = {legs[0].hip, legs[0].knee, legs[0].ankle}
    joints = human55_passive_joints(names, exclude=coupled)
    assert [j.dof for j in joints] == ["left_shoulder_flexion"]
    assert joints[0].damping == 0.1 and joints[0].k1 == 0.0
    model = PassiveMomentModel(names, joints, legs=legs)
    q = np.array([0.1, 0.3, 0.5, -0.2, 0.4])
    v = np.array([1.0, 0.5, -1.0, 2.0, 3.0])
    tau = np.asarray(model.function(q, v)).ravel()
    expect = np.zeros(5)
    expect[1:4] = np.array(legs[0].moments(0.3, 0.5, -0.2)) - 0.1 * v[1:4]
    expect[4] = -0.1 * 3.0
    assert np.allclose(tau, expect)
    assert tau[0] == 0.0  # no passive moment on the floating base
    assert np.allclose(model(q[:, None], v[:, None])[:, 0], tau)
    assert np.allclose(PassiveMomentModel(names, joints, scale=0.0, legs=legs)(q, v), 0.0)
    assert isinstance(model.function(ca.SX.sym("q", 5), ca.SX.sym("v", 5)), ca.SX)
    with pytest.raises(ValueError, match="no such DOF"):
        PassiveMomentModel(names, [PassiveJoint("right_knee_flexion", damping=0.1)])
    with pytest.raises(ValueError, match="given twice"):
        PassiveMomentModel(names, human55_passive_joints(names), legs=legs)
    with pytest.raises(ValueError, match="scale"):
        PassiveMomentModel(names, joints, scale=float("nan"))
