r"""Passive joint moments: what ligaments, capsules and passive muscle tissue add to a joint.

Per DOF i (q_i in rad, qdot_i in rad/s, moment in N m, positive in the sense of q_i):

    tau_pass,i = K1 exp(K2 (q_i - theta2)) + K3 exp(K4 (q_i - theta1))     (limit torque)
                 - k (q_i - q_offset)                                       (linear spring)
                 - d qdot_i                                                 (damping)

with K1 < 0 < K2 (a restoring moment once q passes theta2) and K3 > 0 > K4 (once it falls
below theta1). This is the form and these are the coefficients of PredSim / 3dpredictsim /
OpenCap (Falisse et al. 2019, J R Soc Interface 16:20190402), which cite Anderson & Pandy
(1999, CMBBE 2:201-231) for the exponentials; damping 0.1 N m s/rad on every non-floating DOF
and an MTP spring and damper (``MTP_JOINTS``: D'Hondt et al. 2024 by default, or Falisse et al.
2022).
The coefficients are re-signed for predyn's conventions (hip flexion +, knee flexion +, ankle
dorsiflexion +, toe dorsiflexion +, trunk flexion +) with the mirror rule q' = -q, M' = -M:
K' = (-K3, -K4, -K1, -K2), theta' = (-theta2, -theta1). The human55 spine has four levels where
the sources have one lumbar joint; each level gets the lumbar curve of an equal split
(q_level = q / 4: K2, K4 x 4, theta / 4, K1, K3 unchanged), a derived choice.

For DOF without published data (neck, head, clavicles, shoulders, elbows, forearm, wrists) the
element is the PredSim default damping alone (arms: stiffness 0, damping 0.1, as PredSim).
The 6 pelvis DOF (floating base) get nothing.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace
from typing import Literal

import casadi as ca
import numpy as np

#: PredSim's default damping of every non-floating DOF (N m s / rad).
DEFAULT_DAMPING = 0.1
#: Spine levels of human55 sharing the one lumbar joint of the sources.
SPINE_LEVELS = ("l5s1", "l3l4", "t12l1", "t6t7")


@dataclass(frozen=True)
class PassiveJoint:
    """The passive moment of one DOF (see the module docstring for the formula and units)."""

    dof: str
    k1: float = 0.0      # N m
    k2: float = 0.0      # 1/rad
    k3: float = 0.0      # N m
    k4: float = 0.0      # 1/rad
    theta1: float = 0.0  # rad, lower threshold
    theta2: float = 0.0  # rad, upper threshold
    stiffness: float = 0.0  # N m / rad
    offset: float = 0.0     # rad
    damping: float = 0.0    # N m s / rad
    source: str = ""

    def __post_init__(self) -> None:
        if self.k1 > 0 or self.k2 < 0 or self.k3 < 0 or self.k4 > 0:
            raise ValueError(f"passive moment of {self.dof}: expected K1 <= 0 <= K2 and "
                             f"K3 >= 0 >= K4 (restoring), got K = ({self.k1}, {self.k2}, "
                             f"{self.k3}, {self.k4})")
        if self.stiffness < 0 or self.damping < 0:
            raise ValueError(f"passive moment of {self.dof}: stiffness and damping must be "
                             f">= 0, got {self.stiffness}, {self.damping}")

    def moment(self, q, v):  # noqa: ANN001, ANN201  (numpy arrays or CasADi expressions)
        """tau_pass (N m) at angle q (rad) and speed v (rad/s); numpy or CasADi."""
        exp = np.exp if isinstance(q, (float, int, np.ndarray)) else ca.exp
        m = -self.stiffness * (q - self.offset) - self.damping * v
        if self.k1:
            m = m + self.k1 * exp(self.k2 * (q - self.theta2))
        if self.k3:
            m = m + self.k3 * exp(self.k4 * (q - self.theta1))
        return m

    def mirrored(self) -> PassiveJoint:
        """The same element for a DOF whose positive sense is the opposite (q' = -q)."""
        return PassiveJoint(self.dof, -self.k3, -self.k4, -self.k1, -self.k2, -self.theta2,
                            -self.theta1, self.stiffness, -self.offset, self.damping,
                            self.source)

    def split(self, levels: int) -> PassiveJoint:
        """One of ``levels`` joints in series sharing this joint's angle equally (q_i = q/n)."""
        n = float(levels)
        return PassiveJoint(self.dof, self.k1, self.k2 * n, self.k3, self.k4 * n,
                            self.theta1 / n, self.theta2 / n, self.stiffness * n,
                            self.offset / n, self.damping * n, self.source + f", split /{levels}")


_AP = "Anderson & Pandy 1999 via PredSim (Falisse et al. 2019)"
# Coefficients as published, in the sources' (gait2392) sign convention; re-signed for
# predyn's axes in human55_passive_joints. Hip flexion theta1: PredSim's -0.6981 (another
# transcription of Anderson's thesis reads -0.47; unverified).
_HIP_FLEXION = PassiveJoint("hip_flexion", -2.44, 5.05, 1.51, -21.88, -0.6981, 1.81,
                            damping=DEFAULT_DAMPING, source=_AP)
_HIP_ADDUCTION = PassiveJoint("hip_adduction", -0.03, 14.94, 0.03, -14.94, -0.5, 0.5,
                              damping=DEFAULT_DAMPING, source=_AP)
_HIP_ROTATION = PassiveJoint("hip_rotation", -0.03, 14.94, 0.03, -14.94, -0.92, 0.92,
                             damping=DEFAULT_DAMPING, source=_AP)
# gait2392 knee_angle is extension-positive: mirrored to flexion-positive below.
_KNEE_EXTENSION = PassiveJoint("knee_flexion", -6.09, 33.94, 11.03, -11.33, -2.4, 0.13,
                               damping=DEFAULT_DAMPING, source=_AP)
_ANKLE = PassiveJoint("ankle_flexion", -2.03, 38.11, 0.18, -12.12, -0.74, 0.52,
                      damping=DEFAULT_DAMPING, source=_AP)
_SUBTALAR = PassiveJoint("subtalar", -60.21, 16.32, 60.21, -16.32, -0.65, 0.65,
                         damping=DEFAULT_DAMPING, source=_AP)
_MTP = PassiveJoint("toe_flexion", -0.9, 14.87, 0.18, -70.08, 0.0, 1.13446, source=_AP)
#: The sources of the MTP's linear spring and damper (keys of :data:`MTP_JOINTS`).
MtpSpring = Literal["dhondt2024", "falisse2022"]
#: The MTP's element by the source of its linear spring k (N m/rad) and damper d (N m s/rad),
#: on top of its limit torque. ``falisse2022``: the two-segment foot of Falisse et al. (2022,
#: PLoS ONE 17:e0256311; PredSim's ``mtp_type = '2022paper'``), whose joint is passive and
#: whose 25 N m/rad stands for everything that resists toe dorsiflexion, the plantar fascia's
#: windlass included. ``dhondt2024``: the joint's own spring in the four-segment foot of
#: D'Hondt et al. (2024, PLoS Comput Biol 20:e1012219; PredSim's ``DHondt_et_al_2024_4seg``),
#: where the plantar fascia is a ligament of its own, with PredSim's default damping. A
#: windlass pulls only while the arch is loaded; a constant 25 N m/rad also holds down the
#: toes of a foot that is lifting off, where the loaded fascia has let go, and on predyn's
#: torque-driven walk it removes the ankle's push-off (docs/walking.md, Physiology).
MTP_JOINTS: dict[str, PassiveJoint] = {
    "falisse2022": replace(_MTP, stiffness=25.0, damping=2.0,
                           source=_AP + "; MTP spring Falisse et al. 2022"),
    "dhondt2024": replace(_MTP, stiffness=1.0, damping=DEFAULT_DAMPING,
                          source=_AP + "; MTP spring D'Hondt et al. 2024, PredSim default "
                                       "damping"),
}
DEFAULT_MTP: MtpSpring = "dhondt2024"
# gait2392 lumbar_extension is extension-positive: mirrored to flexion-positive below.
_LUMBAR_EXTENSION = PassiveJoint("flexion", -0.35, 30.72, 0.25, -20.36, -0.5236, 0.17,
                                 damping=DEFAULT_DAMPING, source=_AP)
_LUMBAR_BENDING = PassiveJoint("bending", -0.25, 20.36, 0.25, -20.36, -0.3491, 0.3491,
                               damping=DEFAULT_DAMPING, source=_AP)
_LUMBAR_ROTATION = PassiveJoint("rotation", -0.25, 20.36, 0.25, -20.36, -0.3491, 0.3491,
                                damping=DEFAULT_DAMPING, source=_AP)


def _renamed(p: PassiveJoint, dof: str) -> PassiveJoint:
    return PassiveJoint(dof, p.k1, p.k2, p.k3, p.k4, p.theta1, p.theta2, p.stiffness,
                        p.offset, p.damping, p.source)


def riener_edrich_legs(dof_names: Iterable[str]) -> list[RienerEdrichLeg]:
    """The coupled leg model for each side whose hip, knee and ankle flexion the model has."""
    names = set(dof_names)
    return [RienerEdrichLeg(f"{s}_hip_flexion", f"{s}_knee_flexion", f"{s}_ankle_flexion")
            for s in ("left", "right")
            if {f"{s}_hip_flexion", f"{s}_knee_flexion", f"{s}_ankle_flexion"} <= names]


def human55_passive_joints(dof_names: Iterable[str], exclude: Iterable[str] = (),
                           mtp: MtpSpring = DEFAULT_MTP) -> list[PassiveJoint]:
    """The passive element of every actuated DOF of human55 (and its sagittal reductions).

    Legs and trunk get the published exponentials; every other non-pelvis DOF gets the
    default damping. Sides need no flip: human55's left and right axes are mirrored, so each
    DOF's positive sense is anatomical (flexion, adduction, internal rotation) on both sides.
    ``mtp`` names the toe joint's spring and damper (a key of :data:`MTP_JOINTS`).
    """
    if mtp not in MTP_JOINTS:
        raise ValueError(f"mtp: expected one of {sorted(MTP_JOINTS)}, got {mtp!r}")
    legs = {"hip_flexion": _HIP_FLEXION, "hip_adduction": _HIP_ADDUCTION,
            "hip_rotation": _HIP_ROTATION, "knee_flexion": _KNEE_EXTENSION.mirrored(),
            "ankle_flexion": _ANKLE, "subtalar": _SUBTALAR, "toe_flexion": MTP_JOINTS[mtp]}
    spine = {"flexion": _LUMBAR_EXTENSION.mirrored(), "bending": _LUMBAR_BENDING,
             "rotation": _LUMBAR_ROTATION}
    skip = set(exclude)
    names = [n for n in dof_names]
    levels = sum(any(n == f"{lvl}_flexion" for n in names) for lvl in SPINE_LEVELS) or 1
    out = []
    for name in names:
        if name.startswith("pelvis_") or name in skip:
            continue
        base = name.removeprefix("left_").removeprefix("right_")
        if base in legs:
            out.append(_renamed(legs[base], name))
            continue
        level, _, motion = base.partition("_")
        if level in SPINE_LEVELS and motion in spine:
            out.append(_renamed(spine[motion].split(levels), name))
            continue
        out.append(PassiveJoint(name, damping=DEFAULT_DAMPING,
                                source="PredSim default damping (no published limit torque)"))
    return out


@dataclass(frozen=True)
class RienerEdrichLeg:
    r"""Whole-joint passive moments of one leg, coupled (Riener & Edrich 1999, J Biomech 32).

    Angles in degrees (hip flexion phi_H, knee flexion phi_K, ankle dorsiflexion phi_A
    positive), moments in N m, positive in the sense of the angle:

        M_H = exp(1.4655 - 0.0034 phi_K - 0.0750 phi_H)
              - exp(1.3403 - 0.0226 phi_K + 0.0305 phi_H) + 8.072
        M_K = exp(1.800 + 0.0460 phi_A - 0.0352 phi_K + 0.0217 phi_H)
              - exp(-3.971 + 0.0004 phi_A + 0.0495 phi_K - 0.0128 phi_H) - 4.820
              + exp(2.220 - 0.150 phi_K)
        M_A = exp(-7.9763 - 0.1949 phi_A + 0.0008 phi_K)
              - exp(2.1016 + 0.0843 phi_A - 0.0176 phi_K) + 1.792

    These are passive moments of muscles and ligaments together (measured on relaxed
    subjects), the right kind for a torque-driven model with no muscle elements. The last knee
    term reads 1.50/deg in the transcription we had (gurchiek/nms-dyn), a stop so steep that
    5 deg of flexion already remove it; we use 0.150/deg, which makes the hyperextension stop
    act over ~10 deg as the paper's figures show, and say so.
    """

    hip: str
    knee: str
    ankle: str
    damping: float = DEFAULT_DAMPING
    source: str = "Riener & Edrich 1999 (coupled hip-knee-ankle)"

    def moments(self, h, k, a):  # noqa: ANN001, ANN201  (rad; numpy or CasADi)
        exp = np.exp if isinstance(h, (float, int, np.ndarray)) else ca.exp
        d = 180.0 / np.pi
        H, K, A = h * d, k * d, a * d
        m_h = (exp(1.4655 - 0.0034 * K - 0.0750 * H) - exp(1.3403 - 0.0226 * K + 0.0305 * H)
               + 8.072)
        m_k = (exp(1.800 + 0.0460 * A - 0.0352 * K + 0.0217 * H)
               - exp(-3.971 + 0.0004 * A + 0.0495 * K - 0.0128 * H) - 4.820
               + exp(2.220 - 0.150 * K))
        m_a = (exp(-7.9763 - 0.1949 * A + 0.0008 * K) - exp(2.1016 + 0.0843 * A - 0.0176 * K)
               + 1.792)
        return m_h, m_k, m_a


class PassiveMomentModel:
    """tau_pass(q, v) over a model's velocity DOF: a CasADi function (nv) x (nv) -> (nv).

    Args:
        dof_names: the model's DOF names (one per velocity DOF, in order).
        joints: the passive elements; each must name a DOF of the model, at most once.
        scale: factor on every element (1: as published; 0 turns the moments off).
    """

    def __init__(self, dof_names: Sequence[str], joints: Sequence[PassiveJoint],
                 scale: float = 1.0, legs: Sequence[RienerEdrichLeg] = ()):
        names = list(dof_names)
        self.dof_names = names
        self.joints = list(joints)
        self.legs = list(legs)
        seen = set()
        for leg in self.legs:
            for dof in (leg.hip, leg.knee, leg.ankle):
                if dof not in names:
                    raise ValueError(f"passive moment for {dof!r}: the model has no such DOF")
                if any(j.dof == dof and (j.k1 or j.k3 or j.stiffness) for j in self.joints):
                    raise ValueError(f"passive moment for {dof!r} given twice (a coupled leg "
                                     "model and a limit torque)")
        for j in self.joints:
            if j.dof not in names:
                raise ValueError(f"passive moment for {j.dof!r}: the model has no such DOF")
            if j.dof in seen:
                raise ValueError(f"passive moment for {j.dof!r} given twice")
            seen.add(j.dof)
        if not np.isfinite(scale) or scale < 0:
            raise ValueError(f"passive moment scale must be finite and >= 0, got {scale}")
        self.scale = float(scale)
        nv = len(names)
        q, v = ca.SX.sym("q", nv), ca.SX.sym("v", nv)
        tau = [ca.SX(0)] * nv
        for j in self.joints:
            i = names.index(j.dof)
            tau[i] = self.scale * j.moment(q[i], v[i])
        for leg in self.legs:
            ids = [names.index(d) for d in (leg.hip, leg.knee, leg.ankle)]
            for i, m in zip(ids, leg.moments(*(q[i] for i in ids)), strict=True):
                if not any(j.dof == names[i] for j in self.joints):
                    tau[i] = tau[i] - self.scale * leg.damping * v[i]
                tau[i] = tau[i] + self.scale * m
        self.function = ca.Function("passive_moments", [q, v], [ca.vertcat(*tau)],
                                    ["q", "v"], ["tau"])

    def __call__(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Numeric tau_pass (nv, M) at the M columns of q and v."""
        q, v = np.atleast_2d(np.asarray(q, float).T).T, np.atleast_2d(np.asarray(v, float).T).T
        return np.asarray(self.function.map(q.shape[1])(q, v))

    def holdable_range(self, lower: np.ndarray, upper: np.ndarray, limits: np.ndarray,
                       samples: int = 2001) -> tuple[np.ndarray, np.ndarray]:
        """The part of each DOF's range where |tau_pass| <= its actuator's limit (rad, m).

        Past it the passive moment exceeds what the actuator can oppose, so no posture there
        can be held (the limit torques grow exponentially: the toe's reaches 1e23 N m at
        its URDF bound), and IPOPT would meet those values in its line search. Each DOF is
        scanned at rest with the others at 0 (the coupled leg moments change little with
        the other joints). DOF without a finite positive limit keep their range.
        """
        lo, hi = np.array(lower, float), np.array(upper, float)
        limits = np.asarray(limits, float)
        # At rest each element's moment on DOF i depends on q_i alone (others at 0), so each
        # is scanned by itself in numpy rather than through the model's CasADi function.
        curves = {self.dof_names.index(j.dof): (lambda q, j=j: j.moment(q, 0.0))
                  for j in self.joints}
        for leg in self.legs:
            for c, dof in enumerate((leg.hip, leg.knee, leg.ankle)):
                i = self.dof_names.index(dof)
                own = curves.get(i, lambda q: 0.0)

                def coupled(q, c=c, leg=leg, own=own):  # noqa: ANN001, ANN202
                    angles = [np.zeros_like(q)] * 3
                    angles[c] = q
                    return own(q) + leg.moments(*angles)[c]

                curves[i] = coupled
        for i, curve in sorted(curves.items()):
            if not (np.isfinite(lo[i]) and np.isfinite(hi[i]) and limits[i] > 0
                    and np.isfinite(limits[i])):
                continue
            qs = np.linspace(lo[i], hi[i], samples)
            ok = np.abs(self.scale * curve(qs)) <= limits[i]
            if ok.any():
                lo[i], hi[i] = qs[ok].min(), qs[ok].max()
        return lo, hi

    def table(self) -> list[dict[str, object]]:
        """One row per element (for summaries and docs)."""
        return [{"dof": j.dof, "K": [j.k1, j.k2, j.k3, j.k4], "theta": [j.theta1, j.theta2],
                 "stiffness": j.stiffness, "damping": j.damping, "source": j.source}
                for j in self.joints]
