"""Forward dynamics under prescribed generalized forces: the "true motion" of a study.

qddot = M(q)^-1 (tau(t) - b(q, qdot)) by Pinocchio's articulated-body algorithm, integrated
with an adaptive 8th-order Runge-Kutta (DOP853) at tight tolerances.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from predyn.skeleton import Skeleton

TorqueLaw = Callable[[float], np.ndarray]


@dataclass
class ReferenceMotion:
    """A dense reference trajectory: q(t), qdot(t), qddot(t), tau(t) at any t in [0, T]."""

    skeleton: Skeleton
    torque: TorqueLaw
    final_time: float
    _ode: object

    def state(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) at times t: arrays (nq, len(t)), (nv, len(t))."""
        x = self._ode.sol(np.atleast_1d(t))
        nq = self.skeleton.nq
        return x[:nq], x[nq:]

    def sample(self, t: np.ndarray) -> dict[str, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        q, v = self.state(t)
        tau = np.column_stack([self.torque(ti) for ti in t]) if t.size else np.zeros((0, 0))
        model, data = self.skeleton.model, self.skeleton.model.createData()
        a = np.column_stack([pin.aba(model, data, q[:, i], v[:, i], tau[:, i])
                             for i in range(t.size)])
        return {"q": q, "v": v, "a": a, "tau": tau}


def simulate(skeleton: Skeleton, torque: TorqueLaw, q0: np.ndarray, v0: np.ndarray,
             final_time: float, rtol: float = 1e-12, atol: float = 1e-12) -> ReferenceMotion:
    """Integrate the forward dynamics from (q0, v0) over [0, final_time] (s)."""
    # imported here: scipy.integrate costs 0.3 s, and every walk imports this module
    from scipy.integrate import solve_ivp

    if not skeleton.is_euclidean:
        raise ValueError("forward simulation supports models with nq == nv only")
    model = skeleton.model
    data = model.createData()
    nq = model.nq

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        q, v = x[:nq], x[nq:]
        a = pin.aba(model, data, q, v, np.asarray(torque(t), dtype=float))
        return np.concatenate([v, a])

    x0 = np.concatenate([np.asarray(q0, float), np.asarray(v0, float)])
    ode = solve_ivp(rhs, (0.0, final_time), x0, method="DOP853", rtol=rtol, atol=atol,
                    dense_output=True)
    if not ode.success:
        raise RuntimeError(f"forward dynamics failed: {ode.message}")
    return ReferenceMotion(skeleton, torque, final_time, ode)


def sine_torque(amplitude: float, frequency: float, n: int = 1) -> TorqueLaw:
    """tau(t) = amplitude * sin(frequency * t) on every DOF (N m, rad/s)."""
    return lambda t: np.full(n, amplitude * np.sin(frequency * t))
