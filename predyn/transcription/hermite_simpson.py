r"""Hermite-Simpson collocation of the second-order equations of motion (separated form).

The horizon [0, T] is cut into N equal intervals of length h = T/N (eq. 10). The unknowns are
q, qdot = v, qddot = a, the joint torques tau and the force elements' unknowns u at the N+1
nodes t_k and the N midpoints t_{k+1/2} (M = 2N+1 collocation points, eq. 11). The equations of
motion hold as implicit (inverse) dynamics at every point,

    f(q_j, v_j, a_j) - B tau_j - sum_e Q_e(q_j, u_j) = 0,        j = 0 .. 2N,

and the state x = (q, v) with derivative xdot = (v, a) is tied together by the Simpson defect
and the Hermite midpoint condition of every interval,

    x_{k+1} = x_k + h/6 (xdot_k + 4 xdot_{k+1/2} + xdot_{k+1}),
    x_{k+1/2} = (x_k + x_{k+1})/2 + h/8 (xdot_k - xdot_{k+1}).

So q and v are piecewise cubic, a and tau piecewise quadratic (fourth-order accurate state,
like Betts' Hermite-Simpson). Integrals use Simpson's rule with the same points. Every unknown
is scaled by a factor from its initial guess and bounds, and every constraint by the magnitude
of what it compares (eq. 13), so that IPOPT sees O(1) numbers.
"""

from __future__ import annotations

from typing import TextIO

import casadi as ca
import numpy as np

from predyn.errors import ModelError
from predyn.task.guess import GuessProvider
from predyn.task.problem import Problem
from predyn.transcription import point_blocks
from predyn.transcription.base import NLP, SymbolicTrajectory, Transcription

#: 3-point Gauss-Legendre rule on [0, 1]: (abscissa, weight).
_GAUSS3 = ((0.5 - np.sqrt(15) / 10, 5 / 18), (0.5, 8 / 18), (0.5 + np.sqrt(15) / 10, 5 / 18))



def interpolate(t: np.ndarray, point_times: np.ndarray, x: np.ndarray,
                xdot: np.ndarray) -> np.ndarray:
    r"""The Hermite-Simpson cubic of x between collocation points, at times t.

    ``x`` and ``xdot`` are (n, 2N+1) values at the points (nodes and midpoints). In interval k,
    with s = t - t_k (Kelly 2017, eq. 4.10):
    x(s) = x_k + xdot_k s + (-3 xdot_k + 4 xdot_m - xdot_{k+1}) s^2 / (2h)
           + (2 xdot_k - 4 xdot_m + 2 xdot_{k+1}) s^3 / (3 h^2).
    """
    k, s, h = _locate(t, point_times)
    x0, f0, fm, f1 = x[:, 2 * k], xdot[:, 2 * k], xdot[:, 2 * k + 1], xdot[:, 2 * k + 2]
    return (x0 + f0 * s + (-3 * f0 + 4 * fm - f1) * s**2 / (2 * h)
            + (2 * f0 - 4 * fm + 2 * f1) * s**3 / (3 * h**2))


