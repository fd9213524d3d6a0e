"""Spatial algebra on CasADi SX: rigid transforms, motions, forces and inertias.

Conventions are Pinocchio's (Featherstone's with the linear part first):

* a motion (twist) is ``(v, w)``: linear velocity of the point at the frame origin (m/s) and
  angular velocity (rad/s), both expressed in that frame;
* a force (wrench) is ``(f, n)``: force (N) and moment about the frame origin (N m);
* a transform ``aMb = (R, p)`` maps coordinates of frame b into frame a: ``x_a = R x_b + p``
  (R dimensionless, p in m).

Every quantity is a dense 3x1 ``casadi.SX`` whose known entries are SX constants. CasADi folds
``0 * x``, ``1 * x`` and ``x + 0`` while the graph is built, so the structural zeros of joint axes,
of axis-aligned rotations and of massless or unshifted bodies cost no operation: writing the
algebra generically here is what keeps the generated code minimal.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import pinocchio as pin

#: Entries of constant rotations/translations closer than this to 0 or +-1 are snapped to it.
#: URDF ``rpy`` values such as pi/2 leave 6e-17 residues that would otherwise cost a multiply
#: each; the change to any torque is below 1e-13 relative.
SNAP_TOL = 1e-14


def snap(values: np.ndarray, tol: float = SNAP_TOL) -> np.ndarray:
    """Round entries within ``tol`` of 0, +1 or -1 to exactly that value."""
    out = np.array(values, dtype=float, copy=True)
    for target in (0.0, 1.0, -1.0):
        out[np.abs(out - target) < tol] = target
    return out


def const(values: np.ndarray) -> ca.SX:
    """A dense SX constant (zeros stay as constant entries so that they fold)."""
    arr = snap(np.asarray(values, dtype=float))
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    return ca.SX(ca.DM(arr))


def zeros3() -> ca.SX:
    return const(np.zeros(3))


def cross(a: ca.SX, b: ca.SX) -> ca.SX:
    """a x b for 3x1 SX (CasADi's own: the same folded expression, ten times faster to build
    than indexing entries from Python)."""
    return ca.cross(a, b)


@dataclass(frozen=True)
class Motion:
    """A spatial motion vector (v [m/s or m/s^2], w [rad/s or rad/s^2])."""

    lin: ca.SX
    ang: ca.SX

    def __add__(self, other: Motion) -> Motion:
        return Motion(self.lin + other.lin, self.ang + other.ang)

    def cross(self, other: Motion) -> Motion:
        """Motion cross product ``self x other = (w x v' + v x w', w x w')``."""
        return Motion(cross(self.ang, other.lin) + cross(self.lin, other.ang),
                      cross(self.ang, other.ang))

    def cross_force(self, f: Force) -> Force:
        """Dual cross product ``self x* f = (w x f, w x n + v x f)``."""
        return Force(cross(self.ang, f.lin), cross(self.ang, f.ang) + cross(self.lin, f.lin))

    @staticmethod
    def zero() -> Motion:
        return Motion(zeros3(), zeros3())

    def vector(self) -> ca.SX:
        return ca.vertcat(self.lin, self.ang)


@dataclass(frozen=True)
class Force:
    """A spatial force vector (f [N], n [N m] about the frame origin)."""

    lin: ca.SX
    ang: ca.SX

    def __add__(self, other: Force) -> Force:
        return Force(self.lin + other.lin, self.ang + other.ang)

    def __sub__(self, other: Force) -> Force:
        return Force(self.lin - other.lin, self.ang - other.ang)

    @staticmethod
    def zero() -> Force:
        return Force(zeros3(), zeros3())

    def vector(self) -> ca.SX:
        return ca.vertcat(self.lin, self.ang)


@dataclass(frozen=True)
class Transform:
    """A rigid transform ``aMb = (R, p)``: ``x_a = R x_b + p`` (p in m)."""

    R: ca.SX
    p: ca.SX

    @staticmethod
    def identity() -> Transform:
        return Transform(const(np.eye(3)), zeros3())

    @staticmethod
    def constant(rotation: np.ndarray, translation: np.ndarray) -> Transform:
        return Transform(const(rotation), const(translation))

    def compose(self, other: Transform) -> Transform:
        """``aMc = aMb * bMc``."""
        return Transform(ca.mtimes(self.R, other.R), self.p + ca.mtimes(self.R, other.p))

    def act_motion(self, m: Motion) -> Motion:
        """Express a motion given in frame b in frame a: ``w_a = R w, v_a = R v + p x w_a``."""
        w = ca.mtimes(self.R, m.ang)
        return Motion(ca.mtimes(self.R, m.lin) + cross(self.p, w), w)

    def act_inv_motion(self, m: Motion) -> Motion:
        """Express a motion given in frame a in frame b: ``w_b = R^T w, v_b = R^T (v - p x w)``."""
        Rt = self.R.T
        return Motion(ca.mtimes(Rt, m.lin - cross(self.p, m.ang)), ca.mtimes(Rt, m.ang))

    def act_force(self, f: Force) -> Force:
        """Express a force given in frame b in frame a: ``f_a = R f, n_a = R n + p x f_a``."""
        lin = ca.mtimes(self.R, f.lin)
        return Force(lin, ca.mtimes(self.R, f.ang) + cross(self.p, lin))

    def act_point(self, x: ca.SX) -> ca.SX:
        return ca.mtimes(self.R, x) + self.p


@dataclass(frozen=True)
class Inertia:
    """Spatial inertia of a body about its frame origin, from Pinocchio's ``(m, c, I_c)``.

    m in kg, c (centre of mass in the body frame) in m, I_c (rotational inertia about the
    centre of mass, body axes) in kg m^2.
    """

    mass: float
    lever: ca.SX
    inertia_c: ca.SX

    @staticmethod
    def from_pinocchio(inertia: pin.Inertia) -> Inertia:
        return Inertia(float(inertia.mass), const(inertia.lever), const(inertia.inertia))

    def newton_euler(self, v: Motion, a: Motion) -> Force:
        """Body wrench ``I a + v x* (I v)`` (N, N m about the origin), via the centre of mass.

        With ``v_c = v + w x c`` the velocity of the centre of mass (m/s) and ``alpha`` the
        angular part of ``a``::

            f = m (a_lin + alpha x c + w x v_c)
            n = I_c alpha + w x (I_c w) + c x f

        equal to the spatial form by the Jacobi identity (``v_c x m v_c = 0``) and ~25 % cheaper:
        93 operations for a full I_c (69 for a diagonal one) instead of 120.
        """
        w, alpha = v.ang, a.ang
        vc = v.lin + cross(w, self.lever)
        f = self.mass * (a.lin + cross(alpha, self.lever) + cross(w, vc))
        n = (ca.mtimes(self.inertia_c, alpha) + cross(w, ca.mtimes(self.inertia_c, w))
             + cross(self.lever, f))
        return Force(f, n)


def dot(m: Motion, f: Force) -> ca.SX:
    """The power pairing ``m . f = v . f + w . n`` (W for a velocity and a wrench)."""
    return ca.dot(m.lin, f.lin) + ca.dot(m.ang, f.ang)


def skew(x: ca.SX) -> ca.SX:
    """``[x]x``, the 3x3 matrix with ``[x]x y = x x y``."""
    return ca.vertcat(ca.horzcat(0, -x[2], x[1]),
                      ca.horzcat(x[2], 0, -x[0]),
                      ca.horzcat(-x[1], x[0], 0))


def symmetric_congruence(R: ca.SX, A: ca.SX) -> ca.SX:
    """``R A R^T`` for a symmetric A, computing each of the 6 distinct entries once."""
    RA = ca.mtimes(R, A)
    e = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            e[i][j] = e[j][i] = ca.dot(RA[i, :].T, R[j, :].T)
    return ca.vertcat(*[ca.horzcat(*row) for row in e])


@dataclass(frozen=True)
class WorldInertia:
    """Spatial inertia about the world origin, world axes: ``(m, s = m c, I_o)``.

    ``Y (v, w) = (m v - s x w, s x v + I_o w)``; m in kg, s in kg m, I_o in kg m^2 (about the
    origin, ``I_o = I_c + m (|c|^2 1 - c c^T)``). Composite inertias of subtrees are sums.
    """

    mass: ca.SX
    first_moment: ca.SX
    inertia_o: ca.SX

    @staticmethod
    def of_body(oM: Transform, inertia: Inertia) -> WorldInertia:
        """``oM.act(I)``: a body inertia (body frame) expressed about the world origin."""
        c = oM.act_point(inertia.lever)
        Ic = symmetric_congruence(oM.R, inertia.inertia_c)
        m = inertia.mass
        Io = Ic + m * (ca.dot(c, c) * ca.SX.eye(3) - ca.mtimes(c, c.T))
        return WorldInertia(ca.SX(m), m * c, Io)

    def __add__(self, other: WorldInertia) -> WorldInertia:
        return WorldInertia(self.mass + other.mass, self.first_moment + other.first_moment,
                            self.inertia_o + other.inertia_o)

    def apply(self, m: Motion) -> Force:
        s = self.first_moment
        return Force(self.mass * m.lin - cross(s, m.ang),
                     cross(s, m.lin) + ca.mtimes(self.inertia_o, m.ang))

    def variation(self, v: Motion, h: Force) -> InertiaVariation:
        """``dY = v x* Y - Y v x + [h x*]`` with ``h = Y v`` (Pinocchio's ``doYcrb``).

        Its first block column vanishes: ``dY (v', w') = (u x w', C w')`` with
        ``u = -2 h_lin`` and ``C = -[v][s] - [s][v] + [w] I_o - I_o [w] - [h_ang]``.
        """
        V, S, W = skew(v.lin), skew(self.first_moment), skew(v.ang)
        WI = ca.mtimes(W, self.inertia_o)
        C = -ca.mtimes(V, S) - ca.mtimes(S, V) + WI + WI.T - skew(h.ang)
        return InertiaVariation(-2 * h.lin, C)


@dataclass(frozen=True)
class InertiaVariation:
    """The 6x6 ``[[0, [u]x], [0, C]]`` (time derivative of a world inertia, plus [h x*])."""

    u: ca.SX
    C: ca.SX

    def __add__(self, other: InertiaVariation) -> InertiaVariation:
        return InertiaVariation(self.u + other.u, self.C + other.C)

    def apply(self, m: Motion) -> Force:
        return Force(cross(self.u, m.ang), ca.mtimes(self.C, m.ang))

    def apply_transpose(self, m: Motion) -> ca.SX:
        """Angular part of ``dY^T m`` (its linear part is zero): ``v' x u + C^T w'``."""
        return cross(m.lin, self.u) + ca.mtimes(self.C.T, m.ang)
