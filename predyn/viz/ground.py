"""The ground: a grid of lines on z = 0 under the motion."""

from __future__ import annotations

import math

import numpy as np

from predyn.viz._meshcat import geometry as mg

#: Grid line spacing (m) and colour.
SPACING = 0.25
COLOR = 0x9a9a9a


def ground_grid(xy_min: np.ndarray, xy_max: np.ndarray, spacing: float = SPACING,
                margin: float = 1.0) -> mg.LineSegments:
    """Grid lines on the plane z = 0 covering the box [xy_min, xy_max] (m) plus ``margin``.

    Lines lie on multiples of ``spacing``, so a step's length can be read off the grid.
    """
    lo = np.floor((np.asarray(xy_min, dtype=float)[:2] - margin) / spacing) * spacing
    hi = np.ceil((np.asarray(xy_max, dtype=float)[:2] + margin) / spacing) * spacing
    nx = int(math.floor((hi[0] - lo[0]) / spacing + 0.5)) + 1
    ny = int(math.floor((hi[1] - lo[1]) / spacing + 0.5)) + 1
    segments = []
    for x in lo[0] + spacing * np.arange(nx):
        segments += [(x, lo[1], 0.0), (x, hi[1], 0.0)]
    for y in lo[1] + spacing * np.arange(ny):
        segments += [(lo[0], y, 0.0), (hi[0], y, 0.0)]
    points = np.asarray(segments, dtype=np.float32).T
    return mg.LineSegments(mg.PointsGeometry(points), mg.LineBasicMaterial(color=COLOR))
