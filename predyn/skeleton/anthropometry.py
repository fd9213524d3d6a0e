"""Segment inertia parameters (de Leva 1996) and the mass-property algebra used to build models.

All figures of the reference subject come from

    de Leva P. (1996) "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
    J. Biomech. 29(9):1223-1230, Table 4 (males).

Lengths scale with
stature, masses with body mass (geometric similarity); CoM positions and radii of gyration are
fractions of the segment length and therefore scale with it.

Radii of gyration: de Leva's *sagittal* radius is about the sagittal (antero-posterior) axis,
the *transverse* radius about the transverse (medio-lateral) axis and the *longitudinal* radius
about the long axis of the segment. In predyn's world frame (x forward, y left, z up) a
segment that stands vertical therefore has ``Ixx = m (r_sag L)^2``, ``Iyy = m (r_trans L)^2``,
``Izz = m (r_long L)^2``. (Check: the trunk, wider than deep, has r_sag > r_trans; the head,
deeper than wide, has r_trans > r_sag.)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from predyn.errors import InputError

# de Leva (1996) reference subject (male): stature and body mass.
REFERENCE_STATURE = 1.741  # m
REFERENCE_MASS = 73.0  # kg

#: Accepted stature (m) and body mass (kg) of a subject: the one definition, read by
#: :func:`check_subject` (model generation) and by the walk config's ``subject`` schema.
#: de Leva's parameters come from Zatsiorsky-Seluyanov's young adults (males 1.741 m, 73.0 kg;
#: females 1.735 m, 61.9 kg; de Leva 1996), and scaling them geometrically is an
#: extrapolation for anyone else. The bounds are not a sample's spread but plausibility limits
#: that keep every adult: national mean adult statures lie within 1.5-1.8 m (NCD Risk Factor
#: Collaboration 2016, "A century of trends in adult human height", eLife 5:e13410), so
#: 1.0-2.5 m leaves room for the extremes of stature and 20-250 kg for those of body mass;
#: outside them a typo (a stature in cm, a mass in lb) is far more likely than a subject.
STATURE_RANGE = (1.0, 2.5)  # m
MASS_RANGE = (20.0, 250.0)  # kg


@dataclass(frozen=True)
class SegmentParameters:
    """One row of de Leva's Table 4 (males).

    Attributes:
        name: segment name.
        endpoints: the landmarks (proximal -> distal) that define its length.
        length: length of the reference subject (m).
        mass_fraction: segment mass / body mass (0..1).
        com_fraction: CoM distance from the proximal endpoint / length.
        r_sag, r_trans, r_long: radii of gyration about the sagittal (antero-posterior),
            transverse (medio-lateral) and longitudinal axes, / length.
    """

    name: str
    endpoints: str
    length: float
    mass_fraction: float
    com_fraction: float
    r_sag: float
    r_trans: float
    r_long: float

    def scaled_length(self, stature: float) -> float:
        return self.length * stature / REFERENCE_STATURE

    def mass(self, body_mass: float) -> float:
        return self.mass_fraction * body_mass


def _row(name: str, endpoints: str, length: float, pct: float, com: float,
         r_sag: float, r_trans: float, r_long: float) -> SegmentParameters:
    return SegmentParameters(name, endpoints, length, pct / 100.0, com, r_sag, r_trans, r_long)


# de Leva 1996, Table 4, males. CoM and radii as fractions of the length, from the proximal
# endpoint listed first.
DE_LEVA_MALE: dict[str, SegmentParameters] = {
    p.name: p for p in (
        _row("head_neck", "vertex -> C7", 0.2429, 6.94, 0.5002, 0.303, 0.315, 0.261),
        _row("trunk", "C7 -> mid-hip joint centre", 0.6033, 43.46, 0.5138, 0.328, 0.306, 0.169),
        _row("upper_trunk", "C7 -> xiphoid", 0.2421, 15.96, 0.5066, 0.505, 0.320, 0.465),
        _row("mid_trunk", "xiphoid -> omphalion", 0.2155, 16.33, 0.4502, 0.482, 0.383, 0.468),
        _row("lower_trunk", "omphalion -> mid-hip joint centre", 0.1457, 11.17, 0.6115,
             0.615, 0.551, 0.587),
        _row("upper_arm", "shoulder JC -> elbow JC", 0.2817, 2.71, 0.5772, 0.285, 0.269, 0.158),
        _row("forearm", "elbow JC -> wrist JC", 0.2689, 1.62, 0.4574, 0.276, 0.265, 0.121),
        _row("hand", "wrist JC -> 3rd metacarpale", 0.0862, 0.61, 0.7900, 0.628, 0.513, 0.401),
        _row("thigh", "hip JC -> knee JC", 0.4222, 14.16, 0.4095, 0.329, 0.329, 0.149),
        _row("shank", "knee JC -> lateral malleolus", 0.4340, 4.33, 0.4459, 0.255, 0.249, 0.103),
        _row("foot", "heel -> toe tip", 0.2581, 1.37, 0.4415, 0.257, 0.245, 0.124),
    )
}


def check_subject(stature: float, mass: float) -> tuple[float, float]:
    """Validate a subject; raise :class:`InputError` naming the bad parameter."""
    out = []
    for key, value, (lo, hi), unit in (("stature", stature, STATURE_RANGE, "m"),
                                        ("mass", mass, MASS_RANGE, "kg")):
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InputError(f"must be a number in {unit}, got {value!r}", key=key) from None
        if not math.isfinite(v) or v <= 0:
            raise InputError(f"must be a positive number in {unit}, got {value!r}", key=key)
        if not lo <= v <= hi:
            raise InputError(f"{v:g} {unit} is implausible for an adult; expected {lo:g}..{hi:g}",
                             key=key)
        out.append(v)
    return out[0], out[1]


# ---------------------------------------------------------------------------------------------
# Mass properties


@dataclass(frozen=True)
class MassPiece:
    """A rigid lump of mass: mass (kg), CoM (3, m) and inertia about the CoM (3x3, kg m^2),
    all expressed in world-aligned axes of the standing posture."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray

    @staticmethod
    def make(mass: float, com: Sequence[float], inertia_diag: Sequence[float]) -> MassPiece:
        return MassPiece(float(mass), np.asarray(com, dtype=float),
                         np.diag(np.asarray(inertia_diag, dtype=float)))

    def mirrored(self) -> MassPiece:
        """Reflection y -> -y: CoM y negated, I -> S I S with S = diag(1, -1, 1)."""
        s = np.array([1.0, -1.0, 1.0])
        return MassPiece(self.mass, self.com * s, self.inertia * np.outer(s, s))

    def scaled(self, factor: float) -> MassPiece:
        """Same shape, mass (and inertia) times ``factor``."""
        return MassPiece(self.mass * factor, self.com.copy(), self.inertia * factor)


