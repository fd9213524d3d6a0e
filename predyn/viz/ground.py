"""The ground: a grid of lines on the surface the motion was predicted on.

The surface comes from the solution's ``summary["ground"]`` (``{"kind": "flat"}``,
``{"kind": "incline", "angle_deg": a, "level": z0}`` or ``{"kind": "stairs", "rise": r,
"going": g, "count": n, "start": x0, "level": z0}``, as the contact element described it);
the viewer reads only that description, never the task. Lines along y lie at constant x; lines
along x follow the surface's profile, risers included.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from predyn.viz._meshcat import geometry as mg

#: Grid line spacing (m) and colour.
SPACING = 0.25
COLOR = 0x9a9a9a
#: Spacing (m) of the points of a line along x on a surface that is not flat.
PROFILE_STEP = 0.01


def surface_height(ground: Mapping[str, object] | None) -> Callable[[np.ndarray], np.ndarray]:
    """h(x) (m) of a ground description (the surface of ``predyn.task.contact.ground``; a
    test checks that both agree). None or an unknown kind: the floor z = 0."""
    g = dict(ground or {})
    kind = g.get("kind", "flat")
    level = float(g.get("level", 0.0))
    if kind == "incline":
        slope = math.tan(math.radians(float(g["angle_deg"])))
        return lambda x: level + slope * np.asarray(x, float)
    if kind == "stairs":
        rise, going = float(g["rise"]), float(g["going"])
        count, start = int(g.get("count", 1)), float(g.get("start", 0.0))
        return lambda x: level + rise * np.clip(
            np.floor((np.asarray(x, float) - start) / going) + 1, 0, count)
    return lambda x: np.full_like(np.asarray(x, float), level)


def ground_grid(xy_min: np.ndarray, xy_max: np.ndarray, spacing: float = SPACING,
                margin: float = 1.0,
                ground: Mapping[str, object] | None = None) -> mg.LineSegments:
    """Grid lines on the ground covering the box [xy_min, xy_max] (m) plus ``margin``.

    Lines lie on multiples of ``spacing``, so a step's length can be read off the grid. On
    flat ground every line is one segment on z = level; elsewhere the lines along x are
    polylines through the surface every :data:`PROFILE_STEP` m.
    """
    h = surface_height(ground)
    flat = (ground or {}).get("kind", "flat") == "flat"
    lo = np.floor((np.asarray(xy_min, dtype=float)[:2] - margin) / spacing) * spacing
    hi = np.ceil((np.asarray(xy_max, dtype=float)[:2] + margin) / spacing) * spacing
    nx = int(math.floor((hi[0] - lo[0]) / spacing + 0.5)) + 1
    ny = int(math.floor((hi[1] - lo[1]) / spacing + 0.5)) + 1
    segments = []
    for x in lo[0] + spacing * np.arange(nx):
        z = float(h(np.array([x]))[0])
        segments += [(x, lo[1], z), (x, hi[1], z)]
    xs = np.array([lo[0], hi[0]]) if flat else np.arange(lo[0], hi[0] + 1e-9, PROFILE_STEP)
    zs = h(xs)
    for y in lo[1] + spacing * np.arange(ny):
        for k in range(xs.size - 1):
            segments += [(xs[k], y, zs[k]), (xs[k + 1], y, zs[k + 1])]
    points = np.asarray(segments, dtype=np.float32).T
    return mg.LineSegments(mg.PointsGeometry(points), mg.LineBasicMaterial(color=COLOR))
