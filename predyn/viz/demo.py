"""A made-up motion of any model, for trying the viewer (tests, screenshots) without a solve.

Every joint swings sinusoidally (left and right in antiphase), a floating or translating root
moves forward, and a fake ground reaction of one body weight alternates between the feet. It
is not dynamics; it is a Solution with the shape of a real one.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin

from predyn.skeleton import Skeleton
from predyn.solution import Solution


def demo_solution(model_path: str | Path, *, root: str = "fixed", duration: float = 1.0,
                  intervals: int = 40, amplitude: float = 0.3, advance: float = 0.6,
                  forces: bool = True) -> Solution:
    """A Solution of the model at ``model_path``: joints swing by ``amplitude`` (rad) with
    period ``duration`` (s), the root advances ``advance`` (m) along x, on 2*intervals+1
    points; with ``forces``, ``grf_left``/``cop_left`` and ``grf_right``/``cop_right``
    extras (N, m) under the lowest joint of each side."""
    sk = Skeleton.from_urdf(model_path, root=root)  # type: ignore[arg-type]
    model = sk.model
    t = np.linspace(0.0, duration, 2 * intervals + 1)
    w = 2.0 * np.pi / duration
    offset, gain, phase = _pattern(model, amplitude)
    # dq(t) = offset + gain sin(w t + phase) + drift t  (nv rows; q = neutral (+) dq)
    drift = np.zeros(model.nv)
    translation = _root_translation_x(model)
    if translation is not None:
        drift[translation] = advance / duration
        gain[translation] = 0.0
    s = np.sin(w * t[None, :] + phase[:, None])
    c = np.cos(w * t[None, :] + phase[:, None])
    dq = offset[:, None] + gain[:, None] * s + drift[:, None] * t[None, :]
    v = gain[:, None] * w * c + drift[:, None]
    a = -gain[:, None] * w**2 * s
    q0 = pin.neutral(model)
    q = np.column_stack([pin.integrate(model, q0, dq[:, k]) for k in range(t.size)])
    q = _lift(model, q)
    actuated = [n for i, n in enumerate(sk.dof_names) if i >= _root_dofs(model)]
    extras = _fake_contacts(model, q, t, sk.body_weight) if forces else {}
    return Solution(t=t, q=q, v=v, a=a, tau=np.zeros((len(actuated), t.size)),
                    dof_names=list(sk.dof_names), tau_names=actuated, extras=extras,
                    translations=sk.translations,
                    model_path=str(sk.path), root=root, converged=True,
                    status="demo motion (not a solve)")


def _root_dofs(model: pin.Model) -> int:
    return model.joints[1].nv if model.njoints > 1 and model.joints[1].nv == 6 else 0


def _root_translation_x(model: pin.Model) -> int | None:
    """Velocity index of the root's forward translation, if it has one."""
    if _root_dofs(model) == 6:
        return 0
    for jid in range(1, model.njoints):
        if model.joints[jid].shortname() == "JointModelPX":
            return model.joints[jid].idx_v
    return None


#: name part -> (offset, amplitude factor, phase): a walking-like swing of the limbs where the
#: model uses these joint names (predyn's human55); other models swing every revolute joint.
GAIT = {
    "hip_flexion": (0.05, 1.3, 0.0),
    "knee_flexion": (0.45, 1.2, -1.6),
    "ankle_flexion": (0.0, 0.5, 0.5),
    "shoulder_flexion": (0.0, 1.0, np.pi),
    "elbow_flexion": (0.35, 0.5, np.pi),
}


def _pattern(model: pin.Model,
             amplitude: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Offset, amplitude and phase of each velocity DOF's swing (rad)."""
    offset = np.zeros(model.nv)
    gain = np.zeros(model.nv)
    phase = np.zeros(model.nv)
    first = _root_dofs(model)
    revolute = [j for j in range(1, model.njoints)
                if model.joints[j].idx_v >= first and model.joints[j].nv == 1
                and model.joints[j].shortname().startswith("JointModelR")]
    named = any(part in model.names[j] for j in revolute for part in GAIT)
    for jid in revolute:
        name = model.names[jid].lower()
        i = model.joints[jid].idx_v
        side = np.pi if ("right" in name or name.startswith("r_")) else 0.0
        if not named:
            gain[i], phase[i] = amplitude, side
            continue
        for part, (o, g, ph) in GAIT.items():
            if part in name:
                offset[i], gain[i], phase[i] = o, g * amplitude, ph + side
    return offset, gain, phase


def _lift(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """A floating root raised so that the lowest joint at the start is at z = 0.05 m."""
    if _root_dofs(model) != 6:
        return q
    data = model.createData()
    pin.forwardKinematics(model, data, q[:, 0])
    lowest = min(float(data.oMi[j].translation[2]) for j in range(1, model.njoints))
    q = q.copy()
    q[2] += 0.05 - lowest
    return q


def _fake_contacts(model: pin.Model, q: np.ndarray, t: np.ndarray,
                   weight: float) -> dict[str, np.ndarray]:
    """One body weight under the lowest joint of the left side in the first half, the right
    in the second (a short double support in between), slightly forward-leaning."""
    data = model.createData()
    pin.forwardKinematics(model, data, q[:, 0])
    feet = {}
    for side in ("left", "right"):
        ids = [j for j in range(1, model.njoints) if side in model.names[j].lower()
               or model.names[j].lower().startswith(side[0] + "_")]
        if ids:
            feet[side] = min(ids, key=lambda j: data.oMi[j].translation[2])
    u = (t - t[0]) / max(t[-1] - t[0], 1e-12)
    load = {"left": np.clip((0.6 - u) / 0.2, 0.0, 1.0), "right": np.clip((u - 0.4) / 0.2, 0, 1)}
    extras: dict[str, np.ndarray] = {}
    for side, jid in feet.items():
        cop = np.empty((3, t.size))
        for k in range(t.size):
            pin.forwardKinematics(model, data, q[:, k])
            cop[:, k] = data.oMi[jid].translation
        cop[2] = 0.0
        share = load[side]
        extras[f"grf_{side}"] = np.vstack([0.15 * weight * share * np.sin(2 * np.pi * u),
                                           np.zeros(t.size), weight * share])
        extras[f"cop_{side}"] = cop
    return extras
