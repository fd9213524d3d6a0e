r"""The ground a contact element stands on: its height and its frame.

A ground is a surface z = h(x, y) (m, world frame: x forward, y left, z up) whose loaded
parts are planes. Each kind gives

* ``height(x, y)``: h, the surface under (x, y); a stance point stands on it,
  ``z_p = h(x_p, y_p)``;
* ``envelope(x, y)``: a smooth height at or above h, for the no-penetration and clearance
  rows of unloaded points, ``z_p >= envelope(x_p, y_p)`` (equal to h where h is smooth; over
  the edge of a step it rounds the nosing from above, so that the rows stay twice
  differentiable and never let a point into the step);
* ``frame``: R (3 x 3), columns (t_1, t_2, n), the tangents and the outward normal of the
  loaded surface. Contact forces are unknowns in this frame, ``f_world = R f``, so that the
  normal force is ``f[2] >= 0`` and the friction pyramid ``|f[0]|, |f[1]| <= mu f[2]`` stay
  bounds and linear rows on every kind of ground.

The loaded surface has one normal everywhere (a flat floor, a plane, the horizontal treads of
a stair whose risers carry no load): R is constant.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np


class Ground(ABC):
    """A surface z = h(x, y) with one normal on its loaded parts (see the module docstring)."""

    kind: str

    @abstractmethod
    def height(self, x: Any, y: Any) -> Any:
        """h(x, y) (m); numpy or CasADi arguments."""

    def envelope(self, x: Any, y: Any) -> Any:
        """A smooth height >= h(x, y) (m) for the rows of unloaded points; h by default."""
        return self.height(x, y)

    @property
    @abstractmethod
    def frame(self) -> np.ndarray:
        """(3, 3) R, columns (t_1, t_2, n): world components of the contact frame."""

    def tread(self, x: float) -> tuple[float, float]:
        """The x-span (m) of the loaded plane under x, where a stance point may stand."""
        return -np.inf, np.inf

    def stance_height(self, x: Any, y: Any, anchor: np.ndarray) -> Any:
        """h under a stance point at (x, y) whose run the guess anchors at ``anchor`` (m):
        h(x, y) where the loaded surface is one plane."""
        return self.height(x, y)

    def describe(self) -> dict[str, object]:
        """A JSON-able description (stored with a solution; the viewer draws it)."""
        return {"kind": self.kind}


@dataclass(frozen=True)
class FlatGround(Ground):
    """The floor z = ``level`` (m). Its contact frame is the world frame."""

    level: float = 0.0
    kind = "flat"

    def height(self, x: Any, y: Any) -> Any:
        return 0.0 * x + self.level

    @property
    def frame(self) -> np.ndarray:
        return np.eye(3)

    def describe(self) -> dict[str, object]:
        return {"kind": self.kind, "level": self.level}


@dataclass(frozen=True)
class InclinedPlane(Ground):
    r"""A plane rising at ``angle`` (rad; < 0: falling) along x through z = ``level`` at x = 0.

    h(x, y) = level + x tan(angle); normal n = (-sin a, 0, cos a), t_1 = (cos a, 0, sin a)
    (up the slope), t_2 = e_y.
    """

    angle: float
    level: float = 0.0
    kind = "incline"

    def __post_init__(self) -> None:
        if not abs(self.angle) < np.radians(45):
            raise ValueError(f"an incline steeper than 45 deg is not walked, got "
                             f"{np.degrees(self.angle):.3g} deg")

    def height(self, x: Any, y: Any) -> Any:
        return self.level + x * np.tan(self.angle) + 0.0 * y

    @property
    def frame(self) -> np.ndarray:
        a = self.angle
        return np.array([[np.cos(a), 0.0, -np.sin(a)],
                         [0.0, 1.0, 0.0],
                         [np.sin(a), 0.0, np.cos(a)]])

    def describe(self) -> dict[str, object]:
        return {"kind": self.kind, "angle_deg": float(np.degrees(self.angle)),
                "level": self.level}


@dataclass(frozen=True)
class Stairs(Ground):
    r"""A flight of ``count`` steps of ``rise`` (m) and ``going`` (tread depth, m), rising along x.

    The first nosing (the edge of the first step) is at x = ``start``: the floor is at
    z = ``level`` for x < start, tread k (k = 1..count) at level + k rise for
    start + (k - 1) going <= x < start + k going, and the top landing level + count rise
    beyond. The envelope replaces each riser by a smooth ramp of width ``edge`` (m) that is
    is complete at the nosing (to 5e-5 of the rise), so it lies above the floor before each
    riser and meets the treads:

        envelope(x) = level + rise sum_k sigma((x - x_k + edge) / (edge / 10)),

    sigma the logistic function, x_k the k-th nosing.
    """

    rise: float
    going: float
    count: int = 1
    start: float = 0.0
    level: float = 0.0
    edge: float = 0.02
    kind = "stairs"

    def __post_init__(self) -> None:
        if not 0.0 < self.rise <= 0.3:
            raise ValueError(f"stair rise must be in (0, 0.3] m, got {self.rise}")
        if not 0.1 <= self.going <= 1.0:
            raise ValueError(f"stair going must be in [0.1, 1.0] m, got {self.going}")
        if self.count < 1:
            raise ValueError(f"a stair needs at least one step, got {self.count}")

    def nosings(self) -> np.ndarray:
        """x of each step's nosing (m)."""
        return self.start + self.going * np.arange(self.count)

    def tread(self, x: float) -> tuple[float, float]:
        """The x-span of the tread (or floor, or top landing) under x (m)."""
        edges = np.concatenate([[-np.inf], self.nosings(), [np.inf]])
        k = int(np.searchsorted(edges, x, side="right")) - 1
        return float(edges[k]), float(edges[k + 1])

    def height(self, x: Any, y: Any) -> Any:
        k = np.clip(np.floor((np.asarray(x, float) - self.start) / self.going) + 1, 0,
                    self.count)
        return self.level + self.rise * k + 0.0 * np.asarray(y, float)

    def stance_height(self, x: Any, y: Any, anchor: np.ndarray) -> Any:
        """The height of the tread under the run's anchor: h is piecewise constant, and the
        anchor is bounded to that tread (:meth:`tread`)."""
        return float(self.height(anchor[0], anchor[1]))

    def envelope(self, x: Any, y: Any) -> Any:
        w = self.edge / 10.0
        # the logistic function as 1/2 (1 + tanh(z / 2)): no overflow far from an edge
        tanh = ca.tanh if isinstance(x, (ca.SX, ca.MX)) else np.tanh
        steps = [0.5 * (1.0 + tanh((x - xk + self.edge) / (2 * w))) for xk in self.nosings()]
        return self.level + self.rise * sum(steps) + 0.0 * y

    @property
    def frame(self) -> np.ndarray:
        return np.eye(3)

    def describe(self) -> dict[str, object]:
        return {"kind": self.kind, "rise": self.rise, "going": self.going,
                "count": self.count, "start": self.start, "level": self.level}


def same_ground(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Whether two :meth:`Ground.describe` dicts are the same ground but for where a stair
    starts (which a walk places under its guess's feet)."""
    def key(d: dict[str, Any]) -> dict[str, Any]:
        return {k: v for k, v in d.items() if k != "start"} | {"kind": d.get("kind", "flat")}
    return key(a) == key(b)


def ground_from_description(d: dict[str, Any]) -> Ground:
    """The ground a :meth:`Ground.describe` dict stands for."""
    kind = d.get("kind", "flat")
    if kind == "flat":
        return FlatGround(float(d.get("level", 0.0)))
    if kind == "incline":
        return InclinedPlane(np.radians(float(d["angle_deg"])), float(d.get("level", 0.0)))
    if kind == "stairs":
        return Stairs(float(d["rise"]), float(d["going"]), int(d.get("count", 1)),
                      float(d.get("start", 0.0)), float(d.get("level", 0.0)))
    raise ValueError(f"unknown ground kind {kind!r}")
