"""Generator of the 55-DOF digital human (``models/human55.urdf``) and its sagittal reduction.

Topology after the predictive-dynamics digital human of Abdel-Malek, Arora et al. (Xiang et al.
2010, Fig. 18): 6 global DOF at the pelvis + 49 revolute DOF (spine 12, neck/head 5, each
clavicle 2, shoulder 3, elbow 2, wrist 2, hip 3, knee 1, ankle 2, toe 1).

Conventions
-----------
* World: x forward, y left, z up. Every link and joint frame is parallel to the world axes in
  the standing posture, so the axes listed below are world axes at q = 0.
* **q = 0 is upright standing**: legs and arms vertical (palms facing the thighs, thumbs
  forward), feet parallel pointing forward, the lowest foot points (heel, metatarsal heads,
  toe tip) on the ground plane z = 0 and the vertex of the head at z = stature. ``pelvis_tz``
  is the vertical displacement of the mid-hip point from its standing height.
* The root link ``base`` is massless and fixed to the world; the 6 global DOF are a chain of
  URDF joints with massless intermediate links (no free-flyer: nq == nv == 55, q is a plain
  vector). Order ``pelvis_tx, pelvis_ty, pelvis_tz`` (prismatic along world x, y, z), then
  ``pelvis_rotation`` (yaw, z), ``pelvis_list`` (obliquity, x), ``pelvis_tilt`` (y): the
  intrinsic z-x-y sequence is singular only at 90 deg of list, far from walking.
* Global DOF are **unactuated: their URDF effort is 0** (a marker, not a limit; see
  :data:`UNACTUATED_DOFS`). Every joint has a velocity limit.
* Velocity indices follow Pinocchio's depth-first traversal, in which urdfdom takes a link's
  children in alphabetical order of joint name: global 0-5, spine 6-17, left arm 18-26,
  neck/head 27-31, right arm 32-40, left leg 41-47, right leg 48-54. Look DOF up by name
  (``Skeleton.dof_index``) rather than by these numbers.
* Multi-DOF anatomical joints are chains of revolutes at one point, proximal to distal in the
  order given below, with massless intermediate links named ``<dof>_link``.
* **Left/right symmetry** is exact: every right-side number is the left-side number reflected
  in code (y -> -y). A twin's rotation axis is the reflection of the left one as an axial
  vector, (ax, ay, az) -> (-ax, ay, -az), so a positive angle means the same anatomical motion
  on both sides (flexion, adduction, internal rotation, ...). Flexion axes (along y) are
  identical on both sides; ab/adduction and axial-rotation axes (x, z) change sign. The mirror
  map of a state is then q_right' = q_left for twins, and a sign flip for the central DOF
  whose axis lies in the x-z plane (pelvis_ty, pelvis_list, pelvis_rotation, spine and neck
  lateral bending and axial rotation, head_rotation).

Joints (positive direction; left-side axis; ranges and torque limits: :func:`human55_dofs`)
-----------------------------------------------------------------------------------------
=========================  ===========================================  =================
DOF                        positive =                                   axis (left)
=========================  ===========================================  =================
pelvis_tx/ty/tz            forward / leftward / upward translation      x / y / z
pelvis_rotation            yaw to the left                              +z
pelvis_list                obliquity, left hip up                       +x
pelvis_tilt                anterior tilt (pitch forward)                +y
<lvl>_flexion              trunk flexion (bending forward)              +y
<lvl>_bending              lateral bending to the right                 +x
<lvl>_rotation             axial rotation to the left                   +z
   lvl = l5s1, l3l4, t12l1, t6t7 (spinal levels of the four 3-DOF joints)
neck_flexion/bending/rot.  as the spine (C7/T1 joint, lumps C2-T1)      +y / +x / +z
head_flexion/rotation      as the spine (C0-C2 joint)                   +y / +z
*_clavicle_elevation       elevation of the lateral end                 +x
*_clavicle_protraction     protraction (lateral end forward)            -z
*_shoulder_flexion         flexion (arm forward)                        -y
*_shoulder_abduction       abduction (arm sideways out)                 +x
*_shoulder_rotation        internal rotation                            -z
*_elbow_flexion            flexion                                      -y
*_elbow_pronation          forearm pronation (from thumb-forward)       -z
*_wrist_flexion            palmar flexion                               -x
*_wrist_deviation          radial deviation                             -y
*_hip_flexion              flexion (thigh forward)                      -y
*_hip_adduction            adduction                                    -x
*_hip_rotation             internal rotation                            -z
*_knee_flexion             flexion                                      +y
*_ankle_flexion            dorsiflexion                                 -y
*_subtalar                 inversion (supination) about Inman's axis    see below
*_toe_flexion              MTP dorsiflexion (toes up), like the ankle   -y
=========================  ===========================================  =================

The subtalar axis is oblique (Inman 1976, *The joints of the ankle*: 42 deg above the
horizontal, 23 deg medial to the long axis of the foot), through the ankle joint centre.

Segments and mass properties
----------------------------
de Leva (1996) male parameters (:mod:`predyn.skeleton.anthropometry`), lengths scaled by
stature / 1.741 m and masses by body mass. The vertical stack uses de Leva's lengths exactly:
vertex -> C7 -> xiphoid -> omphalion -> mid-hip -> knee -> lateral malleolus covers 97.78 % of
the stature; the remaining 2.22 % is the height of the ankle joint above the ground, which
puts the vertex at the stature. Splits of de Leva segments into model segments conserve the
segment's mass and CoM, and its principal moments when the parts are locked together
(:func:`~predyn.skeleton.anthropometry.distribute_inertia`):

* trunk (43.46 %): de Leva's lower/mid/upper trunk are cut at the spinal joints under a linear
  mass density fitted to each part's CoM: ``pelvis`` = lower trunk below L5/S1 (placed halfway
  between the mid-hip point and the omphalion), ``lumbar1`` (L4-L5) = the rest of the lower
  trunk up to L3/L4 (at the omphalion, the umbilicus' level), ``lumbar2`` (L1-L3) = mid trunk up
  to T12/L1 (55 % of the way to the xiphoid), ``lower_thorax`` (T7-T12) = the rest of the mid
  trunk and the upper trunk up to T6/T7 (33 % of the way from the xiphoid to C7), ``thorax`` =
  the upper trunk above T6/T7;
* clavicles: each takes 4 % of de Leva's upper trunk (0.64 % of body mass: the shoulder
  girdle's share, a modelling choice), the upper trunk keeps the rest; the clavicle spans the
  sternoclavicular joint to the glenohumeral joint centre, radii of gyration 0.30 L
  (transverse) and 0.10 L (long axis, y) as a slender segment;
* head+neck (6.94 %): the head joint (C0-C2) at 55 % of the vertex -> C7 length; ``neck`` takes
  20 % of the mass with its CoM mid-length, ``head`` the rest with the CoM that conserves de
  Leva's;
* foot (1.37 %): heel 0.20 foot lengths behind the ankle, toe joint (MTP axis, medio-lateral)
  at the metatarsal heads 0.73 foot lengths from the heel, 0.5 ankle heights above the ground.
  ``rearfoot`` (heel -> MTP, 73 % of the length) takes 85 % of the mass, ``forefoot`` (toes,
  27 % of the length) 15 % with its CoM mid-length; with these shares both parts have their
  CoM at their own mid-length and the locked pair keeps de Leva's CoM and moments (a 70/30 mass
  split would need more inertia than the whole foot has). CoMs sit half the ankle (MTP) height
  above the sole. The foot's long axis is x: Ixx uses r_long, Iyy r_trans, Izz r_sag.

Breadths (fractions of stature H): hip joint centres 0.051 H each side of the midline
(Harrington et al. 2007, J. Biomech. 40:595, ML = 0.33 PW + 7.3 mm with a pelvic width PW of
0.25 m at 1.75 m); glenohumeral centres at 0.800 H height and 0.110 H from the midline (Drillis
& Contini 1966 in Winter 2009, *Biomechanics and Motor Control of Human Movement*, Fig. 4.1:
acromion height 0.818 H and biacromial breadth 0.259 H, the joint centre ~ 3 cm below and
medial to the acromion; with de Leva's arm lengths the elbow and wrist then fall within 1.5 cm
of Drillis & Contini's 0.630 H and 0.485 H); sternoclavicular joints 0.015 H from the midline at
the height of the glenohumeral centres; foot breadth 0.055 H (Drillis & Contini).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from predyn.atomic import atomic_write_text
from predyn.skeleton.anthropometry import (
    DE_LEVA_MALE,
    MassPiece,
    check_subject,
    combine,
    distribute_inertia,
    linear_density_split,
)
from predyn.skeleton.urdf_writer import (
    Joint,
    Link,
    Visual,
    mirror_name,
    urdf_text,
)

DEFAULT_STATURE = 1.75  # m
DEFAULT_MASS = 75.0  # kg
TORQUE_REFERENCE_MASS = 75.0  # kg: body mass of the torque-limit table below

SOURCES: dict[str, str] = {
    "AAOS": "American Academy of Orthopaedic Surgeons (1965) Joint Motion: Method of Measuring "
            "and Recording, AAOS, Chicago (average ranges of motion)",
    "W&P": "White A.A., Panjabi M.M. (1990) Clinical Biomechanics of the Spine, 2nd ed., "
           "Lippincott, Table of representative segmental ranges of motion",
    "Soucie": "Soucie J.M. et al. (2011) Range of motion measurements: reference values and a "
              "database for comparison studies, Haemophilia 17:500-507",
    "Inman": "Inman V.T. (1976) The Joints of the Ankle, Williams & Wilkins",
    "Kapandji": "Kapandji I.A. (1982) The Physiology of the Joints, vol. 1, Upper Limb, 5th ed., "
                "Churchill Livingstone (sternoclavicular ranges)",
    "Anderson": "Anderson D.E., Madigan M.L., Nussbaum M.A. (2007) Maximum voluntary joint "
                "torque as a function of joint angle and angular velocity: model development "
                "and application to the lower limb, J. Biomech. 40:3105-3113",
    "Harbo": "Harbo T., Brincks J., Andersen H. (2012) Maximal isokinetic and isometric muscle "
             "strength of major muscle groups related to age, body mass, height, and sex in "
             "178 healthy subjects, Eur. J. Appl. Physiol. 112:267-275",
    "Kulig": "Kulig K., Andrews J.G., Hay J.G. (1984) Human strength curves, Exerc. Sport Sci. "
             "Rev. 12:417-466",
    "McNeill": "McNeill T., Warwick D., Andersson G., Schultz A. (1980) Trunk strengths in "
               "attempted flexion, extension, and lateral bending in healthy subjects and "
               "patients with low-back disorders, Spine 5:529-538",
    "Vasavada": "Vasavada A.N., Li S., Delp S.L. (2001) Three-dimensional isometric strength "
                "of neck muscles in humans, Spine 26:1904-1909",
    "bound": "no strength study: a generous bound of the order of the neighbouring joints",
    "speed": "stated bound: peak joint speeds of walking stay below ~10 rad/s (Winter 2009); "
             "20 rad/s for the limbs, 10 rad/s for spine, neck, head and clavicles",
}

# Torque limits are symmetric in a URDF (|tau| <= effort): each value is the stronger direction's
# peak isometric torque of young adult men, rounded up, for a 75 kg body, scaled in proportion
# to body mass (geometric similarity: torque ~ force x moment arm ~ L^3 ~ mass). They bound the
# NLP; they are not strength models. Ranges in degrees from the listed sources.


@dataclass(frozen=True)
class DofSpec:
    """One degree of freedom of a generated model.

    Attributes:
        name: joint name (snake_case, ``left_``/``right_`` for twins).
        kind: ``"revolute"`` or ``"prismatic"``.
        axis: unit axis in world coordinates of the standing pose (q = 0).
        lower, upper: position limits (rad, or m for prismatic).
        effort: torque (N m) or force (N) limit; 0 means *unactuated* (global DOF).
        velocity: speed limit (rad/s or m/s).
        positive: what a positive value means.
        source: keys of :data:`SOURCES` for the range, the effort and the speed.
    """

    name: str
    kind: str
    axis: tuple[float, float, float]
    lower: float
    upper: float
    effort: float
    velocity: float
    positive: str
    source: str

    def mirrored(self) -> DofSpec:
        """The twin on the other side: axis reflected as an axial vector (revolute)."""
        j = Joint(self.name, self.kind, "", "", (0.0, 0.0, 0.0), self.axis).mirrored()
        return replace(self, name=j.name, axis=j.axis)


def _subtalar_axis_left() -> tuple[float, float, float]:
    """Inman (1976): 42 deg above horizontal, 23 deg medial to the foot's long axis; pointing
    backward-down-lateral so that a positive angle is inversion (supination)."""
    e, m = math.radians(42.0), math.radians(23.0)
    forward_up_medial = (math.cos(e) * math.cos(m), -math.cos(e) * math.sin(m), math.sin(e))
    return tuple(-c for c in forward_up_medial)  # type: ignore[return-value]


# White & Panjabi (1990) representative segmental ranges (deg): flexion+extension combined,
# lateral bending to one side, axial rotation to one side, per intervertebral level.
_WP_LEVELS: dict[str, tuple[float, float, float]] = {
    "T1-T2": (4, 6, 9), "T2-T3": (4, 6, 8), "T3-T4": (4, 6, 8), "T4-T5": (4, 6, 8),
    "T5-T6": (4, 6, 8), "T6-T7": (5, 6, 8), "T7-T8": (6, 6, 8), "T8-T9": (6, 6, 7),
    "T9-T10": (6, 6, 4), "T10-T11": (9, 7, 2), "T11-T12": (12, 9, 2), "T12-L1": (12, 8, 2),
    "L1-L2": (12, 6, 2), "L2-L3": (14, 6, 2), "L3-L4": (15, 8, 2), "L4-L5": (16, 6, 2),
    "L5-S1": (17, 3, 1),
}
# Each model joint stands for the levels from it up to the next joint.
_SPINE_JOINTS: dict[str, tuple[str, ...]] = {
    "l5s1": ("L5-S1", "L4-L5"),
    "l3l4": ("L3-L4", "L2-L3", "L1-L2"),
    "t12l1": ("T12-L1", "T11-T12", "T10-T11", "T9-T10", "T8-T9", "T7-T8"),
    "t6t7": ("T6-T7", "T5-T6", "T4-T5", "T3-T4", "T2-T3", "T1-T2"),
}
# AAOS thoracolumbar totals (deg): flexion 80, extension 25, lateral bending 35, rotation 45.
_AAOS_TL = {"flexion": 80.0, "extension": 25.0, "bending": 35.0, "rotation": 45.0}


def _spine_ranges() -> dict[str, dict[str, float]]:
    """AAOS thoracolumbar totals shared among the four joints in proportion to the W&P
    segmental ranges of the levels each joint stands for."""
    tot = [sum(_WP_LEVELS[lv][k] for lvls in _SPINE_JOINTS.values() for lv in lvls)
           for k in range(3)]
    out = {}
    for joint, lvls in _SPINE_JOINTS.items():
        w = [sum(_WP_LEVELS[lv][k] for lv in lvls) / tot[k] for k in range(3)]
        out[joint] = {"flexion": _AAOS_TL["flexion"] * w[0],
                      "extension": _AAOS_TL["extension"] * w[0],
                      "bending": _AAOS_TL["bending"] * w[1],
                      "rotation": _AAOS_TL["rotation"] * w[2]}
    return out


def _dof(name: str, kind: str, axis: Sequence[float], lo: float, hi: float, effort: float,
         vel: float, positive: str, source: str, *, scale: float, degrees: bool = True) -> DofSpec:
    if kind == "revolute" and degrees:
        lo, hi = math.radians(lo), math.radians(hi)
    return DofSpec(name, kind, tuple(float(a) for a in axis), float(lo), float(hi),  # type: ignore[arg-type]
                   float(effort) * scale, float(vel), positive, source)


def _dof_table(mass: float) -> dict[str, DofSpec]:
    """All central and left-side DOF of human55, by name (right side: mirror of the left)."""
    s = mass / TORQUE_REFERENCE_MASS
    d: dict[str, DofSpec] = {}

    def add(*args, **kw) -> None:
        spec = _dof(*args, scale=s, **kw)
        d[spec.name] = spec

    # Global DOF: unactuated (effort 0), wide limits.
    add("pelvis_tx", "prismatic", (1, 0, 0), -10.0, 10.0, 0, 10.0,
        "forward translation of the mid-hip point (m)", "speed", degrees=False)
    add("pelvis_ty", "prismatic", (0, 1, 0), -1.0, 1.0, 0, 10.0,
        "leftward translation (m)", "speed", degrees=False)
    add("pelvis_tz", "prismatic", (0, 0, 1), -1.0, 1.0, 0, 10.0,
        "upward translation from the standing height (m)", "speed", degrees=False)
    add("pelvis_rotation", "revolute", (0, 0, 1), -90, 90, 0, 20.0, "yaw to the left", "speed")
    add("pelvis_list", "revolute", (1, 0, 0), -90, 90, 0, 20.0,
        "obliquity, left hip up", "speed")
    add("pelvis_tilt", "revolute", (0, 1, 0), -90, 90, 0, 20.0,
        "anterior tilt (pitch forward)", "speed")

    # Spine: 4 x 3 DOF. Ranges: AAOS totals shared by W&P weights. Effort: McNeill 1980
    # (trunk extension/flexion and lateral bending), rotation a bound.
    for lvl, r in _spine_ranges().items():
        add(f"{lvl}_flexion", "revolute", (0, 1, 0), -r["extension"], r["flexion"], 250, 10.0,
            "flexion (bending forward)", "AAOS,W&P; McNeill; speed")
        add(f"{lvl}_bending", "revolute", (1, 0, 0), -r["bending"], r["bending"], 200, 10.0,
            "lateral bending to the right", "AAOS,W&P; McNeill; speed")
        add(f"{lvl}_rotation", "revolute", (0, 0, 1), -r["rotation"], r["rotation"], 100, 10.0,
            "axial rotation to the left", "AAOS,W&P; bound; speed")

    # Neck (C7/T1, lumps C2-T1) and head (C0-C2): AAOS cervical totals (flexion 45, extension
    # 45, lateral bending 45, rotation 60), with C0-C2 taking its W&P share (sagittal ~35 deg,
    # rotation ~40 deg each side). Effort: Vasavada et al. 2001 (extension ~ 40-50 N m).
    add("neck_flexion", "revolute", (0, 1, 0), -25, 30, 50, 10.0,
        "flexion (bending forward)", "AAOS,W&P; Vasavada; speed")
    add("neck_bending", "revolute", (1, 0, 0), -45, 45, 40, 10.0,
        "lateral bending to the right", "AAOS; Vasavada; speed")
    add("neck_rotation", "revolute", (0, 0, 1), -20, 20, 20, 10.0,
        "axial rotation to the left", "AAOS,W&P; Vasavada; speed")
    add("head_flexion", "revolute", (0, 1, 0), -20, 15, 40, 10.0,
        "flexion (nodding forward)", "AAOS,W&P; Vasavada; speed")
    add("head_rotation", "revolute", (0, 0, 1), -40, 40, 20, 10.0,
        "axial rotation to the left", "AAOS,W&P; Vasavada; speed")

    # Left arm. Clavicle (sternoclavicular) ranges: Kapandji (elevation 45, depression 10,
    # protraction and retraction 30 deg); no strength study for the girdle: a bound.
    add("left_clavicle_elevation", "revolute", (1, 0, 0), -10, 45, 60, 10.0,
        "elevation of the lateral end", "Kapandji; bound; speed")
    add("left_clavicle_protraction", "revolute", (0, 0, -1), -30, 30, 60, 10.0,
        "protraction (lateral end forward)", "Kapandji; bound; speed")
    add("left_shoulder_flexion", "revolute", (0, -1, 0), -60, 180, 100, 20.0,
        "flexion (arm forward)", "AAOS; Harbo; speed")
    add("left_shoulder_abduction", "revolute", (1, 0, 0), -30, 180, 100, 20.0,
        "abduction (arm out sideways)", "AAOS; Harbo; speed")
    add("left_shoulder_rotation", "revolute", (0, 0, -1), -90, 70, 60, 20.0,
        "internal rotation", "AAOS; Kulig; speed")
    add("left_elbow_flexion", "revolute", (0, -1, 0), 0, 150, 90, 20.0,
        "flexion", "AAOS; Harbo; speed")
    add("left_elbow_pronation", "revolute", (0, 0, -1), -80, 80, 15, 20.0,
        "pronation (from thumb forward)", "AAOS; Kulig; speed")
    add("left_wrist_flexion", "revolute", (-1, 0, 0), -70, 80, 25, 20.0,
        "palmar flexion", "AAOS; Harbo; speed")
    add("left_wrist_deviation", "revolute", (0, -1, 0), -30, 20, 20, 20.0,
        "radial deviation", "AAOS; Kulig; speed")

    # Left leg. Knee lower limit: a few degrees of hyperextension are normal (Soucie 2011).
    # Effort: Anderson et al. 2007 (hip, knee, ankle flexion/extension), Harbo et al. 2012
    # (hip ab/adduction), Kulig et al. 1984 (hip rotation, inversion/eversion).
    add("left_hip_flexion", "revolute", (0, -1, 0), -30, 120, 300, 20.0,
        "flexion (thigh forward)", "AAOS; Anderson; speed")
    add("left_hip_adduction", "revolute", (-1, 0, 0), -45, 30, 200, 20.0,
        "adduction", "AAOS; Harbo; speed")
    add("left_hip_rotation", "revolute", (0, 0, -1), -45, 45, 100, 20.0,
        "internal rotation", "AAOS; Kulig; speed")
    add("left_knee_flexion", "revolute", (0, 1, 0), -5, 135, 300, 20.0,
        "flexion", "AAOS,Soucie; Anderson; speed")
    add("left_ankle_flexion", "revolute", (0, -1, 0), -50, 20, 250, 20.0,
        "dorsiflexion", "AAOS; Anderson; speed")
    add("left_subtalar", "revolute", _subtalar_axis_left(), -15, 35, 60, 20.0,
        "inversion (supination) about Inman's axis", "AAOS,Inman; Kulig; speed")
    add("left_toe_flexion", "revolute", (0, -1, 0), -45, 70, 50, 20.0,
        "MTP dorsiflexion (toes up)", "AAOS; bound; speed")
    return d


# Part of the body each DOF belongs to (the 55-DOF count of anthropometry-and-gait.md).
HUMAN55_DOF_GROUPS: dict[str, tuple[str, ...]] = {
    "global": ("pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_rotation", "pelvis_list",
               "pelvis_tilt"),
    "spine": tuple(f"{lvl}_{k}" for lvl in _SPINE_JOINTS
                   for k in ("flexion", "bending", "rotation")),
    "neck_head": ("neck_flexion", "neck_bending", "neck_rotation", "head_flexion",
                  "head_rotation"),
    **{f"{side}_{part}": tuple(f"{side}_{part}_{k}" for k in ks)
       for side in ("left", "right")
       for part, ks in (("clavicle", ("elevation", "protraction")),
                        ("shoulder", ("flexion", "abduction", "rotation")),
                        ("elbow", ("flexion", "pronation")),
                        ("wrist", ("flexion", "deviation")),
                        ("hip", ("flexion", "adduction", "rotation")),
                        ("knee", ("flexion",)))},
    **{f"{side}_ankle": (f"{side}_ankle_flexion", f"{side}_subtalar")
       for side in ("left", "right")},
    **{f"{side}_toe": (f"{side}_toe_flexion",) for side in ("left", "right")},
}
UNACTUATED_DOFS: tuple[str, ...] = HUMAN55_DOF_GROUPS["global"]

CONTACT_FRAMES: tuple[str, ...] = tuple(f"{side}_{p}" for side in ("left", "right")
                                        for p in ("heel", "met1", "met5", "toe"))


def arm_below_girdle(side: str = "left") -> tuple[str, ...]:
    """The DOF of one arm below the shoulder girdle (shoulder, elbow, wrist): the arm's
    torque actuators that the walks price (the clavicles are the girdle)."""
    return tuple(dof for part in ("shoulder", "elbow", "wrist")
                 for dof in HUMAN55_DOF_GROUPS[f"{side}_{part}"])


def human55_dofs(stature: float = DEFAULT_STATURE, mass: float = DEFAULT_MASS) -> list[DofSpec]:
    """The 55 DOF specs (central, left and right) in the order of the URDF file (global,
    spine, neck/head, arms, legs); Pinocchio's velocity order differs (module docstring)."""
    check_subject(stature, mass)
    table = _dof_table(mass)
    return [table[n] if n in table else table[_other(n)].mirrored()
            for n in _human55_order()]


def _other(name: str) -> str:
    return "left_" + name[len("right_"):] if name.startswith("right_") else name


def _human55_order() -> list[str]:
    g = HUMAN55_DOF_GROUPS
    order = [*g["global"], *g["spine"], *g["neck_head"]]
    for side in ("left", "right"):
        for part in ("clavicle", "shoulder", "elbow", "wrist"):
            order += g[f"{side}_{part}"]
    for side in ("left", "right"):
        for part in ("hip", "knee", "ankle", "toe"):
            order += g[f"{side}_{part}"]
    return order


# ---------------------------------------------------------------------------------------------
# The standing body: landmarks, segments (mass pieces in world coordinates), visuals, frames

# Breadths, heights and split choices (see the module docstring for their sources).
HIP_HALF_WIDTH = 0.051  # x stature
SHOULDER_HEIGHT = 0.800  # glenohumeral centre, x stature
SHOULDER_HALF_WIDTH = 0.110
STERNOCLAVICULAR_HALF_WIDTH = 0.015
FOOT_BREADTH = 0.055
HEEL_BEHIND_ANKLE = 0.20  # x foot length
MTP_FROM_HEEL = 0.73  # x foot length
MTP_HEIGHT = 0.5  # x ankle height
FOREFOOT_MASS_SHARE = 0.15
HEAD_JOINT_FROM_VERTEX = 0.55  # x head+neck length
NECK_MASS_SHARE = 0.20
CLAVICLE_SHARE = 0.04  # of the upper trunk, each
#: Trunk segments as drawn: (depth along x, width along y) of each box, x stature. Centred
#: on the segment's frame in x and y; the arms' clearance from the trunk uses the same boxes.
TRUNK_BOXES = {"pelvis": (0.115, 2 * HIP_HALF_WIDTH + 0.07), "lumbar1": (0.105, 0.150),
               "lumbar2": (0.105, 0.150), "lower_thorax": (0.115, 0.160),
               "thorax": (0.120, 0.170)}
