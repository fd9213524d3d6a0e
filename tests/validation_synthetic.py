"""A synthetic 55-DOF walk from analytic curves (no solve), for the validation tests.

Its features are known by construction: the right foot strikes at ``HS`` s (not at the
cycle's start, and the summary's ``leading_foot`` label says "left" on purpose), stance lasts
60 % and double support 2 x 10 % of the cycle; joint curves are periodic bumps whose extrema
the tests evaluate densely from the same formulas.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from predyn.skeleton import Skeleton
from predyn.solution import Solution
from tests.conftest import HUMAN55

T2 = 1.0  # cycle duration (s)
INTERVALS = 200  # collocation intervals of the cycle
HS = 0.03  # right heel strike (s), on a node
STANCE = 0.60  # fraction of the cycle
MASS = 75.0
#: its weight (N) under the model's g, so that validation's mass W / |g| is MASS again
BW = MASS * Skeleton.from_urdf(HUMAN55, visuals=False).gravity_magnitude


def bump(p: np.ndarray, centre: float, kappa: float) -> np.ndarray:
    """A periodic bump over the cycle (percent p), 1 at ``centre``, ~0 half a cycle away."""
    return np.exp(kappa * (np.cos(2 * np.pi * (p - centre) / 100.0) - 1.0))


# Curves of one limb over its own percent of the cycle (0 % = its heel strike), in degrees
# (the model's convention) or BW / N m/kg; the tests evaluate the same formulas.
def knee(p: np.ndarray) -> np.ndarray:
    return 5.0 + 15.0 * bump(p, 15.0, 20.0) + 55.0 * bump(p, 72.0, 8.0)


def hip(p: np.ndarray) -> np.ndarray:
    return 20.0 * np.cos(2 * np.pi * (p - 90.0) / 100.0)


def ankle(p: np.ndarray) -> np.ndarray:
    return 8.0 * bump(p, 45.0, 6.0) - 20.0 * bump(p, 64.0, 30.0)


def shoulder_flexion(p: np.ndarray) -> np.ndarray:
    return -12.0 * np.cos(2 * np.pi * (p - 90.0) / 100.0)  # antiphase with the hip


def shoulder_abduction(p: np.ndarray) -> np.ndarray:
    return 8.0 + 2.0 * np.cos(2 * np.pi * p / 100.0)


def elbow(p: np.ndarray) -> np.ndarray:
    return 30.0 + 10.0 * bump(p, 40.0, 3.0)


def toe(p: np.ndarray) -> np.ndarray:
    return 35.0 * bump(p, 58.0, 40.0)


def knee_extensor_moment(p: np.ndarray) -> np.ndarray:
    return 0.4 * np.sin(2 * np.pi * p / 100.0)


def vgrf(p: np.ndarray) -> np.ndarray:
    """Vertical force (BW): a jump to 0.1 BW at heel strike, two humps, off after 60 %."""
    s = p / (100.0 * STANCE)
    on = s < 1.0
    return np.where(on, 0.1 + 0.9 * np.sin(np.pi * s) + 0.25 * np.sin(3 * np.pi * s), 0.0)


def apgrf(p: np.ndarray) -> np.ndarray:
    s = p / (100.0 * STANCE)
    return np.where(s < 1.0, -0.15 * np.sin(2 * np.pi * s), 0.0)


def percent(t: np.ndarray, side: str) -> np.ndarray:
    """Percent of the cycle of ``side`` (right strikes at HS, left half a cycle later)."""
    start = HS if side == "right" else HS + T2 / 2
    return ((t - start) % T2) / T2 * 100.0


def joint_q(t: np.ndarray, names: list[str], pelvis: dict[str, float]) -> np.ndarray:
    """q (rad, m) of the synthetic walk at times t."""
    q = np.zeros((len(names), t.size))
    for side in ("left", "right"):
        p = percent(t, side)
        for dof, f in (("hip_flexion", hip), ("knee_flexion", knee), ("ankle_flexion", ankle),
                       ("toe_flexion", toe), ("shoulder_flexion", shoulder_flexion),
                       ("shoulder_abduction", shoulder_abduction), ("elbow_flexion", elbow)):
            q[names.index(f"{side}_{dof}")] = np.radians(f(p))
    q[names.index("pelvis_tx")] = 1.3 * t
    q[names.index("pelvis_tz")] = 0.02 * np.cos(4 * np.pi * (t - HS) / T2)
    q[names.index("pelvis_ty")] = pelvis.get("ty", 0.0) * np.sin(2 * np.pi * (t - HS) / T2)
    # pelvis angles vanish at both heel strikes, so the step width is the heels' geometry
    for dof in ("pelvis_list", "pelvis_rotation"):
        q[names.index(dof)] = np.radians(pelvis.get(dof, 0.0)) * np.sin(
            2 * np.pi * (t - HS) / T2)
    return q


def write_synthetic_walk(folder: Path, pelvis: dict[str, float] | None = None,
                         model_path: str | None = str(HUMAN55)) -> Path:
    """A walk result folder (``cycle/`` and ``summary.json``) of the synthetic walk."""
    pelvis = pelvis or {}
    sk = Skeleton.from_urdf(HUMAN55)
    names = sk.dof_names
    tau_names = [n for n, e in zip(names, sk.effort_limits, strict=True) if e > 0]
    t = np.linspace(0.0, T2, 2 * INTERVALS + 1)
    dt = 1e-6
    q = joint_q(t, names, pelvis)
    v = (joint_q(t + dt, names, pelvis) - joint_q(t - dt, names, pelvis)) / (2 * dt)
    tau = np.zeros((len(tau_names), t.size))
    extras = {}
    for side in ("left", "right"):
        p = percent(t, side)
        tau[tau_names.index(f"{side}_knee_flexion")] = -MASS * knee_extensor_moment(p)
        extras[f"grf_{side}"] = np.vstack([apgrf(p), np.zeros_like(p), vgrf(p)]) * BW
    cycle = Solution(t=t, q=q, v=v, a=np.zeros_like(v), tau=tau, dof_names=names,
                     tau_names=tau_names, extras=extras, model_path=model_path,
                     converged=True, status="synthetic")
    folder = Path(folder)
    cycle.save(folder / "cycle")
    frames = [f"{s}_{n}" for s in ("left", "right") for n in ("heel", "met1", "met5", "toe")]
    summary = {"converged": True, "name": "synthetic walk", "body_weight_n": BW,
               "leading_foot": "left", "contact_frames": frames}
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder
