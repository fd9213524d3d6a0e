"""The generated 55-DOF human and its sagittal reduction (predyn.skeleton.human55)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from predyn.errors import InputError
from predyn.skeleton import (
    CONTACT_FRAMES,
    HUMAN55_DOF_GROUPS,
    UNACTUATED_DOFS,
    Skeleton,
    build_human55,
    build_sagittal,
    human55_dofs,
    write_human55,
)
from predyn.skeleton.anthropometry import DE_LEVA_MALE, REFERENCE_STATURE
from predyn.skeleton.urdf_writer import mirror_name
from tests.conftest import MODELS

S = np.diag([1.0, -1.0, 1.0])  # reflection y -> -y


def _load(tmp_path: Path, text: str, name: str) -> pin.Model:
    path = tmp_path / name
    path.write_text(text)
    return pin.buildModelFromUrdf(str(path))


@pytest.fixture(scope="module")
def h55(tmp_path_factory) -> pin.Model:
    return _load(tmp_path_factory.mktemp("h55"), build_human55(), "human55.urdf")


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> pin.Model:
    return _load(tmp_path_factory.mktemp("small"), build_human55(1.60, 55.0), "small.urdf")


def _axis(model: pin.Model, data: pin.Data, jid: int) -> tuple[str, np.ndarray]:
    s = np.asarray(data.joints[jid].S).reshape(6, -1)[:, 0]
    return ("revolute", s[3:]) if np.linalg.norm(s[3:]) > 0 else ("prismatic", s[:3])


def _body_mass(model: pin.Model, link: str) -> float:
    return model.inertias[model.frames[model.getFrameId(link)].parentJoint].mass


def _feet_fk(model: pin.Model) -> pin.Data:
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    return data


# --- topology -------------------------------------------------------------------------------

def test_dof_counts(h55):
    assert h55.nq == h55.nv == 55
    assert Skeleton(h55).is_euclidean
    data = _feet_fk(h55)
    kinds = [_axis(h55, data, j)[0] for j in range(1, h55.njoints)]
    assert all(h55.joints[j].nv == 1 for j in range(1, h55.njoints))
    names = list(h55.names)[1:]
    glob = [n for n in names if n.startswith("pelvis_")]
    assert glob == list(UNACTUATED_DOFS)
    assert [kinds[names.index(n)] for n in glob] == ["prismatic"] * 3 + ["revolute"] * 3
    others = [k for n, k in zip(names, kinds, strict=True) if n not in glob]
    assert others == ["revolute"] * 49
    count = {part: len(dofs) for part, dofs in HUMAN55_DOF_GROUPS.items()}
    assert count["global"] == 6 and count["spine"] == 12 and count["neck_head"] == 5
    for side in ("left", "right"):
        assert [count[f"{side}_{p}"] for p in
                ("clavicle", "shoulder", "elbow", "wrist", "hip", "knee", "ankle", "toe")] == \
            [2, 3, 2, 2, 3, 1, 2, 1]
    assert sorted(n for g in HUMAN55_DOF_GROUPS.values() for n in g) == sorted(names)
    assert sorted(d.name for d in human55_dofs()) == sorted(names)


def test_root_is_fixed_chain_without_freeflyer(h55):
    assert h55.names[1] == "pelvis_tx" and h55.parents[1] == 0
    assert h55.existFrame("base")
    assert h55.inertias[0].mass == 0.0
    # massless intermediate links of the global chain
    for jid in range(1, 6):
        assert h55.inertias[jid].mass == 0.0
    assert h55.inertias[6].mass > 0  # pelvis hangs on pelvis_tilt


def test_limits_and_markers(h55):
    sk = Skeleton(h55)
    lo, hi = sk.position_limits
    assert np.all(lo <= 0) and np.all(hi >= 0) and np.all(lo < hi)
    assert np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))
    assert np.all(np.asarray(h55.velocityLimit) > 0)
    effort = np.asarray(h55.effortLimit)
    for jid in range(1, h55.njoints):
        name = h55.names[jid]
        iv = h55.joints[jid].idx_v
        if name in UNACTUATED_DOFS:
            assert effort[iv] == 0.0
        else:
            assert 5.0 <= effort[iv] <= 400.0, name
    iv = h55.joints[h55.getJointId("left_knee_flexion")].idx_v
    assert math.degrees(hi[iv]) == pytest.approx(135.0)
    # torque limits scale with body mass
    small = {d.name: d.effort for d in human55_dofs(1.75, 60.0)}
    big = {d.name: d.effort for d in human55_dofs(1.75, 75.0)}
    assert small["left_hip_flexion"] == pytest.approx(big["left_hip_flexion"] * 60 / 75)


# --- masses ---------------------------------------------------------------------------------

@pytest.mark.parametrize("stature,mass", [(1.75, 75.0), (1.60, 55.0), (1.95, 102.0)])
def test_total_mass_equals_body_mass(tmp_path, stature, mass):
    model = _load(tmp_path, build_human55(stature, mass), "m.urdf")
    assert Skeleton(model).total_mass == pytest.approx(mass, rel=1e-10)
    assert pin.computeTotalMass(model) == pytest.approx(mass, rel=1e-10)


def test_segment_mass_fractions_are_de_levas(h55, small):
    for model, body_mass in ((h55, 75.0), (small, 55.0)):
        frac = {n: p.mass_fraction for n, p in DE_LEVA_MALE.items()}

        def m(*links, model=model, body_mass=body_mass):
            return sum(_body_mass(model, ln) for ln in links) / body_mass

        for side in ("left", "right"):
            assert m(f"{side}_upper_arm") == pytest.approx(frac["upper_arm"], rel=1e-9)
            assert m(f"{side}_forearm") == pytest.approx(frac["forearm"], rel=1e-9)
            assert m(f"{side}_hand") == pytest.approx(frac["hand"], rel=1e-9)
            assert m(f"{side}_thigh") == pytest.approx(frac["thigh"], rel=1e-9)
            assert m(f"{side}_shank") == pytest.approx(frac["shank"], rel=1e-9)
            assert m(f"{side}_rearfoot", f"{side}_forefoot") == pytest.approx(
                frac["foot"], rel=1e-9)
            assert m(f"{side}_forefoot") == pytest.approx(0.15 * frac["foot"], rel=1e-9)
            assert m(f"{side}_clavicle") == pytest.approx(0.04 * frac["upper_trunk"], rel=1e-9)
        assert m("head", "neck") == pytest.approx(frac["head_neck"], rel=1e-9)
        assert m("pelvis", "lumbar1") == pytest.approx(frac["lower_trunk"], rel=1e-9)
        assert m("lumbar2", "lower_thorax", "thorax", "left_clavicle", "right_clavicle") == \
            pytest.approx(frac["mid_trunk"] + frac["upper_trunk"], rel=1e-9)
        assert m("pelvis", "lumbar1", "lumbar2", "lower_thorax", "thorax", "left_clavicle",
                 "right_clavicle") == pytest.approx(frac["trunk"], rel=1e-9)


def test_limb_segment_com_and_inertia_from_de_leva(h55):
    k = 1.75 / REFERENCE_STATURE
    for link, key in (("left_thigh", "thigh"), ("right_upper_arm", "upper_arm"),
                      ("left_shank", "shank"), ("right_forearm", "forearm")):
        p = DE_LEVA_MALE[key]
        inertia = h55.inertias[h55.frames[h55.getFrameId(link)].parentJoint]
        length = p.length * k
        np.testing.assert_allclose(inertia.lever, [0, 0, -p.com_fraction * length], atol=1e-9)
        mass = inertia.mass
        np.testing.assert_allclose(
            np.diag(inertia.inertia),
            [mass * (p.r_sag * length) ** 2, mass * (p.r_trans * length) ** 2,
             mass * (p.r_long * length) ** 2], rtol=1e-9)
        off = inertia.inertia - np.diag(np.diag(inertia.inertia))
        assert np.abs(off).max() == 0.0


def test_inertias_physical(h55):
    for jid in range(1, h55.njoints):
        inertia = h55.inertias[jid]
        if inertia.mass == 0:
            continue
        ev = np.linalg.eigvalsh(inertia.inertia)
        assert ev.min() > 0
        assert ev[0] + ev[1] >= ev[2] * (1 - 1e-9)  # triangle inequality


def test_whole_foot_keeps_de_leva_com(h55):
    data = _feet_fk(h55)
    lf = DE_LEVA_MALE["foot"].length * 1.75 / REFERENCE_STATURE
    heel = data.oMf[h55.getFrameId("left_heel")].translation
    ms, cs = [], []
    for link in ("left_rearfoot", "left_forefoot"):
        ms.append(_body_mass(h55, link))
        cs.append(data.oMf[h55.getFrameId(f"{link}_com")].translation)
    com = sum(m * c for m, c in zip(ms, cs, strict=True)) / sum(ms)
    assert com[0] - heel[0] == pytest.approx(DE_LEVA_MALE["foot"].com_fraction * lf, rel=1e-9)


# --- symmetry -------------------------------------------------------------------------------

def test_exact_mirror_symmetry_of_twins(h55):
    data = _feet_fk(h55)
    twins = [j for j in range(1, h55.njoints) if h55.names[j].startswith("left_")]
    assert len(twins) == (2 + 3 + 2 + 2) + (3 + 1 + 2 + 1)
    for jl in twins:
        jr = h55.getJointId(mirror_name(h55.names[jl]))
        assert jr < h55.njoints
        pl, pr = h55.jointPlacements[jl], h55.jointPlacements[jr]
        np.testing.assert_array_equal(pr.translation, S @ pl.translation)
        np.testing.assert_array_equal(pr.rotation, S @ pl.rotation @ S)
        _, al = _axis(h55, data, jl)
        _, ar = _axis(h55, data, jr)
        np.testing.assert_array_equal(ar, [-al[0], al[1], -al[2]])
        il, ir = h55.joints[jl], h55.joints[jr]
        for arr in ("lowerPositionLimit", "upperPositionLimit"):
            assert getattr(h55, arr)[ir.idx_q] == getattr(h55, arr)[il.idx_q]
        for arr in ("effortLimit", "velocityLimit"):
            assert getattr(h55, arr)[ir.idx_v] == getattr(h55, arr)[il.idx_v]
        yl, yr = h55.inertias[jl], h55.inertias[jr]
        assert yr.mass == yl.mass
        np.testing.assert_array_equal(yr.lever, S @ yl.lever)
        np.testing.assert_array_equal(yr.inertia, S @ yl.inertia @ S)
    # frames: every left frame has a mirrored right twin at q = 0
    for f in h55.frames:
        if f.name.startswith("left_"):
            fr = h55.frames[h55.getFrameId(mirror_name(f.name))]
            np.testing.assert_array_equal(
                data.oMf[h55.getFrameId(fr.name)].translation,
                S @ data.oMf[h55.getFrameId(f.name)].translation)
    # central bodies lie in the sagittal plane
    for jid in range(1, h55.njoints):
        if not h55.names[jid].startswith(("left_", "right_")):
            assert h55.jointPlacements[jid].translation[1] == 0.0
            assert h55.inertias[jid].lever[1] == 0.0


def _mirror_map(model: pin.Model) -> tuple[np.ndarray, np.ndarray]:
    """Permutation and signs from the axes (the rule of the module docstring)."""
    data = _feet_fk(model)
    perm = np.zeros(model.nv, dtype=int)
    sign = np.zeros(model.nv)
    for j in range(1, model.njoints):
        k = model.getJointId(mirror_name(model.names[j]))
        kind, a = _axis(model, data, j)
        _, b = _axis(model, data, k)
        ref = np.array([a[0], -a[1], a[2]]) if kind == "prismatic" else np.array(
            [-a[0], a[1], -a[2]])
        s = 1.0 if np.allclose(ref, b) else (-1.0 if np.allclose(ref, -b) else 0.0)
        assert s != 0.0, model.names[j]
        perm[model.joints[k].idx_v] = model.joints[j].idx_v
        sign[model.joints[k].idx_v] = s
    return perm, sign


def test_mirror_map_from_axes_is_an_exact_symmetry_of_the_dynamics(h55):
    perm, sign = _mirror_map(h55)
    flipped = {h55.names[j] for j in range(1, h55.njoints) if sign[h55.joints[j].idx_v] < 0}
    assert flipped == {"pelvis_ty", "pelvis_list", "pelvis_rotation", "neck_bending",
                       "neck_rotation", "head_rotation",
                       *(f"{lvl}_{k}" for lvl in ("l5s1", "l3l4", "t12l1", "t6t7")
                         for k in ("bending", "rotation"))}
    data = h55.createData()
    rng = np.random.default_rng(1)
    for _ in range(3):
        q, v, a = rng.uniform(-0.6, 0.6, 55), rng.normal(size=55), rng.normal(size=55)
        t_of_mirror = pin.rnea(h55, data, sign * q[perm], sign * v[perm], sign * a[perm]).copy()
        tau = pin.rnea(h55, data, q, v, a)
        np.testing.assert_allclose(t_of_mirror, sign * tau[perm], atol=1e-11 * np.abs(tau).max())


# --- standing posture -----------------------------------------------------------------------

@pytest.mark.parametrize("fixture", ["h55", "small"])
def test_standing_feet_on_ground_and_vertex_at_stature(fixture, request):
    model = request.getfixturevalue(fixture)
    stature = 1.75 if fixture == "h55" else 1.60
    data = _feet_fk(model)
    for name in CONTACT_FRAMES:
        assert abs(data.oMf[model.getFrameId(name)].translation[2]) < 1e-12, name
    z = [data.oMf[i].translation[2] for i in range(model.nframes)]
    assert min(z) > -1e-12
    assert data.oMf[model.getFrameId("head_vertex")].translation[2] == pytest.approx(stature)
    parents = {n: model.frames[model.getFrameId(n)].parentJoint for n in CONTACT_FRAMES}
    for side in ("left", "right"):
        assert model.names[parents[f"{side}_heel"]] == f"{side}_subtalar"
        for p in ("met1", "met5", "toe"):
            assert model.names[parents[f"{side}_{p}"]] == f"{side}_toe_flexion"
        heel, toe = (data.oMf[model.getFrameId(f"{side}_{p}")].translation for p in ("heel", "toe"))
        foot = DE_LEVA_MALE["foot"].length * stature / REFERENCE_STATURE
        assert toe[0] - heel[0] == pytest.approx(foot)
        m1, m5 = (data.oMf[model.getFrameId(f"{side}_{p}")].translation for p in ("met1", "met5"))
        assert heel[0] < m1[0] < toe[0]
        assert abs(m1[1]) < abs(m5[1])  # first metatarsal medial
    com = pin.centerOfMass(model, data, pin.neutral(model))
    assert 0.55 <= com[2] / stature <= 0.58
    assert com[1] == pytest.approx(0.0, abs=1e-12)
    heel_x = data.oMf[model.getFrameId("left_heel")].translation[0]
    toe_x = data.oMf[model.getFrameId("left_toe")].translation[0]
    assert heel_x < com[0] < toe_x  # standing balance at q = 0


# --- files, determinism, inputs -------------------------------------------------------------

def test_committed_models_are_the_generator_output():
    assert (MODELS / "human55.urdf").read_text() == build_human55()
    assert (MODELS / "sagittal.urdf").read_text() == build_sagittal()
    assert (MODELS / "sagittal_arms.urdf").read_text() == build_sagittal(arms=True)


def test_deterministic_and_atomic_write(tmp_path):
    assert build_human55(1.8, 80.0) == build_human55(1.8, 80.0)
    assert build_human55(1.8, 80.0) != build_human55()
    out = write_human55(tmp_path / "sub" / "h.urdf", 1.8, 80.0)
    assert out.read_text() == build_human55(1.8, 80.0)
    assert sorted(p.name for p in out.parent.iterdir()) == ["h.urdf"]


@pytest.mark.parametrize("stature,mass,key", [
    (0.0, 75.0, "stature"), (-1.7, 75.0, "stature"), (float("nan"), 75.0, "stature"),
    (5.0, 75.0, "stature"), ("tall", 75.0, "stature"), (1.75, 0.0, "mass"),
    (1.75, -3.0, "mass"), (1.75, 900.0, "mass"), (1.75, float("inf"), "mass"),
])
def test_bad_subject_raises_input_error_naming_the_parameter(stature, mass, key):
    with pytest.raises(InputError) as info:
        build_human55(stature, mass)
    assert info.value.key == key and key in str(info.value)
    with pytest.raises(InputError):
        build_sagittal(stature, mass)


# --- sagittal model -------------------------------------------------------------------------

@pytest.mark.parametrize("arms, toes", [(False, False), (True, False), (False, True)])
def test_sagittal_model_matches_human55(tmp_path, h55, arms, toes):
    model = _load(tmp_path, build_sagittal(arms=arms, toes=toes), "sag.urdf")
    assert model.nq == model.nv == 10 + 2 * arms + 2 * toes
    names = list(model.names)[1:]
    assert names[:4] == ["pelvis_tx", "pelvis_tz", "pelvis_tilt", "l5s1_flexion"]
    assert set(names) <= set(h55.names)
    data, d55 = _feet_fk(model), _feet_fk(h55)
    # shared joints: same axes and limits as human55 (l5s1_flexion, joint 4, takes the range
    # of the whole thoracolumbar spine)
    for j in range(1, model.njoints):
        jh = h55.getJointId(model.names[j])
        np.testing.assert_array_equal(_axis(model, data, j)[1], _axis(h55, d55, jh)[1])
        if j != 4:
            assert model.upperPositionLimit[j - 1] == h55.upperPositionLimit[
                h55.joints[jh].idx_q]
        assert model.effortLimit[j - 1] == h55.effortLimit[h55.joints[jh].idx_v]
    for j in range(1, model.njoints):
        assert abs(_axis(model, data, j)[1][1]) == 1.0 or model.names[j] in (
            "pelvis_tx", "pelvis_tz")
    assert math.degrees(model.upperPositionLimit[3]) == pytest.approx(80.0)
    assert Skeleton(model).total_mass == pytest.approx(75.0, rel=1e-10)
    c55 = pin.centerOfMass(h55, d55, pin.neutral(h55))
    c = pin.centerOfMass(model, data, pin.neutral(model))
    np.testing.assert_allclose(c, c55, atol=1e-9)
    for name in (*CONTACT_FRAMES, "head_vertex"):
        np.testing.assert_allclose(data.oMf[model.getFrameId(name)].translation,
                                   d55.oMf[h55.getFrameId(name)].translation, atol=1e-12)
    # lumped bodies: whole-body inertia about the CoM equals human55's at q = 0
    for m, d in ((model, data), (h55, d55)):
        pin.ccrba(m, d, pin.neutral(m), np.zeros(m.nv))
    np.testing.assert_allclose(data.Ig.inertia, d55.Ig.inertia, rtol=1e-9, atol=1e-9)
    # the legs are planar in the sagittal plane, mirror images of each other
    for side in ("left", "right"):
        assert model.existFrame(f"{side}_foot") != toes
        assert model.existFrame(f"{side}_toe_flexion") == toes
    jl, jr = model.getJointId("left_ankle_flexion"), model.getJointId("right_ankle_flexion")
    np.testing.assert_array_equal(model.inertias[jr].inertia,
                                  S @ model.inertias[jl].inertia @ S)
    if toes:  # human55's own rear foot and forefoot, the same toe joint
        for joint in ("left_ankle_flexion", "left_toe_flexion"):
            child, child55 = model.inertias[model.getJointId(joint)], h55.inertias[
                h55.getJointId("left_subtalar" if "ankle" in joint else joint)]
            assert child.mass == pytest.approx(child55.mass, rel=1e-12)


def test_skeleton_physical_facts_come_from_the_model():
    sk = Skeleton.from_urdf(MODELS / "human55.urdf", visuals=False)
    np.testing.assert_allclose(sk.gravity, sk.model.gravity.linear)
    assert sk.body_weight == pytest.approx(sk.total_mass * np.linalg.norm(sk.gravity))
    sk.model.gravity.linear = np.array([0.0, 0.0, -1.62])  # the moon: the weight follows
    assert sk.body_weight == pytest.approx(sk.total_mass * 1.62)
    twins = sk.twin_dofs
    names = sk.dof_names
    i = names.index("left_knee_flexion")
    assert names[twins[i]] == "right_knee_flexion" and twins[twins[i]] == i
    assert all(names[twins[k]] == names[k] for k in range(len(names))
               if not names[k].startswith(("left_", "right_")))
    rot = set(sk.rotational_dofs)
    assert names.index("pelvis_tx") not in rot and i in rot


def test_the_arm_below_the_girdle_is_shoulder_elbow_and_wrist() -> None:
    from predyn.skeleton.human55 import arm_below_girdle

    assert arm_below_girdle() == ("left_shoulder_flexion", "left_shoulder_abduction",
                                  "left_shoulder_rotation", "left_elbow_flexion",
                                  "left_elbow_pronation", "left_wrist_flexion",
                                  "left_wrist_deviation")
    assert arm_below_girdle("right") == tuple(d.replace("left_", "right_")
                                              for d in arm_below_girdle("left"))