ELBOW_RADIUS = 0.021  # x stature (the drawn elbow)
FOREARM_RADIUS = 0.019  # x stature (the drawn forearm, at the wrist)
#: Limb points kept outside trunk segments (``arm_trunk_clearances``): the elbow and the
#: wrist outside each segment from the pelvis to the lower thorax, the heights a walking arm's
#: elbow and wrist pass (each segment taken as a vertical column: the trunk's segments are
#: stacked, so outside all of them is outside the trunk).
ARM_TRUNK_SEGMENTS = ("pelvis", "lumbar1", "lumbar2", "lower_thorax")
ARM_TRUNK_PAIRS = tuple((limb, segment, radius)
                        for limb, radius in (("forearm", ELBOW_RADIUS), ("hand", FOREARM_RADIUS))
                        for segment in ARM_TRUNK_SEGMENTS)
L5S1_ABOVE_HIP = 0.5  # x lower trunk length
T12L1_ABOVE_OMPHALION = 0.55  # x mid trunk length
T6T7_ABOVE_XIPHOID = 0.33  # x upper trunk length

MATERIALS: dict[str, tuple[float, float, float, float]] = {
    "skin": (0.91, 0.75, 0.62, 1.0),
    "shirt": (0.22, 0.42, 0.72, 1.0),
    "trousers": (0.22, 0.24, 0.30, 1.0),
    "shoe": (0.12, 0.10, 0.09, 1.0),
}