def interpolate_quadratic(t: np.ndarray, point_times: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The quadratic through the node, midpoint and next node values (a, tau, u) at times t."""
    k, s, h = _locate(t, point_times)
    r = s / h
    y0, ym, y1 = y[:, 2 * k], y[:, 2 * k + 1], y[:, 2 * k + 2]
    return y0 * (1 - r) * (1 - 2 * r) + ym * 4 * r * (1 - r) + y1 * r * (2 * r - 1)


def _hermite_terms(x: ca.MX | np.ndarray, xdot: ca.MX | np.ndarray,
                   h: np.ndarray | ca.MX) -> tuple[ca.MX | np.ndarray, ca.MX | np.ndarray]:
    """The Hermite condition's two terms, (x_k + x_{k+1}) / 2 and h_k / 8 (xdot_k -
    xdot_{k+1}), from (n, N+1) node values; ``h``: the N interval lengths (s) as numbers, or
    an (n, N) expression of them (a free horizon's)."""
    numeric = isinstance(x, np.ndarray) and isinstance(xdot, np.ndarray)
    if isinstance(h, np.ndarray):
        h = h[None, :] if numeric else ca.repmat(ca.DM(h).T, x.shape[0], 1)
    return (x[:, :-1] + x[:, 1:]) / 2, h / 8 * (xdot[:, :-1] - xdot[:, 1:])


def hermite_midpoints(x: ca.MX | np.ndarray, xdot: ca.MX | np.ndarray,
                      h: np.ndarray | ca.MX) -> ca.MX | np.ndarray:
    """x_{k+1/2} = (x_k + x_{k+1}) / 2 + h_k / 8 (xdot_k - xdot_{k+1}) from (n, N+1) node
    values: the Hermite condition, which compressed Hermite-Simpson makes the midpoint's
    definition rather than a constraint (:func:`hermite_defect`)."""
    mean, slope = _hermite_terms(x, xdot, h)
    return mean + slope


def hermite_defect(xm: ca.MX, x: ca.MX, xdot: ca.MX, h: ca.MX) -> ca.MX:
    """x_{k+1/2} - (x_k + x_{k+1}) / 2 - h_k / 8 (xdot_k - xdot_{k+1}): the Hermite
    condition as the full form's constraint on the (n, N) midpoint unknowns ``xm``."""
    mean, slope = _hermite_terms(x, xdot, h)
    return xm - mean - slope


def interleave_midpoints(nodes: ca.MX | np.ndarray,
                         mids: ca.MX | np.ndarray) -> ca.MX | np.ndarray:
    """The (n, 2N+1) matrix of the (n, N+1) node and (n, N) midpoint columns, interleaved
    (a point's column order: node k, midpoint k, node k+1)."""
    if isinstance(nodes, np.ndarray) and isinstance(mids, np.ndarray):
        out = np.empty((nodes.shape[0], 2 * mids.shape[1] + 1))
        out[:, ::2], out[:, 1::2] = nodes, mids
        return out
    N = mids.shape[1]
    cols = []
    for k in range(N):
        cols += [nodes[:, k], mids[:, k]]
    return ca.horzcat(*cols, nodes[:, N])


def _locate(t: np.ndarray, point_times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.atleast_1d(np.asarray(t, dtype=float))
    nodes = point_times[::2]
    n = nodes.size - 1
    k = np.clip(np.searchsorted(nodes, t, side="right") - 1, 0, n - 1)
    h = nodes[k + 1] - nodes[k]
    return k, t - nodes[k], h


def _scale(guess: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Per-row scale factors: the guess's magnitude, kept within [1e-3 B, B] of the bound B."""
    s = np.max(np.abs(guess), axis=1) if guess.size else np.ones(lower.shape)
    bound = np.maximum(np.abs(lower), np.abs(upper))
    finite = np.isfinite(bound) & (bound > 0)
    s = np.where(s > 1e-9, s, np.where(finite, np.minimum(1.0, bound), 1.0))
    s = np.where(finite, np.clip(s, 1e-3 * bound, bound), s)
    return s


def _twin_symmetric(tau_scale: np.ndarray, problem: Problem) -> np.ndarray:
    """Torque scales equal on left-right twin joints: the larger of the two, within each's bound.

    The torque scales weigh the objective's nominal and the midpoint smoothing, so they shape
    the optimum. Taken from a guess of one step, a stance knee and a swing knee would be
    weighted differently, and the optimum would depend on which side is called left (a
    stride of two mirrored steps would then not be two steps). Joints of a body without
    twins keep their own scales.
    """
    try:
        twins = problem.skeleton.twin_dofs
    except ModelError:  # a left_ joint without its right_ twin: no symmetry to keep
        return tau_scale
    position = {int(dof): k for k, dof in enumerate(problem.actuated)}
    b = problem.bounds
    bound = np.maximum(np.abs(b.tau_lower), np.abs(b.tau_upper))
    out = tau_scale.copy()
    for k, dof in enumerate(problem.actuated):
        twin = position.get(int(twins[dof]))
        if twin is not None:
            out[k] = max(tau_scale[k], tau_scale[twin])
    return np.where(np.isfinite(bound) & (bound > 0), np.minimum(out, bound), out)


class _Builder(SymbolicTrajectory):
    """The symbolic trajectory of one transcription, with its variable and constraint lists."""

    def __init__(self, problem: Problem, nodes: int, guess: dict[str, np.ndarray],
                 mesh: tuple[np.ndarray, np.ndarray], scaling: bool = True,
                 midpoint_controls: str = "free", torque_scale_floor: float = 1e-3,
                 scale_from: dict[str, np.ndarray] | None = None,
                 weight_from: dict[str, np.ndarray] | None = None,
                 compressed: bool = False, eliminate_torques: bool = False):
        self.problem = problem
        self.N = nodes
        self.n_points = 2 * nodes + 1
        self.nv = problem.nv
        self.n_tau = len(problem.actuated)
        # Point times are t_j = c_j + d_j T: linear in the final time (see HermiteSimpson.mesh).
        self.mesh_c, self.mesh_d = mesh
        self.guess = guess
        self._vars: list[tuple[str, ca.MX, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self._cons: list[tuple[str, ca.MX, np.ndarray, np.ndarray]] = []
        self.variables: dict[str, ca.MX] = {}
        #: name -> (P, (n, M)): the matrix is P @ its unknowns (see ``_matrix``)
        self.expanders: dict[str, tuple[np.ndarray, tuple[int, int]]] = {}
        self._interpolated: dict[str, np.ndarray] = {}
        linear = midpoint_controls == "linear"

        b = problem.bounds
        M = self.n_points
        self.scaling = scaling
        scale = _scale if scaling else (lambda g, lo, hi: np.ones(lo.shape))
        sg = guess if scale_from is None else scale_from
        #: where the scales come from (the start, or ``scale_from``)
        self.scale_source = sg
        self.q_scale = scale(sg["q"], b.q_lower, b.q_upper)
        self.v_scale = scale(sg["v"], b.v_lower, b.v_upper)
        self.a_scale = scale(sg["a"], b.a_lower, b.a_upper)
        bound = np.maximum(np.abs(b.tau_lower), np.abs(b.tau_upper))
        floor = np.where(np.isfinite(bound), torque_scale_floor * bound, 0.0)

        def torque_scale(source: dict[str, np.ndarray]) -> np.ndarray:
            s = scale(source["tau"], b.tau_lower, b.tau_upper)
            if scaling and torque_scale_floor > 1e-3:
                # A DOF the guess leaves unloaded (a hanging arm) would have its torque and
                # its equation of motion measured in 1e-3 of its limit: IPOPT then sees its
                # smallest residual magnified a thousand times and takes large steps to
                # remove it.
                s = np.maximum(s, floor)
            return _twin_symmetric(s, problem) if scaling else s

        self.tau_scale = torque_scale(sg)
        #: the torque magnitudes that weigh the objective (its nominal, the smoothing): from
        #: ``weight_from`` when given, so that the optimum does not follow the start
        self.tau_weight_scale = (self.tau_scale if weight_from is None
                                 else torque_scale(weight_from))
        self.tau_limits = problem.tau_limits
        #: the midpoint states are the Hermite condition's expressions (HermiteSimpson)
        self.compressed = compressed
        if compressed:
            if problem.horizon.is_free:
                raise ValueError("compressed Hermite-Simpson needs a fixed horizon (its "
                                 "midpoint states are linear in the unknowns only then)")
            q_nodes = self._node_matrix("q", guess["q"], b.q_lower, b.q_upper, self.q_scale)
            v_nodes = self._node_matrix("v", guess["v"], b.v_lower, b.v_upper, self.v_scale)
            self.a = self._matrix("a", guess["a"], b.a_lower, b.a_upper, self.a_scale)
            h = np.diff(self.mesh_c[::2])
            self.q = interleave_midpoints(q_nodes, hermite_midpoints(q_nodes, v_nodes, h))
            self.v = interleave_midpoints(v_nodes, hermite_midpoints(v_nodes, self.a[:, ::2], h))
        else:
            self.q = self._matrix("q", guess["q"], b.q_lower, b.q_upper, self.q_scale)
            self.v = self._matrix("v", guess["v"], b.v_lower, b.v_upper, self.v_scale)
            self.a = self._matrix("a", guess["a"], b.a_lower, b.a_upper, self.a_scale)
        #: the torques are expressions of the inverse dynamics (HermiteSimpson), set by
        #: the transcription once the force elements' generalized forces exist
        self.eliminate_torques = eliminate_torques
        if eliminate_torques:
            if linear:
                raise ValueError("eliminated torques need midpoint_controls='free' (their "
                                 "midpoints are the dynamics' values, not their nodes' mean)")
            if np.any(b.tau_lower == b.tau_upper):
                raise ValueError("eliminated torques cannot be fixed by their bounds")
            self.tau = None
        else:
            fixed_tau = np.repeat((b.tau_lower == b.tau_upper)[:, None], M, axis=1)
            self.tau = self._matrix("tau", guess["tau"], b.tau_lower, b.tau_upper,
                                    self.tau_scale,
                                    self._linear_midpoints(fixed_tau) if linear else None)
        self.controls = {}
        point_times = self.mesh_c + self.mesh_d * problem.horizon.guess
        for element in problem.forces:
            lo, hi = element.control_bounds_at(point_times)
            g = guess.get(element.name, np.zeros((element.n_controls, M)))
            sc = element.control_scale() if scaling else np.ones(element.n_controls)
            self.controls[element.name] = self._matrix(
                element.name, g, lo, hi, sc, self._linear_midpoints(lo == hi) if linear else None)
        hz = problem.horizon
        self.final_time_guess = hz.guess
        if hz.is_free:
            self.final_time = self.add_variable("final_time", 1, lower=hz.lower,
                                                upper=hz.upper, guess=hz.guess,
                                                scale=hz.guess if scaling else 1.0)
        else:
            self.final_time = hz.guess

    # -- variables and constraints ------------------------------------------------------------
    @staticmethod
    def _linear_midpoints(fixed: np.ndarray) -> np.ndarray:
        """(n, N) bool: midpoints that are the mean of their nodes, from (n, M) fixed flags.

        A midpoint is the mean of its two nodes only where it is free and not both nodes are
        fixed. A midpoint fixed by its bounds (an unloaded contact point) keeps its own
        value, else it would pin a free neighbour node to it; one between two fixed nodes
        is free on its own, else it would be pinned. Either pinning puts a free unknown on
        its bounds under an equality, where its other active constraints (a friction cone
        at f = 0) violate LICQ.
        """
        return ~fixed[:, 1::2] & ~(fixed[:, 0:-1:2] & fixed[:, 2::2])

    def _matrix(self, name: str, guess: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                scale: np.ndarray, linear: np.ndarray | None = None) -> ca.MX:
        """The (n, M) matrix of one kind of unknown at the collocation points.

        ``linear`` (n, N): where True, the midpoint value is (u_k + u_{k+1}) / 2, an
        expression of the node unknowns rather than an unknown of its own: the same set of
        trajectories as a constraint u_m = (u_k + u_{k+1}) / 2, with fewer unknowns and rows.
        """
        n, M = len(scale), self.n_points

        def col(x: np.ndarray) -> np.ndarray:  # (n,) per row, or (n, M) per row and point
            x = np.asarray(x, float)
            return x.copy() if x.shape == (n, M) else np.repeat(x.reshape(n, 1), M, axis=1)

        sc = col(scale)
        lo, hi = col(lower) / sc, col(upper) / sc
        g = np.asarray(guess, float).reshape(n, M) / sc
        if linear is None or not np.any(linear):
            sym = ca.MX.sym(name, n, M)
            self._vars.append((name, sym, lo, hi, g, sc))
            return sym * ca.DM(sc)
        own = np.ones((n, M), dtype=bool)
        own[:, 1::2] = ~linear
        self._interpolated[name] = ~own
        flat_own = np.flatnonzero(own.reshape(-1, order="F"))
        index = np.full(n * M, -1)
        index[flat_own] = np.arange(flat_own.size)
        # P maps the scaled unknowns to the physical (n, M) values, column-major.
        P = np.zeros((n * M, flat_own.size))
        for f in range(n * M):
            i, j = f % n, f // n
            if index[f] >= 0:
                P[f, index[f]] = sc[i, j]
            else:  # u_m = (u_k + u_{k+1}) / 2 in physical units
                for jj in (j - 1, j + 1):
                    P[f, index[i + n * jj]] = 0.5 * sc[i, jj]
        pick = lambda x: x.reshape(-1, order="F")[flat_own]  # noqa: E731
        sym = ca.MX.sym(name, flat_own.size)
        self._vars.append((name, sym, pick(lo), pick(hi), pick(g), pick(sc)))
        self.expanders[name] = (P / pick(sc)[None, :], (n, M))
        return ca.reshape(ca.mtimes(ca.DM(ca.sparsify(ca.DM(P))), sym), n, M)

    def _node_matrix(self, name: str, guess: np.ndarray, lower: np.ndarray,
                     upper: np.ndarray, scale: np.ndarray) -> ca.MX:
        """The (n, N+1) matrix of one kind of unknown at the nodes only (``compressed``):
        its bounds hold there; the midpoints are expressions (``hermite_midpoints``)."""
        n = len(scale)
        sc = np.repeat(np.asarray(scale, float).reshape(n, 1), self.N + 1, axis=1)
        bound = lambda x: np.broadcast_to(  # noqa: E731
            np.asarray(x, float).reshape(n, -1), (n, self.n_points))[:, ::2] / sc
        g = np.asarray(guess, float).reshape(n, self.n_points)[:, ::2] / sc
        sym = ca.MX.sym(name, n, self.N + 1)
        self._vars.append((name, sym, bound(lower), bound(upper), g, sc))
        return sym * ca.DM(sc)

    def add_variable(self, name, n, *, lower, upper, guess, scale=1.0):
        sym = ca.MX.sym(name, n, 1)
        f = lambda x: np.broadcast_to(np.asarray(x, float), (n,)).reshape(n, 1)  # noqa: E731
        sc = f(scale)
        self._vars.append((name, sym, f(lower) / sc, f(upper) / sc, np.clip(
            f(guess), f(lower), f(upper)) / sc, sc))
        expr = sym * ca.DM(sc)
        self.variables[name] = expr
        return expr

    def add_constraint(self, name, expr, *, lower, upper):
        expr = ca.vec(expr)
        n = expr.shape[0]
        lo = np.broadcast_to(np.asarray(lower, float), (n,)).copy()
        hi = np.broadcast_to(np.asarray(upper, float), (n,)).copy()
        self._cons.append((name, expr, lo, hi))

    # -- the trajectory interface ------------------------------------------------------------
    def interpolated(self, name: str) -> np.ndarray:
        if name in self._interpolated:
            return self._interpolated[name].copy()
        return super().interpolated(name)

    @property
    def h(self):
        """Interval lengths (1 x N), numbers for a fixed T, expressions of T otherwise."""
        c, d = self.mesh_c[::2], self.mesh_d[::2]
        dc, dd = np.diff(c), np.diff(d)
        if not np.any(dd):
            return ca.DM(dc).T
        return ca.DM(dc).T + ca.DM(dd).T * self.final_time

    def point_times(self):
        if not np.any(self.mesh_d):
            return self.mesh_c.copy()
        return ca.DM(self.mesh_c).T + ca.DM(self.mesh_d).T * self.final_time

    def integrate(self, row):
        # Simpson's rule per interval: h_k/6 (r_k + 4 r_{k+1/2} + r_{k+1}).
        r = row
        per_interval = r[:, 0:-1:2] + 4 * r[:, 1::2] + r[:, 2::2]
        return ca.mtimes(per_interval, (self.h / 6.0).T)

    def control_quadrature(self, u):
        # u is quadratic per interval through (u_k, u_k+1/2, u_k+1); its square is quartic,
        # which 3-point Gauss-Legendre integrates exactly. Columns: the first Gauss point of
        # every interval, then the second, then the third.
        M = 2 * self.N + 1
        uk, um, u1 = (u[:, list(range(j, M - 1 + j, 2))] for j in (0, 1, 2))
        h = self.h
        hn = ca.repmat(h, u.shape[0], 1)
        vals, rates, weights = [], [], []
        for r, w in _GAUSS3:
            r = float(r)  # plain floats: a numpy scalar times a CasADi matrix goes via numpy
            vals.append((1 - r) * (1 - 2 * r) * uk + 4 * r * (1 - r) * um
                        + r * (2 * r - 1) * u1)
            rates.append(((4 * r - 3) * uk + (4 - 8 * r) * um + (4 * r - 1) * u1) / hn)
            weights.append(float(w) * h)
        return ca.horzcat(*vals), ca.horzcat(*rates), ca.horzcat(*weights)

    def state_at(self, time):
        c, d = self.mesh_c[::2], self.mesh_d[::2]
        fixed = np.flatnonzero(d == 0)
        t_fixed = c[fixed[-1]]
        if not (0.0 <= time <= t_fixed + 1e-12):
            raise ValueError(f"time {time} is outside the horizon [0, {t_fixed}]")
        k = int(np.clip(np.searchsorted(c, time, side="right") - 1, 0, self.N - 1))
        if d[k + 1] != 0:  # time is the fixed breakpoint itself
            k -= 1
        h = float(c[k + 1] - c[k])
        s = time - c[k]
        cubic = lambda x, f: (  # noqa: E731
            x[:, 2 * k] + f[:, 2 * k] * s
            + (-3 * f[:, 2 * k] + 4 * f[:, 2 * k + 1] - f[:, 2 * k + 2]) * s**2 / (2 * h)
            + (2 * f[:, 2 * k] - 4 * f[:, 2 * k + 1] + 2 * f[:, 2 * k + 2]) * s**3 / (3 * h**2))
        return cubic(self.q, self.v), cubic(self.v, self.a)


class HermiteSimpson(Transcription):
    """Hermite-Simpson direct collocation with implicit dynamics (see module docstring).

    Args:
        nodes: number of mesh intervals N (the NLP has 2N+1 collocation points).
        scaling: scale unknowns, constraints and objective to O(1) (eq. 13). Scaling changes
            neither the feasible set nor the optimum, only how well IPOPT sees them.
        midpoint_controls: ``"free"`` (tau and force-element unknowns at midpoints are
            unknowns of their own) or ``"linear"`` (tau_{k+1/2} = (tau_k + tau_{k+1}) / 2, the
            same for force unknowns, like OpenSim Moco's default). ``"linear"`` removes the
            node/midpoint oscillation of algebraic unknowns that Simpson's 1-4-1 weights
            invite when many of them (contact forces) are weakly determined. Its midpoints
            are expressions of the nodes, not unknowns (except where bounds fix them, see
            ``_Builder._linear_midpoints``).
        midpoint_smoothing: weight w >= 0 of a regularization added to the (scaled) objective
            that penalizes free midpoint controls for leaving the mean of their nodes,

                w (1/T) sum_k h_k sum_i ((u_i,k+1/2 - (u_i,k + u_i,k+1) / 2) / s_i)^2

            over tau and the force elements' unknowns (s_i their scales, so the term is
            dimensionless). With ``midpoint_controls="free"`` it suppresses the node/midpoint
            zig-zag without the hard equality of ``"linear"``, which makes the midpoint
            dynamics stiff (our walks needed 3-30x more IPOPT iterations with it). Solutions
            report the measure without this term (``summary["midpoint_smoothing"]``).
        torque_scale_floor: least scale of each torque (and its equation of motion) as a
            fraction of its limit (default 1e-3); see ``_Builder``.
        block_jacobian: give IPOPT the Jacobian of the constraints assembled from the
            per-point Jacobians of the NLP's mapped functions (inverse dynamics, contact
            forces, passive moments, frame positions; :mod:`predyn.transcription.
            point_blocks`): the same matrix (its pattern that of the per-point Jacobians,
            the RNEA's analytical ones), at a fifth to an eighth of the cost of CasADi's
            sweep of the whole graph on the walks.
        block_hessian: likewise the Hessian of the Lagrangian, from the per-point Hessians
            of those functions weighted by their multipliers. The same matrix; CasADi's own
            colouring of the whole NLP pushes ~3 nv directions through every point's RNEA.
        compile_derivatives: when the per-point derivatives behind ``block_jacobian`` and
            ``block_hessian`` run as compiled C, cached on disk once per machine
            (``"auto"``: when they compile in a few seconds, the sagittal walk's, else those
            the cache has; ``"always"``; ``"never"``, the default;
            :mod:`predyn.transcription.point_blocks`).
        log: where a compilation is announced before it starts (None: silent).
        scale_guess: where the scales of the unknowns and of the constraints come from
            (default: the start of each solve). They change only the conditioning, unless
            ``weight_guess`` is None.
        weight_guess: where the torque magnitudes that weigh the objective come from: the
            objective's nominal (T sum_i p_i s_i^2 of an effort) and the midpoint
            smoothing's s_i, so they shape the optimum (default: the scales'). A guess that
            depends on the problem alone (a walk's kinematic pattern) makes the NLP's
            optimum the same from every start: a cold solve, a warm start from a library
            gait and a sweep's point then solve one problem.
        compressed: compressed Hermite-Simpson (fixed horizon only): the midpoint states are
            not unknowns but the Hermite condition's expressions of their nodes,
            x_{k+1/2} = (x_k + x_{k+1}) / 2 + h/8 (xdot_k - xdot_{k+1}), so the NLP loses
            2 nv unknowns and 2 nv rows per interval and has the same trajectories, except
            that the state bounds (joint ranges) hold at the nodes only: a midpoint may pass
            a bound by what the cubic bulges between its nodes. The KKT system IPOPT
            factorizes shrinks by a quarter, but its factor does not (its midpoint
            dynamics couple each interval's nodes densely): alone, no faster on the
            55-DOF walk (``scripts/kkt_reduction.py``, docs/walking.md, Speed).
        eliminate_torques: the joint torques are not unknowns but the expressions
            tau = (f(q, v, a) - sum_e Q_e(q, u))_actuated of the inverse dynamics, so only
            the unactuated rows of the equations of motion stay constraints: the NLP
            loses n_tau unknowns and n_tau rows at every point, the same trajectories
            except that the torque limits are not imposed (the measure keeps torques far
            from them on the walks; the summary's ``torque_limit_excess`` says by how
            much, in N m, a solution passed them). The KKT system's factor shrinks by a
            third on the 55-DOF walk. The midpoint smoothing then squares differences of the
            inverse dynamics: its Hessian is its Gauss-Newton model (the curvature through
            the dynamics left out; exact smoothing made IPOPT perturb its Hessian in almost
            every iteration of the sagittal walk: docs/walking.md, Speed).
        hessian_regularization: epsilon >= 0 of a Levenberg-Marquardt term epsilon I added to
            the block Hessian (with ``block_hessian``; 0, the default: the exact Hessian). It
            changes IPOPT's steps, not the KKT points; on the 55-DOF walk it saved inertia
            corrections in one solve and cost iterations in the others (docs/walking.md,
            Speed).
    """

    def __init__(self, nodes: int = 40, scaling: bool = True, midpoint_controls: str = "free",
                 block_hessian: bool = False, block_jacobian: bool = False,
                 midpoint_smoothing: float = 0.0,
                 torque_scale_floor: float = 1e-3,
                 scale_guess: GuessProvider | None = None,
                 weight_guess: GuessProvider | None = None,
                 compile_derivatives: str = "never", log: TextIO | None = None,
                 compressed: bool = False, eliminate_torques: bool = False,
                 hessian_regularization: float = 0.0):
        if nodes < 1:
            raise ValueError("nodes must be >= 1")
        if midpoint_controls not in ("free", "linear"):
            raise ValueError(f"midpoint_controls must be 'free' or 'linear', got "
                             f"{midpoint_controls!r}")
        self.nodes = nodes
        self.scaling = scaling
        self.midpoint_controls = midpoint_controls
        self.block_hessian = block_hessian
        self.block_jacobian = block_jacobian
        if compile_derivatives not in point_blocks.COMPILE_POLICIES:
            raise ValueError(f"compile_derivatives must be one of "
                             f"{point_blocks.COMPILE_POLICIES}, got {compile_derivatives!r}")
        self.compile_derivatives = compile_derivatives
        self.log = log
        if midpoint_smoothing < 0:
            raise ValueError(f"midpoint_smoothing must be >= 0, got {midpoint_smoothing}")
        self.midpoint_smoothing = float(midpoint_smoothing)
        if not 1e-3 <= torque_scale_floor <= 1.0:
            raise ValueError(f"torque_scale_floor must be in [1e-3, 1], got "
                             f"{torque_scale_floor}")
        self.torque_scale_floor = float(torque_scale_floor)
        self.scale_guess = scale_guess
        self.weight_guess = weight_guess
        self.compressed = bool(compressed)
        self.eliminate_torques = bool(eliminate_torques)
        if not (np.isfinite(hessian_regularization) and hessian_regularization >= 0):
            raise ValueError(f"hessian_regularization must be >= 0, got "
                             f"{hessian_regularization}")
        if hessian_regularization > 0 and not block_hessian:
            raise ValueError("hessian_regularization needs block_hessian=True (the term is "
                             "added to the block Hessian; CasADi's own has none)")
        self.hessian_regularization = float(hessian_regularization)

    def mesh(self, problem: Problem) -> tuple[np.ndarray, np.ndarray]:
        """Point times t_j = c_j + d_j T of the 2N+1 collocation points.

        A fixed T gives a uniform mesh (d = 0). A free T with state responses keeps the mesh
        fixed up to the last state-response time t_s (so that q(t_s) stays a fixed point of a
        fixed interval) and stretches the remaining intervals over [t_s, T]; without state
        responses the whole uniform mesh stretches with T (t_j = s_j T).
        """
        N, T = self.nodes, problem.horizon.guess
        frac = np.linspace(0.0, 1.0, N + 1)
        if not problem.horizon.is_free:
            c, d = T * frac, np.zeros(N + 1)
        else:
            ts = max((c.time for c in problem.constraints if hasattr(c, "time")), default=0.0)
            if ts <= 0.0:
                c, d = np.zeros(N + 1), frac
            else:
                if ts >= problem.horizon.lower:
                    raise ValueError(f"a free final time needs its lower bound above the last "
                                     f"state-response time {ts} s")
                n1 = int(np.clip(round(N * ts / T), 1, N - 1))
                r = np.linspace(0.0, 1.0, N - n1 + 1)
                c = np.concatenate([np.linspace(0.0, ts, n1 + 1), ts * (1 - r[1:])])
                d = np.concatenate([np.zeros(n1 + 1), r[1:]])
        cp = np.empty(2 * N + 1)
        dp = np.empty(2 * N + 1)
        cp[::2], dp[::2] = c, d
        cp[1::2], dp[1::2] = 0.5 * (c[:-1] + c[1:]), 0.5 * (d[:-1] + d[1:])
        return cp, dp

    def transcribe(self, problem: Problem, guess: GuessProvider) -> NLP:
        """The NLP of ``problem`` started from ``guess`` (scales: see ``scale_guess``)."""
        scale_guess = self.scale_guess
        mesh_c, mesh_d = self.mesh(problem)
        times = mesh_c + mesh_d * problem.horizon.guess
        g0 = guess(times)
        traj = _Builder(problem, self.nodes, g0, (mesh_c, mesh_d), self.scaling,
                        self.midpoint_controls, self.torque_scale_floor,
                        scale_from=None if scale_guess is None else scale_guess(times),
                        weight_from=(None if self.weight_guess is None
                                     else self.weight_guess(times)),
                        compressed=self.compressed,
                        eliminate_torques=self.eliminate_torques)
        N, M = self.nodes, traj.n_points
        nodes_k, mids, nodes_k1 = list(range(0, M - 1, 2)), list(range(1, M, 2)), \
            list(range(2, M, 2))

        # Equations of motion at every point, scaled by the torque scale of each DOF.
        applied = ca.MX.zeros(traj.nv, M)
        for element in problem.forces:
            applied = applied + element.generalized_force(traj, traj.controls[element.name])
        idf = problem.dynamics.map(M)
        eom_scale = self._eom_scale(problem, traj) if self.scaling else np.ones(traj.nv)
        if traj.eliminate_torques:
            # tau = ID(q, v, a) - sum_e Q_e on the actuated rows; the unactuated rows stay
            residual = idf(traj.q, traj.v, traj.a) - applied
            traj.tau = residual[list(map(int, problem.actuated)), :]
            rows = np.setdiff1d(np.arange(traj.nv), problem.actuated)
            eom, eom_scale = residual[list(map(int, rows)), :], eom_scale[rows]
        else:
            B = np.zeros((traj.nv, traj.n_tau))
            B[problem.actuated, np.arange(traj.n_tau)] = 1.0
            tau_full = ca.mtimes(ca.DM(B), traj.tau) if traj.n_tau else 0
            eom = idf(traj.q, traj.v, traj.a) - applied - tau_full
        traj.add_constraint("dynamics",
                            eom / ca.DM(np.repeat(eom_scale[:, None], M, axis=1)),
                            lower=0.0, upper=0.0)

        # Collocation: Simpson defects and Hermite midpoints for x = (q, v), xdot = (v, a).
        n_rows = traj.nv
        h = ca.repmat(traj.h, n_rows, 1)
        for label, x, xd, sc in (("q", traj.q, traj.v, traj.q_scale),
                                 ("v", traj.v, traj.a, traj.v_scale)):
            scm = ca.DM(np.repeat(sc[:, None], N, axis=1))
            xk, xm, x1 = x[:, nodes_k], x[:, mids], x[:, nodes_k1]
            fk, fm, f1 = xd[:, nodes_k], xd[:, mids], xd[:, nodes_k1]
            traj.add_constraint(f"collocation_{label}",
                                (x1 - xk - h / 6 * (fk + 4 * fm + f1)) / scm, lower=0, upper=0)
            if not traj.compressed:  # (compressed: the midpoints are this row's solution)
                traj.add_constraint(f"midpoint_{label}",
                                    hermite_defect(xm, x[:, ::2], xd[:, ::2], h) / scm,
                                    lower=0, upper=0)

        for element in problem.forces:
            element.impose(traj, traj.controls[element.name])
        for constraint in problem.constraints:
            constraint.impose(traj)
        nominal = problem.measure.nominal(traj) if self.scaling else 1.0
        f = problem.measure.expression(traj) / nominal
        smoothing = (self.midpoint_smoothing * self._smoothing(problem, traj)
                     if self.midpoint_smoothing > 0 else None)  # (weighted)
        if smoothing is not None:
            f = f + smoothing

        # Assemble.
        names, syms, lbx, ubx, x0, scales = zip(*traj._vars, strict=True)
        x = ca.vertcat(*[ca.vec(s) for s in syms])
        flat = lambda arrs: np.concatenate([np.asarray(a).reshape(-1, order="F")  # noqa: E731
                                            for a in arrs])
        lbx, ubx, x0, xscale = flat(lbx), flat(ubx), flat(x0), flat(scales)
        x0 = np.clip(x0, lbx, ubx)
        groups, start = {}, 0
        for cname, expr, _, _ in traj._cons:
            n = expr.shape[0]
            prev = groups.get(cname)
            groups[cname] = slice(prev.start if prev else start, start + n)
            start += n
        g = ca.vertcat(*[c[1] for c in traj._cons]) if traj._cons else ca.MX(0, 1)
        lbg = np.concatenate([c[2] for c in traj._cons]) if traj._cons else np.zeros(0)
        ubg = np.concatenate([c[3] for c in traj._cons]) if traj._cons else np.zeros(0)

        offsets, o = {}, 0
        for name, sym in zip(names, syms, strict=True):
            offsets[name] = (o, sym.shape)
            o += sym.numel()
        is_free = problem.horizon.is_free
        expanders = traj.expanders
        compressed = traj.compressed
        h_nodes = np.diff(mesh_c[::2])
        tau_of = ca.Function("tau", [x], [traj.tau]) if traj.eliminate_torques else None

        def unpack(w: np.ndarray) -> dict[str, np.ndarray]:
            phys = np.asarray(w, float).reshape(-1) * xscale
            out = {}
            for name, (start, shape) in offsets.items():
                part = phys[start:start + shape[0] * shape[1]]
                if name in expanders:
                    P, full = expanders[name]
                    out[name] = (P @ part).reshape(full, order="F")
                else:
                    out[name] = part.reshape(shape, order="F")
            if compressed:
                q, v, a = out["q"], out["v"], out["a"]
                out["q"] = interleave_midpoints(q, hermite_midpoints(q, v, h_nodes))
                out["v"] = interleave_midpoints(v, hermite_midpoints(v, a[:, ::2], h_nodes))
            if tau_of is not None:
                out["tau"] = np.asarray(tau_of(np.asarray(w, float).reshape(-1)), float)
            T = float(out["final_time"][0, 0]) if is_free else problem.horizon.guess
            out["final_time"] = T
            out["t"] = mesh_c + mesh_d * T
            return out

        log = self.log
        # With eliminated torques the smoothing squares differences of the inverse
        # dynamics, whose curvature made IPOPT perturb its Hessian in almost every
        # iteration: the Hessian takes its Gauss-Newton model (exact for unknown torques).
        gn = smoothing if traj.eliminate_torques else None
        jac_g, hess_lag = point_blocks.derivative_functions(
            x, f, g, jacobian=self.block_jacobian, hessian=self.block_hessian,
            compiled=self.compile_derivatives,
            report=None if log is None else lambda line: print(line, file=log, flush=True),
            gauss_newton=gn, regularization=self.hessian_regularization)
        expandable = not any(problem.dynamics.is_a(kind) for kind in ("External",))
        return NLP(x=x, f=f, g=g, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, x0=x0,
                   constraint_groups=groups, unpack=unpack, expandable=expandable,
                   info={"nodes": N, "points": M, "n_variables": int(x.shape[0]),
                         "n_constraints": int(g.shape[0]), "objective_nominal": nominal,
                         # g's blocks in order, as added (a name may repeat): what another
                         # NLP's multipliers are matched by (predyn.solve.multipliers)
                         "constraint_blocks": [(c[0], int(c[1].shape[0]))
                                               for c in traj._cons],
                         "eom_scale_flat": np.tile(eom_scale, M), "hess_lag": hess_lag,
                         "jac_g": jac_g, "torque_bounds": not traj.eliminate_torques,
                         "regularization": None if smoothing is None else ca.Function(
                             "midpoint_smoothing", [x], [smoothing])})

    @staticmethod
    def _smoothing(problem: Problem, traj: _Builder) -> ca.MX:
        """The midpoint smoothing term without its weight (see ``midpoint_smoothing``)."""
        terms = [(traj.tau, traj.tau_weight_scale)] if traj.n_tau else []
        for e in problem.forces:
            terms.append((traj.controls[e.name], e.control_scale() if traj.scaling
                          else np.ones(e.n_controls)))
        T = traj.final_time
        total = 0
        for u, sc in terms:
            dev = (u[:, 1::2] - (u[:, 0:-1:2] + u[:, 2::2]) / 2) / ca.DM(
                np.repeat(np.asarray(sc, float)[:, None], traj.N, axis=1))
            total = total + ca.mtimes(ca.sum1(dev**2), traj.h.T)
        return total / T

    @staticmethod
    def _eom_scale(problem: Problem, traj: _Builder) -> np.ndarray:
        """Torque scale for actuated rows; for unactuated rows the guess's ID magnitude.

        An unactuated row that the guess leaves near zero (the lateral force of a planar
        guess for a 3-D body) is scaled by at least M_ii g, its diagonal mass-matrix entry
        times |g| of the problem's model (N for a translation: the body weight; N m for a
        rotation): otherwise that row would be measured in newtons while the others are in
        body weights, and IPOPT would see a thousand times the weight on it.
        """
        scale = np.ones(traj.nv)
        if traj.n_tau:
            scale[problem.actuated] = traj.tau_scale
        unact = np.setdiff1d(np.arange(traj.nv), problem.actuated)
        if unact.size:
            g = traj.scale_source  # the scales' guess, so that scale_guess fixes these too
            tau_id = np.asarray(problem.dynamics.map(traj.n_points)(g["q"], g["v"], g["a"]))
            mag = np.max(np.abs(tau_id[unact]), axis=1)
            n = unact.size
            q0 = np.repeat(np.asarray(g["q"], float)[:, :1], n, axis=1)
            zero = np.zeros((traj.nv, n))
            unit = np.eye(traj.nv)[:, unact]
            dyn = problem.dynamics.map(n)
            M_cols = np.asarray(dyn(q0, zero, unit)) - np.asarray(dyn(q0, zero, zero))
            floor = np.abs(M_cols[unact, np.arange(n)]) * problem.skeleton.gravity_magnitude
            scale[unact] = np.maximum(np.where(mag > 1e-6, mag, 1.0), floor)
        return scale
