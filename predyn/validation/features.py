r"""Gait features of a predicted walk, from its arrays, in the conventions of measured gait.

A predicted gait cycle (``DIR/cycle`` of a walk) becomes a :class:`WalkCycle`: the curves of
one limb over 0-100 % of the cycle from that limb's heel strike, in the units and sign
conventions of the normative data (:mod:`predyn.validation.norms`), plus the figures that need
the model (centre of mass, foot points).

Gait events come from the forces, not from the contact schedule: a foot is on the ground
while its vertical force exceeds :data:`~predyn.grf.CONTACT_THRESHOLD_BW` body weights (the
walk summary's threshold); heel strike is the
crossing upward, toe off the crossing downward. The limb analysed is the one whose heel
strike is nearest the cycle's start (the leading foot of a predyn walk).

Model -> lab conventions (checked against the joint axes of ``models/human55.urdf``; world x
forward, y left, z up):

- hip flexion (axis -y), knee flexion (+y), ankle flexion (-y, + = dorsiflexion), toe flexion
  (-y, + = toe up) and shoulder/elbow flexion (-y) have the lab's signs; shoulder abduction
  (+x left, -x right) is + away from the body on both sides.
- pelvic tilt (axis +y) is + anterior, as in the lab; hip flexion and pelvic tilt get the
  pelvis-frame offset: :math:`\theta_{lab} = \theta_{model} + \delta`, because the lab's
  pelvis frame is tilted forward by about :math:`\delta` when the model's is upright.
- obliquity: ``pelvis_list`` (axis +x) lifts the left side, so ipsilateral-up is
  :math:`+` list for the left limb and :math:`-` list for the right; rotation:
  ``pelvis_rotation`` (+z) moves the right side forward, so ipsilateral-forward is
  :math:`-` rotation for the left limb and :math:`+` for the right.
- joint torques are internal moments with the DOF's sign (flexor / dorsiflexor +); the lab's
  extensor / plantarflexor moments are :math:`-\tau / m` (N m/kg), m the subject's mass.
- ground reaction forces (N, world) divided by the body weight W = m |g| (N, g the model's):
  vertical = f_z, fore-aft = f_x.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from predyn.errors import InputError
from predyn.grf import CONTACT_THRESHOLD_BW, force_peaks
from predyn.solution import Solution
from predyn.transcription.hermite_simpson import interpolate_quadratic

#: Prominence (body weights) a vertical-force maximum needs to count as a peak.
PEAK_PROMINENCE_BW = 0.02
#: Samples of the cycle used to find events and to build the curves.
SAMPLES = 2000
#: Percent grid of the curves (0, 0.25, ..., 100).
PCT = np.linspace(0.0, 100.0, 401)
SIDES = ("left", "right")

#: Curve -> (model DOF name without side, sign for the left limb, sign for the right limb,
#: whether the DOF is per side). Angles in degrees, lab conventions (module docstring).
ANGLE_DOFS: dict[str, tuple[str, float, float, bool]] = {
    "hip_flexion": ("hip_flexion", 1.0, 1.0, True),
    "knee_flexion": ("knee_flexion", 1.0, 1.0, True),
    "ankle_dorsiflexion": ("ankle_flexion", 1.0, 1.0, True),
    "toe_dorsiflexion": ("toe_flexion", 1.0, 1.0, True),
    "pelvic_tilt": ("pelvis_tilt", 1.0, 1.0, False),
    "pelvic_obliquity": ("pelvis_list", 1.0, -1.0, False),
    "pelvic_rotation": ("pelvis_rotation", -1.0, 1.0, False),
    "shoulder_flexion": ("shoulder_flexion", 1.0, 1.0, True),
    "shoulder_abduction": ("shoulder_abduction", 1.0, 1.0, True),
    "elbow_flexion": ("elbow_flexion", 1.0, 1.0, True),
}
#: Why the moments are missing when the body mass is unknown (no model gives |g|).
NO_MASS = "no body mass: the model (URDF), whose g turns weight into mass, is not readable"
#: Curves that get the pelvis-frame offset.
OFFSET_CURVES = ("hip_flexion", "pelvic_tilt")
#: Moment curve -> (model DOF without side); lab moment = -tau / mass.
MOMENT_DOFS = {"hip_extensor_moment": "hip_flexion", "knee_extensor_moment": "knee_flexion",
               "ankle_plantarflexor_moment": "ankle_flexion"}


@dataclass
class WalkCycle:
    """One limb's predicted gait cycle in the norms' conventions.

    Attributes:
        side: the limb ("left"/"right"); 0 % is its heel strike (from the forces).
        pct: (n,) percent of the cycle; curves: name -> (n,) values (deg, BW, N m/kg).
        missing: curve or figure name -> why the model cannot give it.
        heel_strike_s: time of the limb's heel strike relative to the cycle's start (s, in
            [-T/2, T/2) of the cycle's duration T; negative: just before the end wraps).
        stance_pct, double_support_pct, toe_off_pct: from the forces (% of the cycle).
        scalars: figures that are not curves (m or N m/kg), name -> value.
    """

    side: str
    pct: np.ndarray
    curves: dict[str, np.ndarray]
    missing: dict[str, str]
    heel_strike_s: float
    stance_pct: float
    double_support_pct: float
    toe_off_pct: float
    scalars: dict[str, float] = field(default_factory=dict)


def foot_events(t: np.ndarray, fz_bw: np.ndarray) -> tuple[list[float], list[float]]:
    r"""Heel strikes and toe offs (s) of one foot on a uniform periodic grid ``t`` of [0, T).

    Where :math:`f_z / BW` crosses :data:`~predyn.grf.CONTACT_THRESHOLD_BW` upward (heel
    strike) or downward (toe off), refined by linear interpolation between the two samples
    around the crossing.
    """
    on = fz_bw > CONTACT_THRESHOLD_BW
    dt = t[1] - t[0]
    period = t[-1] + dt
    out: tuple[list[float], list[float]] = ([], [])
    for i in np.flatnonzero(on != np.roll(on, 1)):
        a, b = fz_bw[i - 1], fz_bw[i]
        frac = (CONTACT_THRESHOLD_BW - a) / (b - a) if b != a else 0.0
        out[0 if on[i] else 1].append(float((t[i] - dt + frac * dt) % period))
    return out


def _choose_strike(strikes: list[float], offs: list[float], period: float) -> float:
    """The heel strike that begins the longest stance (one per cycle in a clean walk)."""
    def stance(hs: float) -> float:
        return min(((to - hs) % period for to in offs), default=period)

    return max(strikes, key=stance)


def walk_cycle(cycle: Solution, body_weight: float, body_mass: float | None,
               pelvis_offset_deg: float, model=None,  # noqa: ANN001
               contact_frames: list[str] | None = None) -> WalkCycle:
    """The gait cycle ``cycle`` seen from the limb that strikes first (module docstring).

    ``body_weight`` (N) normalizes the forces, ``body_mass`` (kg, W / |g|) the moments (None:
    the moments are missing); ``model`` (``pin.Model``, optional) and ``contact_frames`` (the
    walk's foot points, names ``<side>_...``) give the centre of mass excursions, the step
    width and the swing-to-stance foot distance.
    """
    T2 = cycle.final_time
    BW = body_weight
    for side in SIDES:
        if f"grf_{side}" not in cycle.extras:
            raise InputError(f"expected ground reaction forces 'grf_{side}' in the cycle "
                             "(a walk's DIR/cycle)", file=str(cycle.model_path or "cycle"))
    tf = np.linspace(0.0, T2, SAMPLES, endpoint=False)
    fz = {s: interpolate_quadratic(tf, cycle.t, cycle.extras[f"grf_{s}"])[2] / BW for s in SIDES}
    events = {s: foot_events(tf, fz[s]) for s in SIDES}
    for s in SIDES:
        if not events[s][0]:
            raise InputError(f"no heel strike of the {s} foot found: its vertical force never "
                             f"crosses {CONTACT_THRESHOLD_BW} BW", key="cycle")
    strike = {s: _choose_strike(*events[s], T2) for s in SIDES}
    side = min(SIDES, key=lambda s: min(strike[s], T2 - strike[s]))
    other = SIDES[1 - SIDES.index(side)]
    hs = strike[side]
    to = min(((x - hs) % T2 for x in events[side][1]), default=T2)
    on = {s: fz[s] > CONTACT_THRESHOLD_BW for s in SIDES}

    times = (hs + PCT / 100.0 * T2) % T2
    smp = cycle.sample(times)
    names = cycle.dof_names
    curves: dict[str, np.ndarray] = {}
    missing: dict[str, str] = {}
    for name, (dof, sgn_l, sgn_r, sided) in ANGLE_DOFS.items():
        full = f"{side}_{dof}" if sided else dof
        if full not in names:
            missing[name] = f"the model has no DOF {full!r}"
            continue
        y = np.degrees(smp["q"][names.index(full)]) * (sgn_l if side == "left" else sgn_r)
        curves[name] = y + (pelvis_offset_deg if name in OFFSET_CURVES else 0.0)
    for name, dof in MOMENT_DOFS.items():
        full = f"{side}_{dof}"
        if body_mass is None:
            missing[name] = NO_MASS
            continue
        if full not in cycle.tau_names:
            missing[name] = f"the model has no actuated DOF {full!r}"
            continue
        curves[name] = -smp["tau"][cycle.tau_names.index(full)] / body_mass
    grf = interpolate_quadratic(times, cycle.t, cycle.extras[f"grf_{side}"]) / BW
    curves["vgrf_bw"], curves["apgrf_bw"] = grf[2], grf[0]

    scalars: dict[str, float] = {}
    knee = f"{side}_knee_flexion"
    if body_mass is None:
        missing["knee_moment_zigzag"] = NO_MASS
    elif knee in cycle.tau_names:
        # the node-to-node alternation is a property of the NLP's values: measured on the
        # collocation points themselves, not on an interpolant
        scalars["knee_moment_zigzag"] = zigzag(-cycle.tau[cycle.tau_names.index(knee)]
                                               / body_mass)
    offset = hs - T2 if hs >= T2 / 2 else hs
    result = WalkCycle(side=side, pct=PCT.copy(), curves=curves, missing=missing,
                       heel_strike_s=float(offset), stance_pct=100.0 * float(np.mean(on[side])),
                       double_support_pct=100.0 * float(np.mean(on[side] & on[other])),
                       toe_off_pct=100.0 * to / T2, scalars=scalars)
    if model is None:
        for key in ("com_vertical_excursion", "com_lateral_excursion", "step_width",
                    "min_foot_distance"):
            missing[key] = "the model (URDF) could not be loaded"
    else:
        _model_figures(result, cycle, model, contact_frames or [], strike, times, BW)
    return result


def _model_figures(res: WalkCycle, cycle: Solution, model, frames: list[str],  # noqa: ANN001
                   strike: dict[str, float], times: np.ndarray, BW: float) -> None:
    """Centre of mass excursions, step width and the swing-to-stance foot distance (m)."""
    from predyn.dynamics import center_of_mass, frame_placement

    q = cycle.sample(times)["q"]
    com = np.asarray(center_of_mass(model).map(q.shape[1])(q))
    res.scalars["com_vertical_excursion"] = float(np.ptp(com[2]))
    if "pelvis_ty" in cycle.dof_names:
        res.scalars["com_lateral_excursion"] = float(np.ptp(com[1]))
    else:
        res.missing["com_lateral_excursion"] = "a planar model (no DOF 'pelvis_ty')"
    by_side = {s: [f for f in frames if f.startswith(f"{s}_") and model.existFrame(f)]
               for s in SIDES}
    if not all(by_side.values()):
        for key in ("step_width", "min_foot_distance"):
            res.missing[key] = "the walk's summary names no foot contact points of the model"
        return

    def points(side: str, q_: np.ndarray) -> np.ndarray:  # (3, n, P)
        return np.stack([np.asarray(frame_placement(model, f).map(q_.shape[1])(q_)[0])
                         for f in by_side[side]], axis=2)

    # step width: lateral distance of the heel points, each foot at its own heel strike
    heel = {}
    for s in SIDES:
        qs = cycle.sample(np.array([strike[s]]))["q"]
        p = points(s, qs)[:, 0, :]
        k = [i for i, f in enumerate(by_side[s]) if "heel" in f]
        heel[s] = p[:, k].mean(axis=1) if k else p.mean(axis=1)
    res.scalars["step_width"] = float(abs(heel["left"][1] - heel["right"][1]))
    # swing-to-stance distance: closest pair of foot points while one foot alone is loaded
    fz = {s: interpolate_quadratic(times, cycle.t, cycle.extras[f"grf_{s}"])[2] / BW
          for s in SIDES}
    pts = {s: points(s, q) for s in SIDES}
    d = np.linalg.norm(pts["left"][:, :, :, None] - pts["right"][:, :, None, :], axis=0)
    single = (fz["left"] > CONTACT_THRESHOLD_BW) != (fz["right"] > CONTACT_THRESHOLD_BW)
    if single.any():
        res.scalars["min_foot_distance"] = float(d.reshape(d.shape[0], -1)[single].min())
    else:
        res.missing["min_foot_distance"] = "the walk has no single support"


# -- features of curves (the same functions measure predictions and normative curves) ------
def window(pct: np.ndarray, y: np.ndarray, lo: float, hi: float) -> tuple[np.ndarray,
                                                                        np.ndarray]:
    """The part of the curve with lo <= pct <= hi."""
    m = (pct >= lo) & (pct <= hi)
    return pct[m], y[m]


def extremum(kind: str, lo: float, hi: float) -> Callable[[np.ndarray, np.ndarray],
                                                         tuple[float, float]]:
    """A feature ``(pct, y) -> (value, pct at which it occurs)``: max or min in [lo, hi] %."""
    def f(pct: np.ndarray, y: np.ndarray) -> tuple[float, float]:
        p, v = window(pct, y, lo, hi)
        i = int(np.argmax(v) if kind == "max" else np.argmin(v))
        return float(v[i]), float(p[i])

    return f


def peak_abs(pct: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Largest magnitude over the cycle and where."""
    i = int(np.argmax(np.abs(y)))
    return float(abs(y[i])), float(pct[i])


def stance_end(pct: np.ndarray, vgrf: np.ndarray) -> float:
    """Toe off (%) of a vertical-force curve: where it first falls below the threshold
    after 10 % of the cycle (the heel-strike sample itself may lie below it)."""
    after = np.flatnonzero((pct > 10.0) & (vgrf < CONTACT_THRESHOLD_BW))
    return float(pct[after[0]]) if after.size else 100.0


def vgrf_shape(pct: np.ndarray, vgrf: np.ndarray) -> dict[str, tuple[float, float]]:
    """The loading and push-off peaks and the valley between them, each (BW, %).

    The first peak is the largest force in the first half of stance, the second the largest
    in the second half (stance from the forces), the valley the smallest force between them:
    defined for any curve, however many maxima it has.
    """
    end = stance_end(pct, vgrf)
    first = extremum("max", 0.0, end / 2)(pct, vgrf)
    second = extremum("max", end / 2, end)(pct, vgrf)
    valley = extremum("min", first[1], second[1])(pct, vgrf)
    return {"first": first, "valley": valley, "second": second}


def local_maxima(pct: np.ndarray, vgrf: np.ndarray) -> int:
    """Number of maxima of the vertical force during stance with a prominence of at least
    :data:`PEAK_PROMINENCE_BW` (a measured curve has two)."""
    p, v = window(pct, vgrf, 0.0, stance_end(pct, vgrf))
    return int(force_peaks(v, PEAK_PROMINENCE_BW).size)


def zigzag(y: np.ndarray) -> float:
    r"""Largest node-to-node alternation of a sampled curve:
    :math:`\max_j |y_j - (y_{j-1} + y_{j+1})/2|` over its interior samples (its units)."""
    y = np.asarray(y, dtype=float)
    return float(np.max(np.abs(y[1:-1] - 0.5 * (y[:-2] + y[2:])))) if y.size > 2 else 0.0


def correlation(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson's r of two curves on the same grid (nan when one is constant)."""
    a, b = np.asarray(a) - np.mean(a), np.asarray(b) - np.mean(b)
    den = float(np.sqrt(np.sum(a * a) * np.sum(b * b)))
    return float(np.sum(a * b) / den) if den > 0 else float("nan")