@dataclass
class _Segment:
    """A rigid segment in the standing pose: frame origin (its proximal joint) and mass pieces
    in world coordinates, visuals in its own frame, named points (world)."""

    name: str
    origin: np.ndarray
    pieces: list[MassPiece]
    visuals: list[Visual] = field(default_factory=list)
    points: dict[str, np.ndarray] = field(default_factory=dict)


def arm_trunk_clearances(stature: float = DEFAULT_STATURE) -> list[tuple[str, str, float, float]]:
    """Where human55's arms meet its trunk: (limb frame, trunk segment frame, half depth m,
    half width m) for both sides, from the drawn geometry (``TRUNK_BOXES``, the limb radii),
    each box half size grown by the limb's radius at the point.

    The limb frame's origin is the joint: ``*_forearm`` the elbow, ``*_hand`` the wrist. At
    rest the wrist hangs 0.110 H from the midline, 0.005 H outside the pelvis box grown by
    the forearm (0.105 H): a hanging arm is clear, an arm swung across the body is not.
    """
    out = []
    for side in ("left", "right"):
        for limb, segment, radius in ARM_TRUNK_PAIRS:
            depth, width = TRUNK_BOXES[segment]
            out.append((f"{side}_{limb}", segment, (depth / 2 + radius) * stature,
                        (width / 2 + radius) * stature))
    return out