def _steiner(mass: float, d: np.ndarray) -> np.ndarray:
    """Parallel-axis term m (|d|^2 I - d d^T)."""
    return mass * (float(d @ d) * np.eye(3) - np.outer(d, d))


def combine(pieces: Iterable[MassPiece]) -> MassPiece:
    """Lump rigidly attached pieces into one (mass, CoM, inertia about the joint CoM)."""
    pieces = list(pieces)
    m = sum(p.mass for p in pieces)
    if m <= 0:
        raise ValueError("cannot combine pieces of zero total mass")
    c = sum(p.mass * p.com for p in pieces) / m
    inertia = sum(p.inertia + _steiner(p.mass, p.com - c) for p in pieces)
    return MassPiece(m, c, inertia)


def distribute_inertia(total_mass: float, target_diag: Sequence[float],
                       parts: Sequence[tuple[float, Sequence[float]]]) -> list[MassPiece]:
    """Split a segment into parts of given masses and CoMs so that, locked together, they have
    the segment's principal moments ``target_diag`` (about their joint CoM, world axes).

    Every part gets the same radius of gyration per axis, ``I_part,a = m_part k_a`` with
    ``k_a = (target_a - sum_i m_i (|d_i|^2 - d_ia^2)) / M``: the parallel-axis terms of the
    parts' offsets d_i take their share first. Raises ValueError if the offsets alone already
    exceed a target (the split is too coarse for the segment).
    """
    masses = np.array([m for m, _ in parts], dtype=float)
    coms = np.array([c for _, c in parts], dtype=float)
    M = float(masses.sum())
    if not math.isclose(M, total_mass, rel_tol=1e-12):
        raise ValueError("part masses do not add up to the segment mass")
    c = (masses[:, None] * coms).sum(axis=0) / M
    d = coms - c
    spread = np.array([sum(mi * (float(di @ di) - di[a] ** 2)
                           for mi, di in zip(masses, d, strict=True)) for a in range(3)])
    k = (np.asarray(target_diag, dtype=float) - spread) / M
    if np.any(k <= 0):
        raise ValueError("segment split leaves no inertia for its parts")
    return [MassPiece(float(mi), ci.copy(), np.diag(mi * k))
            for mi, ci in zip(masses, coms, strict=True)]


def linear_density_split(com_fraction: float, cuts: Sequence[float]) -> list[tuple[float, float]]:
    """Cut a segment [0, 1] (proximal -> distal) at ``cuts`` under a linear mass density
    rho(s) = a + b s fitted to the segment's CoM fraction (integral 1, first moment = CoM).

    Returns one (mass fraction, CoM fraction along the segment) per piece.
    """
    b = 12.0 * (com_fraction - 0.5)
    a = 1.0 - b / 2.0
    if a < 0 or a + b < 0:
        raise ValueError("CoM fraction too far from the middle for a linear density")
    edges = [0.0, *cuts, 1.0]
    out = []
    for s0, s1 in zip(edges[:-1], edges[1:], strict=True):
        m = a * (s1 - s0) + b * (s1 ** 2 - s0 ** 2) / 2.0
        first = a * (s1 ** 2 - s0 ** 2) / 2.0 + b * (s1 ** 3 - s0 ** 3) / 3.0
        out.append((m, first / m))
    return out
