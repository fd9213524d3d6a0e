"""Animation frames: a solution resampled at a uniform frame rate for playback.

The collocation points of a :class:`~predyn.solution.Solution` (nodes and midpoints, possibly
non-uniform in time) are not what a player wants: it wants one pose every 1/fps seconds. This
module evaluates the motion at those instants (the solution's own interpolant where q is
Euclidean, Pinocchio's geodesic interpolation between points otherwise) and the side quantities
that the viewer draws (forces at the feet, centre of mass).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from predyn.errors import InputError

if TYPE_CHECKING:
    from predyn.solution import Solution

#: Default playback rate (frames per second).
DEFAULT_FPS = 60.0

_GRF = re.compile(r"^grf_(\w+)$")


@dataclass
class Frames:
    """A motion at uniform frames.

    Attributes:
        times: (n,) solution times of the frames (s), from the first to the last point.
        q: (nq, n) configurations at the frames.
        fps: the exact rate of the frames, (n - 1) / duration (1/s); the clip's frame k plays
            at ``k / fps`` seconds after its start.
        forces: side -> ((3, n) ground reaction force (N, world frame), (3, n) centre of
            pressure (m, world frame)), from the solution's ``grf_<side>``/``cop_<side>`` extras.
    """

    times: np.ndarray
    q: np.ndarray
    fps: float
    forces: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)

    @property
    def count(self) -> int:
        return int(self.times.size)

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0])

    def clip_time(self, k: int) -> float:
        """Seconds after the clip's start at which frame ``k`` plays."""
        return k / self.fps


def frame_times(t0: float, t1: float, fps: float = DEFAULT_FPS) -> np.ndarray:
    """Uniform instants from ``t0`` to ``t1`` inclusive, about ``fps`` per second (s).

    The count is rounded so that both ends are frames; the rate is then (n - 1) / (t1 - t0).
    """
    if not fps > 0:
        raise ValueError(f"fps must be positive, got {fps}")
    duration = t1 - t0
    n = max(2, int(math.ceil(duration * fps - 1e-9)) + 1)
    return np.linspace(t0, t1, n)


def sample_frames(solution: Solution, model: pin.Model, fps: float = DEFAULT_FPS) -> Frames:
    """Resample ``solution`` (a :class:`~predyn.solution.Solution` of ``model``) at ``fps``.

    Raises:
        InputError: the solution's q does not have the model's nq rows.
    """
    if solution.q.shape[0] != model.nq:
        raise InputError(f"the solution has {solution.q.shape[0]} coordinates but its model "
                         f"has nq = {model.nq}", file=str(solution.model_path))
    t = np.asarray(solution.t, dtype=float)
    times = frame_times(float(t[0]), float(t[-1]), fps)
    if model.nq == model.nv and t.size >= 3:
        q = solution.sample(times)["q"]
    else:
        q = _geodesic(model, t, np.asarray(solution.q), times)
    rate = (times.size - 1) / max(times[-1] - times[0], 1e-12)
    forces = {}
    for name in sorted(solution.extras):
        m = _GRF.match(name)
        if not m or f"cop_{m.group(1)}" not in solution.extras:
            continue
        grf = _interp_rows(times, t, solution.extras[name])
        cop = _interp_rows(times, t, solution.extras[f"cop_{m.group(1)}"])
        forces[m.group(1)] = (grf, cop)
    return Frames(times=times, q=q, fps=float(rate), forces=forces)


def _interp_rows(times: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Piecewise-linear rows of ``y`` (n, M) at ``times``: no overshoot at contact jumps."""
    y = np.asarray(y, dtype=float)
    return np.vstack([np.interp(times, t, row) for row in y])


def _geodesic(model: pin.Model, t: np.ndarray, q: np.ndarray, times: np.ndarray) -> np.ndarray:
    """Configurations at ``times`` by Pinocchio's interpolation between neighbouring points
    (for quaternion roots, where q and v differ in size)."""
    out = np.empty((model.nq, times.size))
    k = np.clip(np.searchsorted(t, times, side="right") - 1, 0, max(t.size - 2, 0))
    for i, (ti, ki) in enumerate(zip(times, k, strict=True)):
        if t.size == 1:
            out[:, i] = q[:, 0]
            continue
        h = t[ki + 1] - t[ki]
        u = float(np.clip((ti - t[ki]) / h, 0.0, 1.0)) if h > 0 else 0.0
        out[:, i] = pin.interpolate(model, q[:, ki], q[:, ki + 1], u)
    return out


def center_of_mass_path(model: pin.Model, q: np.ndarray) -> np.ndarray:
    """(3, n) whole-body centre of mass at each column of ``q`` (m, world frame)."""
    data = model.createData()
    return np.column_stack([pin.centerOfMass(model, data, q[:, i]) for i in range(q.shape[1])])