def _p(*xyz: float) -> np.ndarray:
    return np.array(xyz, dtype=float)


def _vertical_piece(key: str, mass: float, top: np.ndarray, length: float,
                    downward: bool = True) -> MassPiece:
    """A whole de Leva limb segment hanging from ``top`` (proximal end) along -z."""
    seg = DE_LEVA_MALE[key]
    m = seg.mass(mass)
    com = top + _p(0, 0, -seg.com_fraction * length if downward else seg.com_fraction * length)
    return MassPiece.make(m, com, [m * (seg.r_sag * length) ** 2, m * (seg.r_trans * length) ** 2,
                                   m * (seg.r_long * length) ** 2])


def _trunk_pieces(key: str, stature: float, mass: float, z_top: float,
                  cuts_from_top: Sequence[float], keep: float = 1.0) -> list[MassPiece]:
    """De Leva trunk segment from z_top downward, cut at fractions from the top (linear density);
    ``keep`` < 1 removes a share of the mass uniformly (clavicles)."""
    seg = DE_LEVA_MALE[key]
    length = seg.scaled_length(stature)
    m = seg.mass(mass)
    parts = [(m * f, (0.0, 0.0, z_top - c * length))
             for f, c in linear_density_split(seg.com_fraction, cuts_from_top)]
    target = [m * (seg.r_sag * length) ** 2, m * (seg.r_trans * length) ** 2,
              m * (seg.r_long * length) ** 2]
    return [p.scaled(keep) for p in distribute_inertia(m, target, parts)]


