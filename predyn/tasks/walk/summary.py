"""Gait figures of a predicted walk: the summary (``summary.json``) and ``grf.csv``.

Everything is measured on the step and its reconstructed cycle, on a grid ``FINE`` times finer
than the mesh where the motion between collocation points matters (slip, penetration, joint
speeds); definitions in docs/walking.md.
"""

from __future__ import annotations

import csv
import io
from typing import TYPE_CHECKING

import numpy as np

from predyn.grf import CONTACT_THRESHOLD_BW, force_peaks
from predyn.solution import Solution
from predyn.solution.units import column
from predyn.task.constraints.shank_clearance import has_shanks, shank_distances, shank_ends
from predyn.task.contact import Ground, Stairs
from predyn.tasks.walk.guess import SIDES

if TYPE_CHECKING:
    from predyn.tasks.walk.run import WalkPrediction

#: Points per interval of the fine grid used for checks between collocation points.
FINE = 10


def _convex_hull(pts: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of distinct 2-D points, counter-clockwise (Andrew's
    monotone chain); fewer than 3 when they are collinear."""
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    p = pts[order]

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    def chain(points: np.ndarray) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        for x in points:
            while len(out) >= 2 and cross(out[-2], out[-1], x) <= 1e-15:
                out.pop()
            out.append(x)
        return out

    lower, upper = chain(p), chain(p[::-1])
    return np.array(lower[:-1] + upper[:-1])


def _inside(point: np.ndarray, polygon: np.ndarray, tol: float = 1e-6) -> bool:
    """Is the 2-D point in the convex hull of the polygon's vertices (or on its segment)?

    Within ``tol`` (m) of the hull's edges counts as inside; a hull of collinear points is
    a segment, and a point within 0.1 mm of it is on it.
    """
    pts = np.unique(np.round(polygon, 9), axis=0)
    if len(pts) == 1:
        return bool(np.linalg.norm(point - pts[0]) <= 1e-4)
    hull = _convex_hull(pts)
    if len(hull) < 3:  # collinear: a segment
        d = pts[-1] - pts[0]
        t = np.dot(pts - pts[0], d) / np.dot(d, d)
        a, b = pts[0] + t.min() * d, pts[0] + t.max() * d
        seg = b - a
        s = np.clip(np.dot(point - a, seg) / np.dot(seg, seg), 0.0, 1.0)
        return bool(np.linalg.norm(point - (a + s * seg)) <= 1e-4)
    edges = np.roll(hull, -1, axis=0) - hull
    rel = point - hull
    # outward distance of the point from each edge's line (counter-clockwise hull)
    outside = -(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0]) / np.linalg.norm(edges, axis=1)
    return bool(np.all(outside <= tol))


def cop_inside(wrench: dict[str, dict[str, np.ndarray]], loaded_tol: float) -> bool:
    """True when every foot's CoP lies in the support polygon of its loaded points."""
    for w in wrench.values():
        fz, pts, cop = w["fz"], w["points"], w["cop"]
        for j in range(cop.shape[1]):
            on = fz[:, j] > loaded_tol
            if not on.any() or np.isnan(cop[0, j]):
                continue
            if not _inside(cop[:2, j], pts[:2, j, :][:, on].T):
                return False
    return True


def peaks_and_valley(fz: np.ndarray, loaded: np.ndarray) -> dict[str, float]:
    """The vertical GRF's two classic figures of one stance (BW): the loading-response peak
    (highest in the first half of stance), the push-off peak (highest in the second half) and
    the mid-stance valley (lowest between the two), as gait labs read them.

    ``fz`` and ``loaded`` sample one foot over the cycle; stance is the first loaded run.
    """
    on = np.flatnonzero(loaded)
    if on.size == 0:
        return {}
    end = on[0] + int(np.argmin(loaded[on[0]:])) if not loaded[on[0]:].all() else fz.size
    start, mid = on[0], (on[0] + end) // 2
    i1 = start + int(np.argmax(fz[start:mid]))
    i2 = mid + int(np.argmax(fz[mid:end]))
    return {"loading_peak": float(fz[i1]), "valley": float(np.min(fz[i1:i2 + 1])),
            "push_off_peak": float(fz[i2])}


def cycle_loaded(pred: WalkPrediction, n_points: int) -> np.ndarray:
    """(P, n_points) scheduled contact over the cycle: the step's, then its mirror's (a
    stride's own schedule)."""
    if pred.is_stride:
        return pred.contact.loaded(n_points)
    m = (n_points + 1) // 2
    step = pred.contact.loaded(m)
    twin = step[pred.contact.twin_indices()]
    return np.concatenate([step, twin[:, 1:]], axis=1)


def _max_slip(x: np.ndarray, loaded: np.ndarray) -> float:
    """Largest horizontal drift (m) of a point from where its contact began, (3, n, P) x."""
    worst = 0.0
    for i in range(loaded.shape[0]):
        idx = np.flatnonzero(loaded[i])
        if idx.size == 0:
            continue
        for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
            xy = x[:2, run, i]
            worst = max(worst, float(np.max(np.hypot(*(xy - xy[:, :1])))))
    return worst


def simpson(t: np.ndarray, y: np.ndarray) -> float:
    """Simpson's rule over collocation points (nodes and midpoints alternate in t)."""
    h = t[2::2] - t[0:-1:2]
    return float(np.sum(h / 6.0 * (y[0:-1:2] + 4.0 * y[1::2] + y[2::2])))


def effort(sol: Solution, tau_limits: np.ndarray) -> float:
    """The unweighted effort int sum_i (tau_i / tau_max,i)^2 dt (s) of the active torques.

    Comparable between runs whatever their measure's joint weights, actuator dynamics or
    scaling: the same quadrature (Simpson's rule) as the NLP's torque-square measure.
    """
    per_point = np.sum((sol.tau / np.asarray(tau_limits, float)[:, None]) ** 2, axis=0)
    return simpson(sol.t, per_point)


def summarize(pred: WalkPrediction, step: Solution, cycle: Solution, wall_time: float,
              cycle_wrench: dict[str, dict[str, np.ndarray]] | None = None) -> dict[str, object]:
    """Gait figures of the step and its cycle (see docs/walking.md for the definitions).

    ``cycle_wrench``: the cycle's ``PointContact.group_wrench`` when the caller has it already.
    """
    sk, contact = pred.skeleton, pred.contact
    names = sk.dof_names
    T = pred.step_time
    BW = pred.body_weight
    # Fine grid over the cycle: motion between collocation points as the NLP saw it.
    n_int = (cycle.t.size - 1) // 2
    tf = np.linspace(0.0, cycle.final_time, FINE * n_int + 1)
    s = cycle.sample(tf)
    u = s[contact.name]
    wf = contact.group_wrench(s["q"], u)
    x = contact.positions_at(s["q"])
    xd = contact.velocities_at(s["q"], s["v"])
    lead_side = pred.config.leading
    fz_lead = wf[lead_side]["grf"][2] / BW
    on = {side: wf[side]["grf"][2] / BW > CONTACT_THRESHOLD_BW for side in wf}
    both = np.logical_and(*[on[side] for side in SIDES])
    # Scheduled contact on the fine grid: inside intervals loaded at both ends and midpoint.
    mask = cycle_loaded(pred, cycle.t.size)
    k = np.clip(np.searchsorted(cycle.t[::2], tf, side="right") - 1, 0, n_int - 1)
    loaded_pts = mask[:, 2 * k] & mask[:, 2 * k + 1] & mask[:, 2 * k + 2]  # (P, n)
    slip = np.hypot(xd[0], xd[1]).T  # (P, n)
    revolute = sk.rotational_dofs
    # Friction: the pyramid |f_x|, |f_y| <= mu f_z is imposed at the collocation points, so
    # that is where its ratio is reported; between them the quadratic interpolants of f_x and
    # f_z can cross at a contact transition, so the fine grid's |f_t| / f_z is given apart.
    uc = cycle.controls[contact.name]
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(uc[2::3] > 1.0, np.maximum(np.abs(uc[0::3]), np.abs(uc[1::3]))
                         / uc[2::3], 0.0)
        ratio_fine = np.where(u[2::3] > 1.0, np.hypot(u[0::3], u[1::3]) / u[2::3], 0.0)
    wc = cycle_wrench if cycle_wrench is not None else contact.group_wrench(
        cycle.q, cycle.controls[contact.name])
    summary: dict[str, object] = {
        "effort": effort(step, pred.problem.tau_limits),
        # the measure's per-DOF weights, which its name does not carry (the library compares
        # both before it hands an entry's multipliers to a task)
        "joint_weights": pred.config.joint_weights(),
        # the feet's separation rows, which the measure does not name either
        "foot_separation": pred.config.contact.separation_record(),
        "wall_time_s": wall_time,
        "dof": sk.nv,
        "nodes": pred.study.transcription.nodes,
        "speed_m_s": pred.speed,
        "step_length_m": pred.step_length,
        "step_time_s": T,
        "cadence_steps_min": 60.0 / T,
        "stance_fraction": float(np.mean(on[lead_side][:-1])),
        "double_support_fraction": float(np.mean(both[:-1])),
        "peak_vertical_grf_bw": [float(fz_lead[i]) for i in force_peaks(fz_lead, 0.05)],
        "vertical_grf_bw": peaks_and_valley(fz_lead, on[lead_side]),
        "symmetry_residual": pred.symmetry.residual(step.q, step.v),
        "max_penetration_m": float(max(0.0, -float(np.min(
            x[2] - contact.ground.height(x[0], x[1]))))),
        "max_slip_speed_m_s": float(np.max(slip[loaded_pts])) if loaded_pts.any() else 0.0,
        "max_slip_m": _max_slip(x, loaded_pts),
        "max_friction_ratio": float(np.max(ratio)),
        "max_friction_ratio_fine": float(np.max(ratio_fine)),
        "max_joint_speed_rad_s": float(np.max(np.abs(s["v"][revolute]))),
        "cop_inside_support": cop_inside(wc, 1e-6 * BW),
        "joint_range_deg": {names[i]: [float(np.degrees(cycle.q[i].min())),
                                       float(np.degrees(cycle.q[i].max()))] for i in revolute},
        "translation_range_m": {names[i]: [float(cycle.q[i].min()), float(cycle.q[i].max())]
                                for i in range(len(names)) if i not in revolute},
        "body_weight_n": BW,
        "gravity_m_s2": sk.gravity_magnitude,
        "total_mass_kg": float(sk.total_mass),
        "leading_foot": lead_side,
        "subject": {"stature": pred.config.subject.stature, "mass": pred.config.subject.mass},
        "contact_frames": [p.frame for p in contact.points],
        "schedule": {"foot_flat": pred.gait_schedule.foot_flat,
                     "heel_off": pred.gait_schedule.heel_off,
                     "toe_off": pred.gait_schedule.toe_off},
        "ground": contact.ground.describe(),
        # what the task declares beyond its numbers (a stride, loads, joint ranges): the
        # gait library starts a task of a recorded condition only from that condition's
        # entries or plain steps (predyn.tasks.walk.library)
        "condition": pred.config.condition(),
    }
    clearance = nosing_clearance(contact.ground, x)
    if clearance is not None:
        summary["nosing_clearance_m"] = clearance
    if pred.arm_check is not None:
        # the elbows' and wrists' clearance rows on the fine grid, imposed or not: >= 1 is
        # outside the trunk (below 1 an arm passes through it)
        summary["arm_clearance_min"] = float(np.min(pred.arm_check.values(s["q"])))
    if has_shanks(sk.model) and all(contact.lateral_free):
        # the shanks' axes on the fine grid, kept apart or not (contact.min_shank_distance):
        # near 0 one leg passes through the other
        summary["shank_distance_min_m"] = min(
            d for d, _, _ in shank_distances(shank_ends(sk.model, s["q"])))
    if pred.config.name:
        summary["name"] = pred.config.name
    return summary


def nosing_clearance(ground: Ground, x: np.ndarray, band: float = 0.01) -> float | None:
    """Least height (m) of any contact point above a stair's nosing while it passes over it
    (within ``band`` m of the nosing in x, on the fine grid; < 0: the point went into the
    step), or None on a ground without nosings or when no point passes one."""
    if not isinstance(ground, Stairs):
        return None
    worst = None
    for k, xk in enumerate(ground.nosings()):
        top = ground.level + (k + 1) * ground.rise
        near = np.abs(x[0] - xk) <= band  # (M, P)
        if near.any():
            gap = float(np.min(x[2][near] - top))
            worst = gap if worst is None else min(worst, gap)
    return worst


def grf_csv(cycle: Solution, body_weight: float) -> str:
    """Per foot force (N, world) and CoP (m) at the cycle's collocation points."""
    buf = io.StringIO()
    w = csv.writer(buf)
    header = [column("time", "s"), column("cycle", "%")]
    for side in SIDES:
        header += [column(f"{side}_f{c}", "N") for c in "xyz"]
        header += [column(f"{side}_cop_{c}", "m") for c in "xyz"]
    header += [column(f"{side}_fz", "BW") for side in SIDES]
    w.writerow(header)
    T2 = cycle.final_time
    for j, t in enumerate(cycle.t):
        row = [t, 100 * t / T2]
        for side in SIDES:
            row += list(cycle.extras[f"grf_{side}"][:, j]) + list(cycle.extras[f"cop_{side}"][:, j])
        row += [cycle.extras[f"grf_{side}"][2, j] / body_weight for side in SIDES]
        w.writerow(["" if np.isnan(x) else f"{x:.8g}" for x in row])
    return buf.getvalue()




def symmetry_index(right: float, left: float) -> float:
    """Robinson et al. (1987): SI = 100 (R - L) / ((R + L) / 2) (%; 0: symmetric)."""
    mean = 0.5 * (right + left)
    return float(100.0 * (right - left) / mean) if mean != 0 else 0.0


def asymmetry(pred: WalkPrediction, stride: Solution,
              wrench: dict[str, dict[str, np.ndarray]] | None = None
              ) -> dict[str, dict[str, float]]:
    """Left and right figures of a predicted stride and their symmetry indices.

    Step length: how far a heel lands ahead of the other heel (m; the two add up to the
    stride); stance: the fraction of the cycle the foot carries more than the contact
    threshold; peak vertical GRF (BW); hip, knee and ankle flexion ranges (deg).
    ``wrench``: the stride's ``PointContact.group_wrench`` when the caller has it already.
    """
    names = pred.skeleton.dof_names
    BW = pred.body_weight
    if wrench is None:
        wrench = pred.contact.group_wrench(stride.q, stride.controls[pred.contact.name])
    lead = pred.config.leading
    other = next(s for s in SIDES if s != lead)
    x = pred.contact.positions_at(stride.q)  # (3, M, P)
    frames = [p.frame for p in pred.contact.points]
    heel = {s: frames.index(f"{s}_heel") for s in SIDES if f"{s}_heel" in frames}
    half = (stride.t.size - 1) // 2  # the other foot's heel strike: the middle point
    stride_length = 2 * pred.step_length
    figures: dict[str, dict[str, float]] = {}
    if len(heel) == 2:
        other_step = float(x[0, half, heel[other]] - x[0, 0, heel[lead]])
        figures["step_length_m"] = {lead: stride_length - other_step, other: other_step}
    fz = {s: wrench[s]["grf"][2] / BW for s in SIDES}
    figures["stance_fraction"] = {s: float(np.mean(fz[s][:-1] > CONTACT_THRESHOLD_BW))
                                  for s in SIDES}
    figures["peak_vertical_grf_bw"] = {s: float(np.max(fz[s])) for s in SIDES}
    for joint in ("hip_flexion", "knee_flexion", "ankle_flexion"):
        rng = {}
        for s in SIDES:
            if f"{s}_{joint}" in names:
                q = np.degrees(stride.q[names.index(f"{s}_{joint}")])
                rng[s] = float(q.max() - q.min())
        if len(rng) == 2:
            figures[f"{joint}_range_deg"] = rng
    return {k: {**v, "symmetry_index_pct": symmetry_index(v["right"], v["left"])}
            for k, v in figures.items()}
