"""One replayable animation clip: keyframed poses of scene nodes, in meshcat's format.

meshcat's viewer plays a :class:`meshcat.animation.Animation` with three.js's AnimationMixer:
each animated scene node has tracks (position, quaternion, scale, visible) with one key per
frame, and the page's own controls (play, pause, reset, the time slider, timeScale for speed)
act on all of them at once. Key k of every track is at ``k / fps`` seconds.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from predyn.viz._meshcat import Path as MeshcatPath
from predyn.viz._meshcat import animation as ma


class Clip:
    """Keyframes of several scene nodes at a common frame rate ``fps`` (1/s) and frame count."""

    def __init__(self, fps: float, count: int):
        self.fps = float(fps)
        self.count = int(count)
        self._frames = list(range(self.count))
        self.animation = ma.Animation(default_framerate=self.fps)

    @property
    def duration(self) -> float:
        """Length of the clip (s)."""
        return (self.count - 1) / self.fps

    def _clip(self, path: str) -> ma.AnimationClip:
        key = MeshcatPath(tuple(p for p in path.split("/") if p))
        clip = self.animation.clips.get(key)
        if clip is None:
            clip = ma.AnimationClip(fps=self.fps)
            self.animation.clips[key] = clip
        return clip

    def _track(self, path: str, prop: str, jstype: str, values: Sequence) -> None:
        if len(values) != self.count:
            raise ValueError(f"{path}.{prop}: {len(values)} keys for {self.count} frames")
        self._clip(path).tracks[prop] = ma.AnimationTrack(
            prop, jstype, frames=list(self._frames), values=list(values))

    def set_poses(self, path: str, positions: np.ndarray, quaternions: np.ndarray) -> None:
        """Node ``path`` at (n, 3) ``positions`` (m) with (n, 4) ``quaternions`` [x, y, z, w]
        (in its parent's frame)."""
        self._track(path, "position", "vector3", np.asarray(positions, dtype=float).tolist())
        self._track(path, "quaternion", "quaternion",
                    np.asarray(quaternions, dtype=float).tolist())

    def set_positions(self, path: str, positions: np.ndarray) -> None:
        """Node ``path`` at (n, 3) ``positions`` (m), orientation unchanged."""
        self._track(path, "position", "vector3", np.asarray(positions, dtype=float).tolist())

    def set_scales(self, path: str, scales: np.ndarray) -> None:
        """Node ``path`` scaled by (n, 3) ``scales`` along its own axes."""
        self._track(path, "scale", "vector3", np.asarray(scales, dtype=float).tolist())

    def set_visible(self, path: str, visible: np.ndarray) -> None:
        """Node ``path`` shown or hidden per frame (held until the next key)."""
        self._track(path, "visible", "bool", [bool(v) for v in visible])