def _body(stature: float, mass: float) -> dict[str, _Segment]:
    """Central and left-side segments of the standing human55, by name."""
    H, M = stature, mass
    L = {k: p.scaled_length(H) for k, p in DE_LEVA_MALE.items()}
    z_vertex = H
    z_c7 = z_vertex - L["head_neck"]
    z_xiph = z_c7 - L["upper_trunk"]
    z_omph = z_xiph - L["mid_trunk"]
    z_hip = z_omph - L["lower_trunk"]
    z_knee = z_hip - L["thigh"]
    z_ankle = z_knee - L["shank"]
    assert z_ankle > 0.0
    z_l5s1 = z_hip + L5S1_ABOVE_HIP * L["lower_trunk"]
    z_l3l4 = z_omph
    z_t12l1 = z_omph + T12L1_ABOVE_OMPHALION * L["mid_trunk"]
    z_t6t7 = z_xiph + T6T7_ABOVE_XIPHOID * L["upper_trunk"]
    z_headj = z_vertex - HEAD_JOINT_FROM_VERTEX * L["head_neck"]
    y_hip = HIP_HALF_WIDTH * H
    z_gh, y_gh, y_sc = SHOULDER_HEIGHT * H, SHOULDER_HALF_WIDTH * H, STERNOCLAVICULAR_HALF_WIDTH * H
    z_elbow = z_gh - L["upper_arm"]
    z_wrist = z_elbow - L["forearm"]
    Lf = L["foot"]
    x_heel = -HEEL_BEHIND_ANKLE * Lf
    x_mtp = x_heel + MTP_FROM_HEEL * Lf
    x_toe = x_heel + Lf
    z_mtp = MTP_HEIGHT * z_ankle
    wf = FOOT_BREADTH * H

    seg: dict[str, _Segment] = {}

    # Trunk: de Leva lower (omphalion -> mid-hip), mid (xiphoid -> omphalion), upper
    # (C7 -> xiphoid) trunk, proximal end at the top.
    lower = _trunk_pieces("lower_trunk", H, M, z_omph, [1.0 - L5S1_ABOVE_HIP])
    mid = _trunk_pieces("mid_trunk", H, M, z_xiph, [1.0 - T12L1_ABOVE_OMPHALION])
    upper = _trunk_pieces("upper_trunk", H, M, z_c7, [1.0 - T6T7_ABOVE_XIPHOID],
                          keep=1.0 - 2.0 * CLAVICLE_SHARE)

    def box(sx: float, sy: float, z0: float, z1: float, origin_z: float, material: str,
            x: float = 0.0) -> Visual:
        return Visual("box", (sx * H, sy * H, z1 - z0), (x, 0.0, (z0 + z1) / 2 - origin_z),
                      material)

    tb = TRUNK_BOXES
    seg["pelvis"] = _Segment("pelvis", _p(0, 0, z_hip), [lower[1]], [
        box(*tb["pelvis"], z_hip - 0.03 * H, z_l5s1, z_hip, "trousers")])
    seg["lumbar1"] = _Segment("lumbar1", _p(0, 0, z_l5s1), [lower[0]], [
        box(*tb["lumbar1"], z_l5s1, z_l3l4, z_l5s1, "shirt")])
    seg["lumbar2"] = _Segment("lumbar2", _p(0, 0, z_l3l4), [mid[1]], [
        box(*tb["lumbar2"], z_l3l4, z_t12l1, z_l3l4, "shirt")])
    seg["lower_thorax"] = _Segment("lower_thorax", _p(0, 0, z_t12l1), [mid[0], upper[1]], [
        box(*tb["lower_thorax"], z_t12l1, z_t6t7, z_t12l1, "shirt")])
    seg["thorax"] = _Segment("thorax", _p(0, 0, z_t6t7), [upper[0]], [
        box(*tb["thorax"], z_t6t7, z_c7 - 0.01 * H, z_t6t7, "shirt")])

    # Head and neck: de Leva head+neck (vertex -> C7) split at the head joint.
    hn = DE_LEVA_MALE["head_neck"]
    m_hn, L_hn = hn.mass(M), L["head_neck"]
    s_j = HEAD_JOINT_FROM_VERTEX
    c_neck = (s_j + 1.0) / 2.0
    c_head = (hn.com_fraction - NECK_MASS_SHARE * c_neck) / (1.0 - NECK_MASS_SHARE)
    head_piece, neck_piece = distribute_inertia(
        m_hn, [m_hn * (hn.r_sag * L_hn) ** 2, m_hn * (hn.r_trans * L_hn) ** 2,
               m_hn * (hn.r_long * L_hn) ** 2],
        [((1.0 - NECK_MASS_SHARE) * m_hn, (0.0, 0.0, z_vertex - c_head * L_hn)),
         (NECK_MASS_SHARE * m_hn, (0.0, 0.0, z_vertex - c_neck * L_hn))])
    seg["neck"] = _Segment("neck", _p(0, 0, z_c7), [neck_piece], [
        Visual("cylinder", (0.028 * H, z_headj - z_c7), (0.0, 0.0, (z_headj - z_c7) / 2), "skin")])
    r_head = 0.056 * H
    z_head_c = z_vertex - r_head
    seg["head"] = _Segment("head", _p(0, 0, z_headj), [head_piece], [
        Visual("sphere", (r_head,), (0.0, 0.0, z_head_c - z_headj), "skin"),
        Visual("box", (0.02 * H, 0.012 * H, 0.025 * H),
               (0.95 * r_head, 0.0, z_head_c - 0.15 * r_head - z_headj), "skin")],
        points={"head_vertex": _p(0, 0, z_vertex)})

    # Left arm.
    ut = DE_LEVA_MALE["upper_trunk"]
    m_cl = CLAVICLE_SHARE * ut.mass(M)
    L_cl = y_gh - y_sc
    seg["left_clavicle"] = _Segment(
        "left_clavicle", _p(0, y_sc, z_gh),
        [MassPiece.make(m_cl, (0.0, (y_sc + y_gh) / 2, z_gh),
                        [m_cl * (0.30 * L_cl) ** 2, m_cl * (0.10 * L_cl) ** 2,
                         m_cl * (0.30 * L_cl) ** 2])],
        [Visual("cylinder", (0.012 * H, L_cl), (0.0, L_cl / 2, 0.0), "shirt",
                rpy=(math.pi / 2, 0.0, 0.0))])
    seg["left_upper_arm"] = _Segment(
        "left_upper_arm", _p(0, y_gh, z_gh),
        [_vertical_piece("upper_arm", M, _p(0, y_gh, z_gh), L["upper_arm"])],
        [Visual("sphere", (0.030 * H,), (0.0, 0.0, 0.0), "shirt"),
         Visual("cylinder", (0.024 * H, L["upper_arm"]), (0.0, 0.0, -L["upper_arm"] / 2),
                "shirt")])
    seg["left_forearm"] = _Segment(
        "left_forearm", _p(0, y_gh, z_elbow),
        [_vertical_piece("forearm", M, _p(0, y_gh, z_elbow), L["forearm"])],
        [Visual("sphere", (ELBOW_RADIUS * H,), (0.0, 0.0, 0.0), "skin"),
         Visual("cylinder", (FOREARM_RADIUS * H, L["forearm"]), (0.0, 0.0, -L["forearm"] / 2),
                "skin")])
    hand_len = 0.108 * H  # wrist -> fingertip (Drillis & Contini)
    seg["left_hand"] = _Segment(
        "left_hand", _p(0, y_gh, z_wrist),
        [_vertical_piece("hand", M, _p(0, y_gh, z_wrist), L["hand"])],
        [Visual("box", (0.050 * H, 0.018 * H, hand_len), (0.0, 0.0, -hand_len / 2), "skin")])

    # Left leg.
    seg["left_thigh"] = _Segment(
        "left_thigh", _p(0, y_hip, z_hip),
        [_vertical_piece("thigh", M, _p(0, y_hip, z_hip), L["thigh"])],
        [Visual("cylinder", (0.036 * H, L["thigh"]), (0.0, 0.0, -L["thigh"] / 2), "trousers")])
    seg["left_shank"] = _Segment(
        "left_shank", _p(0, y_hip, z_knee),
        [_vertical_piece("shank", M, _p(0, y_hip, z_knee), L["shank"])],
        [Visual("sphere", (0.031 * H,), (0.0, 0.0, 0.0), "trousers"),
         Visual("cylinder", (0.028 * H, L["shank"]), (0.0, 0.0, -L["shank"] / 2), "trousers")])
    foot = DE_LEVA_MALE["foot"]
    m_f = foot.mass(M)
    c_fore = MTP_FROM_HEEL + (1.0 - MTP_FROM_HEEL) / 2.0  # from the heel, x foot length
    c_rear = (foot.com_fraction - FOREFOOT_MASS_SHARE * c_fore) / (1.0 - FOREFOOT_MASS_SHARE)
    rear_piece, fore_piece = distribute_inertia(
        m_f, [m_f * (foot.r_long * Lf) ** 2, m_f * (foot.r_trans * Lf) ** 2,
              m_f * (foot.r_sag * Lf) ** 2],
        [((1.0 - FOREFOOT_MASS_SHARE) * m_f, (x_heel + c_rear * Lf, y_hip, z_ankle / 2)),
         (FOREFOOT_MASS_SHARE * m_f, (x_heel + c_fore * Lf, y_hip, z_mtp / 2))])
    rear_h = 1.25 * z_ankle
    seg["left_rearfoot"] = _Segment(
        "left_rearfoot", _p(0, y_hip, z_ankle), [rear_piece],
        [Visual("box", (x_mtp - x_heel, wf, rear_h), ((x_heel + x_mtp) / 2, 0.0,
                                                      rear_h / 2 - z_ankle), "shoe"),
         Visual("sphere", (0.024 * H,), (0.0, 0.0, 0.0), "trousers")],
        points={"left_heel": _p(x_heel, y_hip, 0.0)})
    seg["left_forefoot"] = _Segment(
        "left_forefoot", _p(x_mtp, y_hip, z_mtp), [fore_piece],
        [Visual("box", (x_toe - x_mtp, 0.9 * wf, 2 * z_mtp),
                ((x_toe - x_mtp) / 2, 0.0, 0.0), "shoe")],
        points={"left_met1": _p(x_mtp, y_hip - 0.4 * wf, 0.0),
                "left_met5": _p(x_mtp, y_hip + 0.4 * wf, 0.0),
                "left_toe": _p(x_toe, y_hip, 0.0)})
    return seg


