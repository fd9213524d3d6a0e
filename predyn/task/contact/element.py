r"""Point contacts with the ground under an explicit contact schedule.

Why a schedule. Smooth contact models (PredSim, Moco) let the optimizer discover when a point
touches the ground, at the price of stiff penalty forces, tiny time steps and hundreds of
IPOPT iterations from a tracking guess. Here *when* each point carries load is available
information (a :class:`~predyn.task.contact.schedule.ContactSchedule`); what stays unknown is
the motion, the joint torques and every contact force. With the schedule each constraint is
smooth and of fixed structure, which is what IPOPT handles robustly. The element knows
nothing of feet or gaits: points, the groups (rigid bodies) they belong to, a schedule, a
ground (:mod:`predyn.task.contact.ground`).

Unknowns. One 3-D force per contact point p in the ground's contact frame R = (t_1, t_2, n),
``f_p = (f_t1, f_t2, f_n)`` (N; on flat ground the world's x, y, z), at every collocation
point. The generalized force on the skeleton is

    Q(q, f) = sum_p J_p(q)^T R f_p        (N m or N; J_p = d x_p / d q, 3 x nv),

with ``x_p(q)`` the world position of the point's frame from the public kinematics
(:func:`predyn.dynamics.kinematics.frame_positions`; q is a plain vector: nq == nv).

Per collocation point j and point p, with ``loaded[p, j]`` from the schedule and h the
ground's height (``envelope`` its smooth upper bound for unloaded points):

* loaded:   z_p(q_j) = h(x_p, y_p)              (on the ground, m)
            x_p(q_j), y_p(q_j) = anchor_p       (no slip: an unknown anchor per loaded run, m)
            f_n >= 0,  |f_t1| <= mu f_n,  |f_t2| <= mu f_n   (linearized friction pyramid)
* unloaded: f_p = 0 (bounds), z_p(q_j) >= envelope(x_p, y_p)   (no penetration)
* clearance window of p, while no point of its group is loaded:
            z_p(q_j) >= envelope(x_p, y_p) + clearance.
* separation (optional), for every point a of one group and b of another (legs cannot pass
  through each other): ``lateral``: y_a(q_j) - y_b(q_j) >= d; ``distance``:
  |p_a(q_j) - p_b(q_j)| >= d.

Everything is imposed on positions, nothing on velocities: position *and* velocity equalities
on the same coordinates at every collocation point over-constrain a collocation of a curved
constraint manifold (Posa et al. 2016) and leave IPOPT with a residual it cannot remove. The
points of one group are rigidly linked, so several loaded points give linearly dependent rows
(a flat rigid foot has 6 DOF, its three points give 9 rows); only a linearly independent
subset is imposed, ground-normal rows first, chosen once per loaded set from the Jacobians at
the guess's pose where that set is first loaded (the stance pose). The dropped rows then hold
by rigidity.

End conditions. When a cyclic condition elsewhere ties the last point to the first (a
mirrored step: ``end_map`` the twins; a periodic stride: the identity), the last point is
loaded as its image at the first, and its ground-normal rows (stance, no penetration,
clearance, separation, friction) repeat the first point's: they are left out, since repeated
rows make the constraint Jacobian rank deficient (IPOPT: "error in step computation").
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import casadi as ca
import numpy as np

from predyn.dynamics.kinematics import frame_positions
from predyn.skeleton import Skeleton, twin_name
from predyn.task.contact.ground import FlatGround, Ground
from predyn.task.contact.schedule import ContactSchedule
from predyn.task.forces import ForceElement

if TYPE_CHECKING:
    from predyn.transcription.base import SymbolicTrajectory

#: Scale of the ground-distance rows (m).
POSITION_SCALE = 0.05


# -- kinematics -----------------------------------------------------------------------------
def point_positions(model: object, frames: Sequence[str]) -> ca.Function:
    """``Function(q) -> x`` (3 x P, m): world positions of the named frames' origins, from
    the public kinematics (:func:`~predyn.dynamics.kinematics.frame_positions`)."""
    for name in frames:
        if not model.existFrame(name):
            raise ValueError(f"model has no frame {name!r}")
    return frame_positions(model, list(frames))


def independent_rows(J: np.ndarray, tol: float = 1e-8,
                     classes: Sequence[Sequence[int]] | None = None) -> list[int]:
    """Indices (ascending) of a maximal linearly independent subset of the rows of J.

    ``classes`` (default: all rows, one class): index groups taken in turn, each completing
    the subset as far as its rows can. Within a class the rows are pivoted (Businger and
    Golub's column pivoting, on the rows): the next row kept is the one with the largest
    component orthogonal to the rows kept before, until none exceeds ``tol`` times J's
    largest entry. Of several subsets that span the same rows this keeps one whose smallest
    singular value is large, so the rows stay independent away from the pose J was taken at.
    Taking rows in their order instead kept, on a flat foot, the heel's and the first
    metatarsal's fore-aft rows, which fix the foot's yaw only through the 3 cm between them
    sideways: at iterates of a 55-DOF walk their least singular value fell to 3e-3 (0.05 for
    the pivoted set) and IPOPT's multipliers on them grew to 3e8 (docs/walking.md, Speed).
    """
    n = J.shape[0]
    if classes is None:
        classes = [range(n)]
    scale = max(1.0, float(np.max(np.abs(J)))) if J.size else 1.0
    chosen: list[int] = []
    basis = np.zeros((0, J.shape[1]))
    for cls in classes:
        left = [int(i) for i in cls]
        while left:
            residual = J[left] - (J[left] @ basis.T) @ basis
            norms = np.linalg.norm(residual, axis=1)
            k = int(np.argmax(norms))
            if norms[k] <= tol * scale:
                break
            chosen.append(left.pop(k))
            basis = np.vstack([basis, residual[k] / norms[k]])
    return sorted(chosen)


@dataclass(frozen=True)
class ContactPoint:
    """A contact point: its frame and its group (the rigid body it is on, e.g. a foot)."""

    frame: str
    group: str


#: the kinds of :class:`Separation`
SEPARATION_KINDS = ("lateral", "distance", "horizontal")


@dataclass(frozen=True)
class Separation:
    """Groups ``left`` and ``right`` kept apart at every collocation point, by ``distance``
    (m) between every point of one and every point of the other: to the +y side
    (``kind="lateral"``), in space (``"distance"``: the points' Euclidean distance, so
    feet far apart fore-aft, as in double support, need no lateral gap), or in the ground's
    plane (``"horizontal"``: their distance with the height along the ground's normal left
    out, so a lifted foot cannot pass over the other either; PredSim's segment-distance
    constraints are of this kind, D'Hondt et al. 2024)."""

    left: str
    right: str
    distance: float
    kind: Literal["lateral", "distance", "horizontal"] = "lateral"

    def __post_init__(self) -> None:
        if self.kind not in SEPARATION_KINDS:
            raise ValueError(f"Separation kind: expected one of {SEPARATION_KINDS}, got "
                             f"{self.kind!r}")


# -- the force element ----------------------------------------------------------------------
class PointContact(ForceElement):
    """Point contact forces under a contact schedule (see the module docstring).

    Args:
        skeleton: the model (its frames must include every point's frame).
        points: the contact points.
        schedule: when each point's frame is loaded, and its clearance windows.
        ground: the surface (flat floor at z = 0 by default).
        mu: friction coefficient (shoe on floor ~ 0.8).
        clearance: least height (m) above the ground inside a point's clearance windows.
        max_force: bound on each normal point force (N; default 3 body weights).
        end: ``"free"``, ``"mirror"`` (the end is the mirror image of the start: each point
            ends as its left-right twin began) or ``"periodic"`` (each point ends as it began).
        separation: groups kept apart sideways (ignored on a planar model).
    """

    name = "contact"

    def __init__(self, skeleton: Skeleton, points: Sequence[ContactPoint],
                 schedule: ContactSchedule, ground: Ground | None = None, mu: float = 0.8,
                 clearance: float = 0.0, max_force: float | None = None, end: str = "free",
                 separation: Separation | None = None):
        if end not in ("free", "mirror", "periodic"):
            raise ValueError(f"end must be 'free', 'mirror' or 'periodic', got {end!r}")
        self.skeleton = skeleton
        self.points = list(points)
        self.schedule = schedule
        self.ground = ground if ground is not None else FlatGround()
        self.R = np.asarray(self.ground.frame, float)
        self._flat = np.allclose(self.R, np.eye(3))
        self.mu = float(mu)
        self.clearance = float(clearance)
        self.end = end
        self.separation = separation
        self.weight = skeleton.body_weight
        self.max_force = float(max_force) if max_force else 3.0 * self.weight
        model = skeleton.model
        frames = [p.frame for p in self.points]
        self.positions = point_positions(model, frames)
        q = ca.SX.sym("q", model.nq)
        v = ca.SX.sym("v", model.nv)
        f = ca.SX.sym("f", 3 * len(self.points))
        x = ca.vec(self.positions(q))
        J = ca.jacobian(x, q)
        self.velocities = ca.Function("point_velocities", [q, v],
                                      [ca.reshape(ca.mtimes(J, v), 3, len(self.points))],
                                      ["q", "v"], ["xdot"])
        f_world = f if self._flat else ca.mtimes(ca.DM(np.kron(np.eye(len(self.points)),
                                                               self.R)), f)
        self.generalized = ca.Function("contact_generalized_force", [q, f],
                                       [ca.mtimes(J.T, f_world)], ["q", "f"], ["Q"])
        self._jacobian = ca.Function("contact_jacobian", [q], [J])
        # Rows that vanish identically (a planar model cannot move a point sideways) are the
        # same at every pose: found at the neutral one.
        J_neutral = np.asarray(self._jacobian(np.zeros(model.nq)))
        self._moves = np.linalg.norm(J_neutral, axis=1) > 1e-9
        #: True for a point whose lateral force can act (False on a planar model: f_t2 = 0).
        self.lateral_free = self._moves[1::3].copy()

    # -- groups, twins, schedule -----------------------------------------------------------
    def groups(self) -> list[str]:
        return sorted({p.group for p in self.points})

    def group_indices(self, group: str) -> list[int]:
        return [i for i, p in enumerate(self.points) if p.group == group]

    def twin_indices(self) -> list[int]:
        """For each point the index of its left-right twin (``left_*`` <-> ``right_*``).

        The one place where contact-point twins are made; raises ValueError when a point's
        twin is not a point of the element.
        """
        frames = [p.frame for p in self.points]
        out = []
        for f in frames:
            if twin_name(f) not in frames:
                raise ValueError(f"contact point {f!r} has no twin {twin_name(f)!r}")
            out.append(frames.index(twin_name(f)))
        return out

    def end_map(self) -> list[int] | None:
        """Point i at the end is point ``end_map[i]`` at the start (None: a free end)."""
        if self.end == "mirror":
            return self.twin_indices()
        if self.end == "periodic":
            return list(range(len(self.points)))
        return None

    def loaded(self, n_points: int) -> np.ndarray:
        """(P, n_points) bool from the schedule; under a cyclic end the last point is loaded
        as its image at the first, so that the cyclic forces agree with the bounds."""
        out = self.schedule.loaded_at([p.frame for p in self.points], n_points)
        ends = self.end_map()
        if ends is not None:
            out[:, -1] = out[ends, 0]
        return out

    def cyclic_rows(self, n_points: int) -> np.ndarray:
        """(n_controls,) bool: force components free at the last point (loaded there, and
        lateral only where a lateral force can act), those a cyclic condition ties."""
        on = self.loaded(n_points)[:, -1]
        free = np.repeat(on, 3)
        free[1::3] &= self.lateral_free
        return free

    def mirror_matrix(self) -> np.ndarray:
        """(n_controls, n_controls) P with mirror(u) = P u: the twin's force, f_t2 (the
        lateral component) sign flipped. The ground frames used here are mirror symmetric
        (t_2 = e_y), so the mirror acts on local components as on world ones."""
        n = self.n_controls
        P = np.zeros((n, n))
        for i, k in enumerate(self.twin_indices()):
            for c, sign in enumerate((1.0, -1.0, 1.0)):
                P[3 * i + c, 3 * k + c] = sign
        return P

    # -- ForceElement ----------------------------------------------------------------------
    @property
    def n_controls(self) -> int:
        return 3 * len(self.points)

    def control_names(self) -> list[str]:
        return [f"{p.frame}_f{c}" for p in self.points for c in "xyz"]

    def control_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        F = self.max_force
        lo, hi = [], []
        for i in range(len(self.points)):
            fy = self.mu * F if self.lateral_free[i] else 0.0
            lo += [-self.mu * F, -fy, 0.0]
            hi += [self.mu * F, fy, F]
        return np.array(lo), np.array(hi)

    def control_bounds_at(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = super().control_bounds_at(times)
        on = np.repeat(self.loaded(len(times)), 3, axis=0)
        return np.where(on, lo, 0.0), np.where(on, hi, 0.0)

    def control_scale(self) -> np.ndarray:
        return np.tile([0.2 * self.weight, 0.2 * self.weight, self.weight], len(self.points))

    def generalized_force(self, traj: SymbolicTrajectory, u: ca.MX) -> ca.MX:
        return self.generalized.map(traj.n_points)(traj.q, u)

    def _above(self, x: ca.MX, col: int, surface: str = "envelope") -> ca.MX:
        """z_p - h(x_p, y_p) of position column ``col`` (m)."""
        height = getattr(self.ground, surface)
        if isinstance(self.ground, FlatGround):
            h = self.ground.level
            return x[2, col] if h == 0.0 else x[2, col] - h
        return x[2, col] - height(x[0, col], x[1, col])

    def impose(self, traj: SymbolicTrajectory, u: ca.MX) -> None:
        M = traj.n_points
        P = len(self.points)
        loaded = self.loaded(M)
        ends = self.end_map()
        q_guess = np.asarray(traj.guess["q"], float)
        x = self.positions.map(M)(traj.q)  # (3, P*M): column j*P + i
        x_guess = self.positions_at(q_guess)  # (3, M, P)

        # One unknown anchor (x, y) per loaded run of each point: where it stands.
        anchor: dict[tuple[int, int], ca.MX] = {}
        anchor_guess: dict[tuple[int, int], np.ndarray] = {}
        run_of = np.full((P, M), -1)
        for i in range(P):
            idx = np.flatnonzero(loaded[i])
            for r, run in enumerate(np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)):
                if run.size == 0:
                    continue
                run_of[i, run] = r
                g = x_guess[:2, run, i].mean(axis=1)
                anchor_guess[i, r] = g
                # on a stair, the point stays on the tread it stands on in the guess
                lo, hi = self.ground.tread(float(g[0]))
                lower, upper = np.array([lo, -np.inf]), np.array([hi, np.inf])
                g = np.clip(g, lower, upper)
                # a coordinate the point cannot move along (sideways, on a planar model)
                # enters no row: fixed, so that it is no direction of zero curvature, which
                # makes the KKT matrix singular and IPOPT perturb its Hessian every iteration
                still = ~self._moves[3 * i:3 * i + 2]
                lower[still] = upper[still] = g[still]
                anchor[i, r] = traj.add_variable(f"anchor_{self.points[i].frame}_{r}", 2,
                                                 lower=lower, upper=upper, guess=g, scale=1.0)

        clearance = self.schedule.clearance_at([p.frame for p in self.points], M)
        lift, clear = [], []
        for group in self.groups():
            idx = self.group_indices(group)
            for j in range(M):
                if ends is not None and j == M - 1:
                    continue  # (the last point is loaded as its image at the first)
                on = any(loaded[i, j] for i in idx)
                for i in idx:
                    if not loaded[i, j]:
                        if not on and clearance[i, j] and self.clearance > 0:
                            clear.append(self._above(x, j * P + i))
                        else:
                            lift.append(self._above(x, j * P + i))
        stand = []
        for j, i, c, _ in self.stance_rows(loaded, q_guess):
            run = int(run_of[i, j])
            if c == 2:
                # the surface under the run's anchor: one tread for the whole run
                stand.append(self._stance_height(x, j * P + i, anchor_guess[i, run]))
            else:
                stand.append(x[c, j * P + i] - anchor[i, run][c])
        if stand:
            traj.add_constraint("contact_stance", ca.vertcat(*stand) / POSITION_SCALE,
                                lower=0.0, upper=0.0)
        if lift:
            traj.add_constraint("contact_no_penetration", ca.vertcat(*lift) / POSITION_SCALE,
                                lower=0.0, upper=np.inf)
        if clear:
            traj.add_constraint("swing_clearance", ca.vertcat(*clear) / POSITION_SCALE,
                                lower=self.clearance / POSITION_SCALE, upper=np.inf)
        self._impose_separation(traj, x, M, P)
        # Friction pyramid at loaded points: mu f_n -+ f_t1 >= 0, mu f_n -+ f_t2 >= 0. Not at
        # points whose force is the mean of its neighbours' (the pyramid is a convex cone, so
        # it holds there already; the repeated rows would be dependent when active).
        implied = traj.interpolated(self.name)
        rows = []
        if ends is not None:  # the last point's forces are the image of the first's
            implied[:, -1] = True
        for i in range(P):
            js = np.flatnonzero(loaded[i] & ~implied[3 * i + 2]).tolist()
            if not js:
                continue
            fx, fy, fz = u[3 * i, js], u[3 * i + 1, js], u[3 * i + 2, js]
            rows += [self.mu * fz - fx, self.mu * fz + fx]
            if self.lateral_free[i]:
                rows += [self.mu * fz - fy, self.mu * fz + fy]
        if rows:
            traj.add_constraint("friction_cone", ca.horzcat(*rows) / self.weight,
                                lower=0.0, upper=np.inf)

    def stance_rows(self, loaded: np.ndarray,
                    q_guess: np.ndarray) -> list[tuple[int, int, int, bool]]:
        """The stance rows :meth:`impose` writes, in its order: (collocation point j, contact
        point i, axis c: 0/1 horizontal, 2 normal, once), for the (P, M) ``loaded`` pattern
        and the guess's (nq, M) poses ``q_guess``.

        Per loaded set the independent rows of :meth:`loaded_set_rows`, chosen at the pose
        where the set is first loaded, those the set loaded just before imposed first. A
        horizontal row dropped as dependent during part of a run still has to meet the
        run's anchor: imposed once (``once``), at the first point of each such part
        (independent there because of its anchor), it ties the point to the anchor for the
        whole part. Under a cyclic end the last point's normal rows repeat the first's and
        are left out.
        """
        P, M = loaded.shape
        last = M - 1 if self.end_map() is not None else None
        rows: list[tuple[int, int, int, bool]] = []
        selected = np.zeros((P, 2, M), dtype=bool)
        for group in self.groups():
            idx = self.group_indices(group)
            cache: dict[tuple, list[tuple[int, int]]] = {}
            kept: tuple[tuple[int, int], ...] = ()  # the rows of the set loaded just before
            for j in range(M):
                on = tuple(i for i in idx if loaded[i, j])
                if not on:
                    kept = ()
                    continue
                # a horizontal row the set before imposed stays, where it still can: a row
                # dropped when the set changes would be tied to its anchor once more, and
                # that row all but repeats the rows that keep the rest of the foot still
                prefer = tuple((i, c) for i, c in kept if c != 2 and i in on)
                if (on, prefer) not in cache:
                    cache[on, prefer] = self.loaded_set_rows(on, q_guess[:, j], prefer)
                kept = tuple(cache[on, prefer])
                for i, c in kept:
                    if c == 2 and j == last:
                        continue
                    rows.append((j, i, c, False))
                    if c != 2:
                        selected[i, c, j] = True
        for i in range(P):
            for c in (0, 1):
                if not self._moves[3 * i + c]:
                    continue
                gap = loaded[i] & ~selected[i, c]
                starts = np.flatnonzero(gap & ~np.concatenate([[False], gap[:-1]]))
                rows += [(int(j), i, c, True) for j in starts]
        return rows

    def _stance_height(self, x: ca.MX, col: int, anchor_guess: np.ndarray) -> ca.MX:
        """z_p - h of a loaded point (m), h the ground's stance height for a run whose anchor
        the guess puts at ``anchor_guess`` (:meth:`Ground.stance_height`)."""
        if isinstance(self.ground, FlatGround):
            return self._above(x, col, "height")
        return x[2, col] - self.ground.stance_height(x[0, col], x[1, col], anchor_guess)

    def separates(self) -> bool:
        """Whether the element imposes separation rows: a separation of positive distance
        between two groups with points, every one of which can move sideways (not on a
        planar model)."""
        sep = self.separation
        if sep is None or sep.distance <= 0:
            return False
        left, right = self.group_indices(sep.left), self.group_indices(sep.right)
        return bool(left and right
                    and all(self.lateral_free[i] for i in left + right))

    def separation_margin(self, q: np.ndarray) -> float:
        """The least margin (m) of the separation rows at the M columns of ``q`` (the
        collocation points): min over the rows' pairs of y_a - y_b - d (``lateral``),
        |p_a - p_b| - d (``distance``; ``horizontal``: in the ground's plane); +inf when the
        element imposes none. >= 0: every row holds."""
        if not self.separates():
            return float("inf")
        x = self.positions_at(np.asarray(q, float))  # (3, M, P)
        M, P = x.shape[1], x.shape[2]
        a, b = self._separation_pairs(M, P)
        flat = x.reshape(3, M * P)  # (column j P + i: point i at collocation point j)
        values = np.asarray(self._separation_rows(ca.DM(flat[:, a] - flat[:, b])), float)
        least, d = float(values.min()), self.separation.distance
        return least - d if self.separation.kind == "lateral" else float(np.sqrt(least)) - d

    def without_separation(self) -> PointContact:
        """This element without its separation rows (the same unknowns and other rows)."""
        relaxed = copy.copy(self)
        relaxed.separation = None
        return relaxed

    def _impose_separation(self, traj: SymbolicTrajectory, x: ca.MX, M: int, P: int) -> None:
        """y_a - y_b >= d (``lateral``), |p_a - p_b|^2 >= d^2 (``distance``) or that in
        the ground's plane (``horizontal``) for every pair of points a, b of the separated
        groups (:meth:`_separation_pairs`, :meth:`_separation_rows`), scaled by
        POSITION_SCALE (or its square)."""
        if not self.separates():
            return
        a, b = self._separation_pairs(M, P)
        rows = self._separation_rows(x[:, a] - x[:, b]).T
        scale = POSITION_SCALE if self.separation.kind == "lateral" else POSITION_SCALE**2
        traj.add_constraint("foot_distance", rows / scale,
                            lower=self._separation_bound() / scale, upper=np.inf)

    def _separation_pairs(self, M: int, P: int) -> tuple[list[int], list[int]]:
        """The columns (j P + i: point i at collocation point j) of the two points of every
        separation row, in the rows' order: each collocation point, each left point, each
        right point. Under a cyclic end the last point's rows repeat the first's (the image
        of a pair is a pair), so they are left out."""
        sep = self.separation
        left, right = self.group_indices(sep.left), self.group_indices(sep.right)
        last = M - 1 if self.end_map() is not None else M
        pairs = [(j * P + i, j * P + k) for j in range(last) for i in left for k in right]
        return [p for p, _ in pairs], [p for _, p in pairs]

    def _separation_rows(self, D: ca.MX | ca.DM) -> ca.MX | ca.DM:
        """The rows' values (1, n) for the pairs' differences D = p_a - p_b (3, n): y_a - y_b
        (m, ``lateral``) or the squared distance (m^2), in space (``distance``) or in the
        ground's plane, its normal left out (``horizontal``). One statement of the rows for
        the NLP (MX) and for :meth:`separation_margin` (numbers)."""
        kind = self.separation.kind
        if kind == "lateral":
            return D[1, :]
        if kind == "horizontal":
            D = ca.mtimes(ca.DM(self.R[:, :2].T), D)
        return ca.sum1(D * D)

    def _separation_bound(self) -> float:
        """The rows' lower bound: d (m, ``lateral``) or d^2 (m^2, the squared kinds)."""
        d = self.separation.distance
        return d if self.separation.kind == "lateral" else d * d

    def loaded_set_rows(self, on: tuple[int, ...], q: np.ndarray,
                        prefer: tuple[tuple[int, int], ...] = ()) -> list[tuple[int, int]]:
        """Independent stance rows (point, axis 0/1/2) of a loaded set: normal rows first.

        Chosen on the rows' Jacobians at the stance pose q (the guess where the set is first
        loaded, :meth:`stance_jacobian`): every independent normal row, then the horizontal
        rows of ``prefer`` (those the set loaded before imposed), then the other horizontal
        rows, each class pivoted for the best-conditioned set (:func:`independent_rows`).
        """
        cand = [(i, 2) for i in on] + [(i, c) for i in on for c in (0, 1)]
        normal = list(range(len(on)))
        first = [k for k in range(len(on), len(cand)) if cand[k] in prefer]
        rest = [k for k in range(len(on), len(cand)) if cand[k] not in prefer]
        return [cand[k] for k in independent_rows(self.stance_jacobian(cand, q),
                                                   classes=[normal, first, rest])]

    def stance_jacobian(self, rows: Sequence[tuple[int, int]], q: np.ndarray) -> np.ndarray:
        """d(row)/dq at the pose q (nq,) of stance rows (point i, axis c: 0/1 horizontal, 2
        normal), one per line (m per unit of q). A normal row is d(z - h)/dq, with the loaded
        surface's slope (dh/dx, dh/dy) = (-n_x / n_z, -n_y / n_z) from its one normal n."""
        J = np.asarray(self._jacobian(q))
        n = self.R[:, 2]
        slope = (-n[0] / n[2], -n[1] / n[2])
        return np.array([J[3 * i + c] if c != 2 else
                         J[3 * i + 2] - slope[0] * J[3 * i] - slope[1] * J[3 * i + 1]
                         for i, c in rows])

    # -- numeric views ---------------------------------------------------------------------
    def positions_at(self, q: np.ndarray) -> np.ndarray:
        """(3, M, P) world positions (m) of the points at the M columns of q."""
        M, P = q.shape[1], len(self.points)
        x = np.asarray(self.positions.map(M)(q))  # column j*P + i
        return x.reshape(3, P, M, order="F").transpose(0, 2, 1)

    def velocities_at(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(3, M, P) world velocities (m/s) of the points."""
        M, P = q.shape[1], len(self.points)
        x = np.asarray(self.velocities.map(M)(q, v))
        return x.reshape(3, P, M, order="F").transpose(0, 2, 1)

    def world_forces(self, u: np.ndarray) -> np.ndarray:
        """(3, M, P) point forces in the world frame (N) from the unknowns (3P, M)."""
        P = len(self.points)
        f = np.asarray(u).reshape(P, 3, -1).transpose(1, 2, 0)  # (3, M, P) local
        return np.einsum("ab,bmp->amp", self.R, f)

    def group_wrench(self, q: np.ndarray, u: np.ndarray) -> dict[str, dict[str, np.ndarray]]:
        """Per group: ``grf`` (3, M) total force (N, world) and ``cop`` (3, M) centre of pressure.

        cop = sum_p x_p f_n,p / sum_p f_n,p (m, world; on the ground); NaN while the group
        carries less than 1 N.
        """
        P = len(self.points)
        x = self.positions_at(q)  # (3, M, P)
        f = self.world_forces(u)
        fn = np.asarray(u).reshape(P, 3, -1)[:, 2, :].T  # (M, P) normal forces
        out = {}
        for group in self.groups():
            idx = self.group_indices(group)
            grf = f[:, :, idx].sum(axis=2)
            fz = fn[:, idx]
            tot = fz.sum(axis=1)
            with np.errstate(invalid="ignore", divide="ignore"):
                cop = np.einsum("cmp,mp->cm", x[:, :, idx], fz) / tot
            cop[:, tot < 1.0] = np.nan
            out[group] = {"grf": grf, "cop": cop, "points": x[:, :, idx], "fz": fz.T}
        return out
