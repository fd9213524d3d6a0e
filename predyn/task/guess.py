"""Initial guesses: what one is (:data:`GuessProvider`), and the deterministic ones built
from the available information alone."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from predyn.task.problem import Problem

#: An initial guess: times (s) -> {"q": (nq, M), "v": ..., "a": ..., "tau": ..., <control>: ...}
#: (SI units, one column per time). Transcriptions start from one; a solution resampled
#: (``Solution.resampled_guess``) is one.
GuessProvider = Callable[[np.ndarray], dict[str, np.ndarray]]


def interpolated_guess(problem: Problem) -> GuessProvider:
    """The default initial guess (documented in the README).

    q(t): for each DOF, the piecewise-linear interpolant through the positions that the
    constraints pin (boundary conditions and state responses, in time order); a DOF that no
    constraint pins stays at 0, or at the middle of its range when 0 is outside it. qdot(t):
    the slope of that interpolant; qddot = 0; tau = f(q, qdot, 0) by inverse dynamics, clipped to
    the torque bounds; force-element unknowns 0. It depends on nothing but the problem, so the
    same problem always starts from the same point.
    """
    nq = problem.skeleton.nq
    known = problem.known_positions()
    b = problem.bounds
    neutral = np.where((b.q_lower <= 0) & (b.q_upper >= 0), 0.0,
                       0.5 * (np.where(np.isfinite(b.q_lower), b.q_lower, 0)
                              + np.where(np.isfinite(b.q_upper), b.q_upper, 0)))

    def provider(times: np.ndarray) -> dict[str, np.ndarray]:
        times = np.asarray(times, dtype=float)
        q = np.repeat(neutral[:, None], times.size, axis=1)
        v = np.zeros_like(q)
        for i in range(nq):
            pts = [(t, qq[i]) for t, qq in known if not np.isnan(qq[i])]
            if not pts:
                continue
            tk = np.array([p[0] for p in pts])
            qk = np.array([p[1] for p in pts])
            if tk.size == 1:
                q[i] = qk[0]
                continue
            q[i] = np.interp(times, tk, qk)
            slopes = np.diff(qk) / np.maximum(np.diff(tk), 1e-12)
            seg = np.clip(np.searchsorted(tk, times, side="right") - 1, 0, slopes.size - 1)
            v[i] = slopes[seg]
        return _complete(problem, times, q, v)

    return provider


def perturbed_guess(problem: Problem, base: GuessProvider, start: int) -> GuessProvider:
    r"""Start number ``start`` (1, 2, ...) of a multistart: the base guess plus a bump.

    q_i(t) += A sin(pi t / T) on every actuated DOF with A = (-1)^start * ceil(start/2) * 0.5 rad
    (+-0.5, +-1.0, +-1.5, ... rad); the bump vanishes at t = 0 and T, so boundary conditions on q
    still hold. Deterministic: start k is always the same guess.
    """
    amplitude = (-1) ** start * int(np.ceil(start / 2)) * 0.5
    T = problem.horizon.guess

    def provider(times: np.ndarray) -> dict[str, np.ndarray]:
        g = base(times)
        q, v = g["q"].copy(), g["v"].copy()
        w = np.pi / T
        for i in problem.actuated:
            q[i] += amplitude * np.sin(w * times)
            v[i] += amplitude * w * np.cos(w * times)
        return _complete(problem, times, q, v)

    return provider


def _complete(problem: Problem, times: np.ndarray, q: np.ndarray,
              v: np.ndarray) -> dict[str, np.ndarray]:
    b = problem.bounds
    q = np.clip(q, b.q_lower[:, None], b.q_upper[:, None])
    a = np.zeros_like(v)
    tau_full = np.asarray(problem.dynamics.map(times.size)(q, v, a))
    tau = np.clip(tau_full[problem.actuated], b.tau_lower[:, None], b.tau_upper[:, None])
    out = {"q": q, "v": v, "a": a, "tau": tau}
    for element in problem.forces:
        out[element.name] = np.zeros((element.n_controls, times.size))
    return out