# ---------------------------------------------------------------------------------------------
# URDF assembly


def _link(segment: _Segment, name: str | None = None) -> Link:
    body = combine(segment.pieces)
    inertial = MassPiece(body.mass, body.com - segment.origin, body.inertia)
    return Link(name or segment.name, inertial, list(segment.visuals))


def _frames(segment: _Segment, link: str, com: bool = True) -> list[Link | Joint]:
    """Fixed joints + massless links: named points and the CoM of the segment."""
    out: list[Link | Joint] = []
    points = dict(segment.points)
    if com:
        points[f"{link}_com"] = combine(segment.pieces).com
    for name, p in points.items():
        out.append(Joint(f"{name}_joint", "fixed", link, name,
                         tuple(float(v) for v in p - segment.origin)))  # type: ignore[arg-type]
        out.append(Link(name))
    return out


def _chain(parent: str, parent_origin: np.ndarray, child: str, child_origin: np.ndarray,
           dofs: Sequence[DofSpec]) -> list[Link | Joint]:
    """Revolute/prismatic joints at the child's origin, massless ``<dof>_link`` in between.
    The child link itself is added by the caller."""
    out: list[Link | Joint] = []
    prev = parent
    xyz = tuple(float(v) for v in child_origin - parent_origin)
    for i, d in enumerate(dofs):
        last = i == len(dofs) - 1
        link = child if last else f"{d.name}_link"
        out.append(Joint(d.name, d.kind, prev, link, xyz if i == 0 else (0.0, 0.0, 0.0),  # type: ignore[arg-type]
                         d.axis, d.lower, d.upper, d.effort, d.velocity,
                         comment=f"{d.name}: positive = {d.positive}; sources: {d.source}"))
        if not last:
            out.append(Link(link))
        prev = link
    return out


def _header(kind: str, stature: float, mass: float, ndof: int, extra: str = "") -> str:
    fn = "build_human55" if kind == "human55" else "build_sagittal"
    lines = [
        f"{kind}: {ndof}-DOF human model generated by predyn.skeleton.human55.{fn}"
        f"(stature={stature:g}, mass={mass:g}).",
        "Do not edit by hand: regenerate with `predyn model build` (or scripts/build_human55.py).",
        "World x forward, y left, z up. q = 0: upright standing, lowest foot points on z = 0,",
        "vertex at z = stature. Global (pelvis) DOF have effort 0 = unactuated. SI units, rad.",
        "Segment parameters: de Leva (1996) J. Biomech. 29:1223-1230, scaled from 1.741 m, 73 kg.",
    ]
    if extra:
        lines.append(extra)
    lines.append("Sources of ranges, torque and speed limits:")
    lines += [f"  {k}: {v}" for k, v in SOURCES.items()]
    return "\n".join(lines)


def build_human55(stature: float = DEFAULT_STATURE, mass: float = DEFAULT_MASS) -> str:
    """URDF text of the 55-DOF human for a subject of ``stature`` (m) and ``mass`` (kg).

    Raises :class:`~predyn.errors.InputError` (key ``stature`` or ``mass``) for non-positive or
    implausible values. Deterministic: the same inputs give the same text.
    """
    stature, mass = check_subject(stature, mass)
    table = _dof_table(mass)
    seg = _body(stature, mass)
    g = HUMAN55_DOF_GROUPS
    dofs = {n: table[n] for n in table}
    base_origin = _p(0, 0, 0)

    el: list[Link | Joint] = [Link("base", comment="massless root, fixed to the world")]
    # Global DOF: the first joint sits at the standing height of the mid-hip point.
    el += _chain("base", base_origin, "pelvis", seg["pelvis"].origin,
                 [dofs[n] for n in g["global"]])
    el += [_link(seg["pelvis"]), *_frames(seg["pelvis"], "pelvis")]
    spine = [("pelvis", "lumbar1", "l5s1"), ("lumbar1", "lumbar2", "l3l4"),
             ("lumbar2", "lower_thorax", "t12l1"), ("lower_thorax", "thorax", "t6t7")]
    for parent, child, lvl in spine:
        el += _chain(parent, seg[parent].origin, child, seg[child].origin,
                     [dofs[f"{lvl}_{k}"] for k in ("flexion", "bending", "rotation")])
        el += [_link(seg[child]), *_frames(seg[child], child)]
    el += _chain("thorax", seg["thorax"].origin, "neck", seg["neck"].origin,
                 [dofs[n] for n in g["neck_head"][:3]])
    el += [_link(seg["neck"]), *_frames(seg["neck"], "neck")]
    el += _chain("neck", seg["neck"].origin, "head", seg["head"].origin,
                 [dofs[n] for n in g["neck_head"][3:]])
    el += [_link(seg["head"]), *_frames(seg["head"], "head")]

    def limb(chain: Sequence[tuple[str, str, str]]) -> list[Link | Joint]:
        out: list[Link | Joint] = []
        for parent, child, group in chain:
            out += _chain(parent, seg[parent].origin, child, seg[child].origin,
                          [dofs[n] for n in g[group]])
            out += [_link(seg[child]), *_frames(seg[child], child)]
        return out

    arm = limb([("thorax", "left_clavicle", "left_clavicle"),
                ("left_clavicle", "left_upper_arm", "left_shoulder"),
                ("left_upper_arm", "left_forearm", "left_elbow"),
                ("left_forearm", "left_hand", "left_wrist")])
    leg = limb([("pelvis", "left_thigh", "left_hip"),
                ("left_thigh", "left_shank", "left_knee"),
                ("left_shank", "left_rearfoot", "left_ankle"),
                ("left_rearfoot", "left_forefoot", "left_toe")])
    el += arm + [e.mirrored() for e in arm] + leg + [e.mirrored() for e in leg]
    return urdf_text("human55", MATERIALS, el, _header("human55", stature, mass, 55))


