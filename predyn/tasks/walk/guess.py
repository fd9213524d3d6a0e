"""Initial guesses of a walk: a deterministic kinematic gait pattern, or another solution.

The pattern is a caricature of normal gait (Winter 2009; Perry 1992) at each leg's phase, with
torques by inverse dynamics under the scheduled share of body weight on the loaded points. It
depends on nothing but the prediction, so the same config always starts from the same point.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from predyn.solution import Solution

if TYPE_CHECKING:
    from predyn.tasks.walk.run import WalkPrediction

SIDES = ("left", "right")


def _bump(phase: np.ndarray, centre: float, width: float) -> np.ndarray:
    d = (phase - centre + 0.5) % 1.0 - 0.5  # periodic distance
    return np.exp(-(d / width) ** 2)


def gait_pattern(phase: np.ndarray) -> dict[str, np.ndarray]:
    """Sagittal joint angles (rad) of one leg over its gait cycle phase (0 = heel strike).

    A smooth caricature of normal gait (shapes after Winter 2009): hip flexion
    10 + 20 cos(2 pi (phase - 0.88)) deg (+30 late swing, -10 at terminal stance); knee
    flexion 5 deg + a 13 deg loading bump at 15 % + a 55 deg swing bump at 72 %; ankle
    dorsiflexion -5 deg at 5 %, +10 deg at 42 %, -18 deg at 62 %; toe dorsiflexion 25 deg at
    55 %. Used only as the starting point of the optimization.
    """
    p = np.asarray(phase, dtype=float) % 1.0
    deg = np.radians
    return {
        "hip_flexion": deg(10 + 20 * np.cos(2 * np.pi * (p - 0.88))),
        "knee_flexion": deg(5 + 13 * _bump(p, 0.15, 0.07) + 55 * _bump(p, 0.72, 0.11)),
        "ankle_flexion": deg(-5 * _bump(p, 0.05, 0.04) + 10 * _bump(p, 0.42, 0.12)
                             - 18 * _bump(p, 0.62, 0.06)),
        "toe_flexion": deg(25 * _bump(p, 0.55, 0.06)),
    }


def kinematic_guess(pred: WalkPrediction):  # noqa: ANN201 - a GuessProvider
    """The deterministic initial guess (documented in docs/walking.md).

    q(t): each leg follows :func:`gait_pattern` at its phase (leading leg phase t / 2T,
    the other 0.5 + t / 2T); pelvis_tx = v t; pelvis_tz puts the lowest contact point on the
    ground; every other DOF 0. qdot, qddot by central differences of q(t). Contact forces: the
    body weight shared between the feet by the schedule (linear hand-over during double
    support), evenly among each foot's loaded points, vertical. tau = ID(q, qdot, qddot) -
    sum_p J_p^T f_p on the actuated DOF, clipped to the torque bounds.
    """
    sk, contact, problem = pred.skeleton, pred.contact, pred.problem
    names = sk.dof_names
    T, v = pred.step_time, pred.speed
    lead = pred.config.leading
    idx = {n: i for i, n in enumerate(names)}
    tz = idx.get("pelvis_tz")
    b = problem.bounds

    def q_at(times: np.ndarray) -> np.ndarray:
        q = np.zeros((sk.nq, times.size))
        for side in SIDES:
            phase = (0.0 if side == lead else 0.5) + times / (2 * T)
            for joint, angle in gait_pattern(phase).items():
                if f"{side}_{joint}" in idx:
                    q[idx[f"{side}_{joint}"]] = angle
        q[idx["pelvis_tx"]] = v * times
        q = np.clip(q, b.q_lower[:, None], b.q_upper[:, None])
        if tz is not None:
            x = np.asarray(contact.positions.map(times.size)(q))  # (3, P*M)
            zmin = x[2].reshape(times.size, -1).min(axis=1)
            q[tz] -= zmin
        return q

    body_weight = sk.body_weight
    ds = 2 * pred.gait_schedule.double_support  # fraction of the step

    def provider(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(times, dtype=float)
        h = 1e-4 * T
        q, qp, qm = q_at(times), q_at(times + h), q_at(times - h)
        qd = (qp - qm) / (2 * h)
        qdd = (qp - 2 * q + qm) / h**2
        qd = np.clip(qd, b.v_lower[:, None], b.v_upper[:, None])
        qdd = np.clip(qdd, b.a_lower[:, None], b.a_upper[:, None])
        M = times.size
        loaded = contact.loaded(M)
        s = times / T
        share = {lead: np.clip(s / ds, 0.0, 1.0)}
        if pred.is_stride:  # the second step hands the weight back
            share[lead] = np.where(s < 1.0, share[lead], 1.0 - np.clip((s - 1.0) / ds, 0, 1))
        share[[x for x in SIDES if x != lead][0]] = 1.0 - share[lead]
        F = np.zeros((contact.n_controls, M))
        for side in SIDES:
            ids = contact.group_indices(side)
            n_on = loaded[ids].sum(axis=0)
            for i in ids:
                F[3 * i + 2] = np.where(loaded[i], share[side] * body_weight
                                        / np.maximum(n_on, 1), 0.0)
        return complete_guess(pred, q, qd, qdd, F)

    return provider


def complete_guess(pred: WalkPrediction, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                   F: np.ndarray) -> dict[str, np.ndarray]:
    """Clip a motion to the bounds and add tau = ID(q, v, a) - tau_pass - sum_p J_p^T f_p.

    The torques are clipped to their bounds; tau_pass are the passive joint moments when the
    walk has them, so the guess's torques are the active ones the NLP solves for.
    """
    problem, contact = pred.problem, pred.contact
    b = problem.bounds
    M = q.shape[1]
    q = np.clip(q, b.q_lower[:, None], b.q_upper[:, None])
    v = np.clip(v, b.v_lower[:, None], b.v_upper[:, None])
    a = np.clip(a, b.a_lower[:, None], b.a_upper[:, None])
    tau_id = np.asarray(problem.dynamics.map(M)(q, v, a))
    Q = np.asarray(contact.generalized.map(M)(q, F))
    if pred.passive is not None:
        Q = Q + pred.passive.moments(q, v)
    tau = np.clip((tau_id - Q)[problem.actuated], b.tau_lower[:, None], b.tau_upper[:, None])
    return {"q": q, "v": v, "a": a, "tau": tau, contact.name: F}


#: Spine levels of human55, lowest first (the sagittal model bends at the first one only).
SPINE_FLEXION = ("l5s1_flexion", "l3l4_flexion", "t12l1_flexion", "t6t7_flexion")


def _share_spine(names: list[str], other: list[str],
                 rows: list[tuple[int, int, float]]) -> list[tuple[int, int, float]]:
    """(target, source, weight) rows with the source's one trunk joint shared among levels.

    The sagittal model's single lumbar joint stands for every spine level of human55: each
    level takes an equal share of its angle, so the trunk leans as much and no level is
    pushed to its own narrower range (where its passive moment would be far from the
    sagittal model's).
    """
    levels = [n for n in SPINE_FLEXION if n in names]
    if len(levels) < 2 or levels[0] not in other or any(n in other for n in levels[1:]):
        return rows
    k = other.index(levels[0])
    keep = [r for r in rows if names[r[0]] not in levels]
    return keep + [(names.index(n), k, 1.0 / len(levels)) for n in levels]


def guess_from(pred: WalkPrediction, other: Solution):  # noqa: ANN201 - a GuessProvider
    """A guess for ``pred`` from another model's solution: DOF and contact points by name.

    DOF the other model lacks are 0 (the arms hanging), and a trunk that bends at one joint
    there (the sagittal model's ``l5s1_flexion``) bends equally at this model's spine
    levels. The toe joints of a model whose foot is rigid (the sagittal stage) are bent so
    that the toe tip does not go below the metatarsals (:func:`settle_toes`), with speeds
    and accelerations from central differences in time. Forces of points the other model
    lacks are 0; tau by inverse dynamics of this model (:func:`complete_guess`).
    """
    names = pred.skeleton.dof_names
    rows = [(i, other.dof_names.index(n), 1.0) for i, n in enumerate(names)
            if n in other.dof_names]
    rows = _share_spine(names, other.dof_names, rows)
    other_frames = list(other.summary.get("contact_frames", []))
    frames = [p.frame for p in pred.contact.points]
    toes = [side for side in SIDES if f"{side}_toe_flexion" in names
            and f"{side}_toe_flexion" not in other.dof_names
            and f"{side}_toe" in frames]
    T = float(other.t[-1])

    def q_at(times: np.ndarray) -> tuple[np.ndarray, ...]:
        s = other.sample(np.clip(times, 0.0, T))
        q, v, a = (np.zeros((len(names), len(times))) for _ in range(3))
        for i, k, w in rows:
            q[i], v[i], a[i] = w * s["q"][k], w * s["v"][k], w * s["a"][k]
        return settle_toes(pred, q, toes), v, a, s

    def provider(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(times, dtype=float)
        M = len(times)
        q, v, a, s = q_at(times)
        if toes:
            # Differences over the spacing of the points: the toe angle has a kink where the
            # tip reaches the metatarsals, and a tiny step would turn it into a spike of
            # acceleration.
            h = float(np.min(np.diff(times))) if M > 1 else 0.01 * T
            qp, qm = q_at(times + h)[0], q_at(times - h)[0]
            for side in toes:
                i = names.index(f"{side}_toe_flexion")
                v[i] = (qp[i] - qm[i]) / (2 * h)
                a[i] = (qp[i] - 2 * q[i] + qm[i]) / h**2
        F = np.zeros((pred.contact.n_controls, M))
        u = s.get(pred.contact.name)
        if u is not None:
            for i, f in enumerate(frames):
                if f in other_frames:
                    j = other_frames.index(f)
                    F[3 * i:3 * i + 3] = u[3 * j:3 * j + 3]
        return complete_guess(pred, q, v, a, F)

    return provider


def settle_toes(pred: WalkPrediction, q: np.ndarray, sides: list[str]) -> np.ndarray:
    """Bend each named foot's toe joint so that the toe tip is not below the metatarsals.

    The rigid foot of the sagittal stage rolls over the metatarsal heads; with the toe joint
    straight, the toe tip would then dig into the ground. Where the toe tip (frame
    ``<side>_toe``) is lower than the lower metatarsal point, the toe angle (dorsiflexion,
    rad) is the one at which both are at the same height, found by bisection within the
    joint's range; elsewhere it is 0. The angle is continuous in time: at the switch the
    two heights are equal with the joint straight.
    """
    if not sides:
        return q
    q = q.copy()
    names = pred.skeleton.dof_names
    frames = [p.frame for p in pred.contact.points]
    b = pred.problem.bounds
    M = q.shape[1]
    for side in sides:
        i = names.index(f"{side}_toe_flexion")
        tip = frames.index(f"{side}_toe")
        mets = [frames.index(f) for f in (f"{side}_met1", f"{side}_met5") if f in frames]

        def gap(angle: np.ndarray, i: int = i, tip: int = tip,
                mets: list[int] = mets) -> np.ndarray:
            qq = q.copy()
            qq[i] = angle
            x = pred.contact.positions_at(qq)[2]  # (M, P)
            return x[:, tip] - (x[:, mets].min(axis=1) if mets else 0.0)

        q[i] = 0.0
        low = gap(np.zeros(M)) < 0.0
        if not low.any() or b.q_upper[i] <= 0.0:
            continue
        lo, hi = np.zeros(M), np.full(M, b.q_upper[i])
        for _ in range(40):  # dorsiflexion raises the tip relative to the metatarsals
            mid = 0.5 * (lo + hi)
            below = gap(mid) < 0.0
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        q[i] = np.where(low, 0.5 * (lo + hi), 0.0)
    return q


def place_stairs(pred: WalkPrediction, provider) -> None:  # noqa: ANN001 - a GuessProvider
    """Put a stair's nosings where the guess puts the feet: the leading foot, flat on the
    ground (at 15 % of the step), in the middle of the first tread, the trailing foot in the
    middle of the floor before it, the trailing foot's next heel strike on the second tread.
    Other grounds are left as they are."""
    from predyn.task.contact import Stairs

    g = pred.contact.ground
    if not isinstance(g, Stairs):
        return
    times = np.linspace(0.0, pred.step_time, 21)  # a grid the provider's schedule knows
    x = pred.contact.positions_at(provider(times)["q"])  # (3, 21, P)
    ids = pred.contact.group_indices(pred.config.leading)
    # the middle of the foot's extent over the first half of the step (heel strike to
    # foot flat and beyond: the heel's and the forefoot's positions while they stand)
    xs = x[0, :11][:, ids]
    centre = 0.5 * float(xs.min() + xs.max())
    pred.contact.ground = Stairs(g.rise, g.going, g.count, start=centre - g.going / 2,
                                 level=g.level, edge=g.edge)


def on_ground(pred: WalkPrediction, provider):  # noqa: ANN001, ANN201 - a GuessProvider
    """The guess lifted onto the walk's ground: at every time, pelvis_tz moves by the mean
    gap h(x_p, y_p) - z_p of the loaded points (on flat ground the guess as it is)."""
    from predyn.task.contact import FlatGround

    contact = pred.contact
    names = pred.skeleton.dof_names
    if isinstance(contact.ground, FlatGround) or "pelvis_tz" not in names:
        return provider
    tz = names.index("pelvis_tz")

    def lifted(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(times, dtype=float)
        g = dict(provider(times))
        q = np.array(g["q"], dtype=float)
        loaded = contact.schedule.loaded_at_fractions(
            [p.frame for p in contact.points], times / pred.horizon_time)  # (P, M)
        x = contact.positions_at(q)  # (3, M, P)
        gap = contact.ground.height(x[0], x[1]) - x[2]  # (M, P)
        on = loaded.T.astype(float)
        n = np.maximum(on.sum(axis=1), 1.0)
        lift = np.where(on.sum(axis=1) > 0, (gap * on).sum(axis=1) / n, np.nan)
        # times with no loaded point (none in a walk) take their neighbours' lift
        ok = np.isfinite(lift)
        lift = np.interp(times, times[ok], lift[ok]) if ok.any() else np.zeros_like(times)
        q[tz] += lift
        g["q"] = q
        # the lift's rate enters the pelvis velocity: central differences of it
        if times.size > 2:
            g["v"] = np.array(g["v"], dtype=float)
            g["v"][tz] += np.gradient(lift, times)
        return g

    return lifted