def build_sagittal(stature: float = DEFAULT_STATURE, mass: float = DEFAULT_MASS,
                   arms: bool = False, toes: bool = False) -> str:
    """URDF text of the planar (sagittal) reduction of human55: 10 DOF, + 2 with ``arms``,
    + 2 with ``toes``.

    DOF: ``pelvis_tx``, ``pelvis_tz``, ``pelvis_tilt`` (unactuated), ``l5s1_flexion``, and per
    side ``hip_flexion``, ``knee_flexion``, ``ankle_flexion`` (+ ``shoulder_flexion``), with
    human55's names, axes and limits, except ``l5s1_flexion``, which stands for the whole
    spine and takes the AAOS thoracolumbar range (extension 25, flexion 80 deg). Segments are
    human55's, lumped rigidly in the standing pose (mass, CoM and full inertia combined
    exactly): ``pelvis``; ``torso`` = lumbar1..thorax, clavicles, neck, head (and the arms when
    ``arms`` is False); ``left_arm`` = upper arm + forearm + hand (elbow straight); ``left_thigh``,
    ``left_shank``; ``left_foot`` = rear foot + forefoot (toe joint locked), or with ``toes``
    human55's ``left_rearfoot`` and ``left_forefoot`` joined by its ``left_toe_flexion`` (a
    planar model whose feet roll over the toes as the 55-DOF feet do). The legs keep their
    3-D hip width, so left and right are distinct bodies, but every axis is +-y and the motion is
    planar. Contact frames as in human55 (same names and positions at q = 0).
    """
    stature, mass = check_subject(stature, mass)
    table = _dof_table(mass)
    seg = _body(stature, mass)

    def lump(name: str, parts: Sequence[str], origin: np.ndarray,
             com: bool = True) -> tuple[_Segment, list[Link | Joint]]:
        pieces = [p for n in parts for p in seg[n].pieces]
        visuals = [v.shifted(seg[n].origin - origin) for n in parts for v in seg[n].visuals]
        points = {k: p for n in parts for k, p in seg[n].points.items()}
        s = _Segment(name, origin, pieces, visuals, points)
        return s, [_link(s), *_frames(s, name, com)]

    arm_parts = ["left_upper_arm", "left_forearm", "left_hand"]
    # The right-side segments lumped into the torso are reflections of the left ones.
    for n in ["left_clavicle", *arm_parts]:
        left = seg[n]
        right = mirror_name(n)
        seg[right] = _Segment(right, left.origin * _p(1, -1, 1),
                              [p.mirrored() for p in left.pieces],
                              [v.mirrored() for v in left.visuals], {})
    torso_parts = ["lumbar1", "lumbar2", "lower_thorax", "thorax", "neck", "head",
                   "left_clavicle", "right_clavicle"]
    if not arms:
        torso_parts += arm_parts + [mirror_name(n) for n in arm_parts]

    lumbar = replace(table["l5s1_flexion"], lower=-math.radians(_AAOS_TL["extension"]),
                     upper=math.radians(_AAOS_TL["flexion"]),
                     positive="flexion of the whole spine (bending forward)", source="AAOS; "
                     "McNeill; speed")
    pelvis, el_pelvis = lump("pelvis", ["pelvis"], seg["pelvis"].origin)
    torso, el_torso = lump("torso", torso_parts, seg["lumbar1"].origin)
    el: list[Link | Joint] = [Link("base", comment="massless root, fixed to the world")]
    el += _chain("base", _p(0, 0, 0), "pelvis", pelvis.origin,
                 [table[n] for n in ("pelvis_tx", "pelvis_tz", "pelvis_tilt")])
    el += el_pelvis
    el += _chain("pelvis", pelvis.origin, "torso", torso.origin, [lumbar]) + el_torso
    if arms:
        arm, el_arm = lump("left_arm", arm_parts, seg["left_upper_arm"].origin)
        left = _chain("torso", torso.origin, "left_arm", arm.origin,
                      [table["left_shoulder_flexion"]]) + el_arm
        el += left + [e.mirrored() for e in left]
    thigh, el_thigh = lump("left_thigh", ["left_thigh"], seg["left_thigh"].origin)
    shank, el_shank = lump("left_shank", ["left_shank"], seg["left_shank"].origin)
    leg = (_chain("pelvis", pelvis.origin, "left_thigh", thigh.origin,
                  [table["left_hip_flexion"]]) + el_thigh
           + _chain("left_thigh", thigh.origin, "left_shank", shank.origin,
                    [table["left_knee_flexion"]]) + el_shank)
    if toes:
        rear, el_rear = lump("left_rearfoot", ["left_rearfoot"], seg["left_rearfoot"].origin)
        fore, el_fore = lump("left_forefoot", ["left_forefoot"], seg["left_forefoot"].origin)
        leg += (_chain("left_shank", shank.origin, "left_rearfoot", rear.origin,
                       [table["left_ankle_flexion"]]) + el_rear
                + _chain("left_rearfoot", rear.origin, "left_forefoot", fore.origin,
                         [table["left_toe_flexion"]]) + el_fore)
    else:
        foot, el_foot = lump("left_foot", ["left_rearfoot", "left_forefoot"],
                             seg["left_rearfoot"].origin)
        leg += _chain("left_shank", shank.origin, "left_foot", foot.origin,
                      [table["left_ankle_flexion"]]) + el_foot
    el += leg + [e.mirrored() for e in leg]
    ndof = 10 + 2 * arms + 2 * toes
    extra = ("Sagittal reduction of human55: segments lumped rigidly in the standing pose; "
             "legs keep the hip width.")
    return urdf_text("sagittal_arms" if arms else "sagittal", MATERIALS, el,
                     _header("sagittal", stature, mass, ndof, extra))


def write_human55(path: str | Path, stature: float = DEFAULT_STATURE,
                  mass: float = DEFAULT_MASS) -> Path:
    """Write :func:`build_human55` to ``path`` atomically (temporary file, then rename)."""
    return atomic_write_text(path, build_human55(stature, mass))


def write_sagittal(path: str | Path, stature: float = DEFAULT_STATURE,
                   mass: float = DEFAULT_MASS, arms: bool = False) -> Path:
    """Write :func:`build_sagittal` to ``path`` atomically (temporary file, then rename)."""
    return atomic_write_text(path, build_sagittal(stature, mass, arms))
