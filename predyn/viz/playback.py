"""A solution as a meshcat scene with one animation clip: the skeleton, the ground, force arrows
at the feet and, optionally, the centre-of-mass trail.

Scene layout (meshcat paths)::

    /meshcat/predyn                      shifted by -centre, so the camera's orbit target
                                         (three.js' origin) is the middle of the motion
    /meshcat/predyn/ground               grid on z = 0
    /meshcat/predyn/skeleton/<visual>    one node per visual, animated with oMg(q(t))
    /meshcat/predyn/grf/<side>/shaft     force arrows (ground reaction at the centre of
    /meshcat/predyn/grf/<side>/head      pressure), animated position/orientation/scale/visible
    /meshcat/predyn/com/trail            the centre-of-mass path (a line), with --com-trail
    /meshcat/predyn/com/marker           a ball at the current centre of mass

Coordinates under ``/meshcat/predyn`` are the model's world frame (m, z up). meshcat's own
grid and axes (at three.js' origin) are hidden, since they would no longer mark the world's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from predyn.errors import InputError
from predyn.skeleton import Skeleton
from predyn.viz._meshcat import geometry as mg
from predyn.viz._meshcat import meshcat
from predyn.viz.arrows import COLORS, OTHER_COLOR, ArrowStyle, arrow_parts, arrow_track
from predyn.viz.clip import Clip
from predyn.viz.frames import DEFAULT_FPS, Frames, center_of_mass_path, sample_frames
from predyn.viz.ground import ground_grid
from predyn.viz.scene import Placements, SkeletonScene
from predyn.viz.shapes import material

if TYPE_CHECKING:
    from predyn.solution import Solution

ROOT = "/meshcat/predyn"
COM_COLOR = 0x20a040
#: Camera direction from the centre of the motion (world frame: x forward, y left, z up):
#: from the right side, a little in front and above.
CAMERA_DIRECTION = np.array([0.45, -1.0, 0.35])
#: Camera distance from the centre, in radii of the ball that holds the whole motion
#: (meshcat's camera has a 75 deg vertical field of view).
CAMERA_DISTANCE = 1.7


@dataclass
class Playback:
    """Everything a page needs to play one solution, ready to be sent to a meshcat window."""

    skeleton: Skeleton
    frames: Frames
    scene: SkeletonScene
    placements: Placements
    clip: Clip
    center: np.ndarray
    radius: float
    arrow_style: ArrowStyle
    com: np.ndarray | None = None
    title: str = "predyn"
    #: the surface walked on (``summary["ground"]``; None: the floor z = 0)
    ground: dict | None = None

    @classmethod
    def from_solution(cls, solution: Solution, *, fps: float = DEFAULT_FPS, com_trail: bool = False,
                      arrow_style: ArrowStyle | None = None) -> Playback:
        """Load the solution's model and build the clip.

        Raises:
            InputError: the solution names no model, the model file is missing or unreadable,
                or the solution does not fit the model.
        """
        if not solution.model_path:
            raise InputError("the solution names no model (model_path is empty); "
                             "cannot play it back")
        skeleton = Skeleton.from_urdf(solution.model_path, root=solution.root)
        frames = sample_frames(solution, skeleton.model, fps)
        scene = SkeletonScene(skeleton)
        placements = scene.placements(frames.q)
        style = arrow_style or ArrowStyle()
        com = center_of_mass_path(skeleton.model, frames.q) if com_trail else None
        clip = Clip(frames.fps, frames.count)
        for name in scene.names:
            clip.set_poses(f"{ROOT}/skeleton/{name}", placements.positions[name],
                           placements.quaternions[name])
        weight = _arrow_weight(skeleton)
        for side, (grf, cop) in frames.forces.items():
            track = arrow_track(grf, cop, weight, style)
            base = f"{ROOT}/grf/{side}"
            clip.set_poses(f"{base}/shaft", track.shaft_position, track.quaternion)
            clip.set_scales(f"{base}/shaft", track.shaft_scale)
            clip.set_visible(f"{base}/shaft", track.visible)
            clip.set_poses(f"{base}/head", track.head_position, track.quaternion)
            clip.set_scales(f"{base}/head", track.head_scale)
            clip.set_visible(f"{base}/head", track.visible)
        if com is not None:
            clip.set_positions(f"{ROOT}/com/marker", com.T)
        lo, hi = _bounds(placements, scene.radii)
        lo[2] = min(lo[2], 0.0)
        center = 0.5 * (lo + hi)
        radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.3)
        name = skeleton.path.stem if skeleton.path else "predyn"
        return cls(skeleton=skeleton, frames=frames, scene=scene, placements=placements,
                   clip=clip, center=center, radius=radius, arrow_style=style, com=com,
                   title=f"predyn: {name}", ground=solution.summary.get("ground"))

    # -- sending ------------------------------------------------------------------------------
    def load(self, vis: meshcat.Visualizer, *, play: bool = True,
             repetitions: float = math.inf) -> None:
        """Send the scene and the clip to ``vis``; the clip loops ``repetitions`` times
        (forever by default) and starts playing if ``play``."""
        vis["/Grid"].set_property("visible", False)
        vis["/Axes"].set_property("visible", False)
        shift = np.eye(4)
        shift[:3, 3] = -self.center
        vis[ROOT].set_transform(shift)
        lo = self.center - self.radius
        hi = self.center + self.radius
        vis[f"{ROOT}/ground"].set_object(ground_grid(lo, hi, ground=self.ground))
        for name, obj in zip(self.scene.names, self.scene.objects, strict=True):
            node = vis[f"{ROOT}/skeleton/{name}"]
            node.set_object(obj)
            node.set_transform(_matrix(self.placements.positions[name][0],
                                       self.placements.quaternions[name][0]))
        self._load_arrows(vis)
        if self.com is not None:
            trail = mg.Line(mg.PointsGeometry(self.com.astype(np.float32)),
                            mg.LineBasicMaterial(color=COM_COLOR))
            vis[f"{ROOT}/com/trail"].set_object(trail)
            marker = vis[f"{ROOT}/com/marker"]
            marker.set_object(mg.Sphere(0.025), material((0.12, 0.63, 0.25, 1.0)))
            marker.set_transform(_matrix(self.com[:, 0], np.array([0, 0, 0, 1.0])))
        self._place_camera(vis)
        vis.set_animation(self.clip.animation, play=play, repetitions=repetitions)

    def _load_arrows(self, vis: meshcat.Visualizer) -> None:
        weight = _arrow_weight(self.skeleton)
        for side, (grf, cop) in self.frames.forces.items():
            shaft, head = arrow_parts(COLORS.get(side, OTHER_COLOR), self.arrow_style)
            track = arrow_track(grf[:, :1], cop[:, :1], weight, self.arrow_style)
            for part, obj, pos, scale in (("shaft", shaft, track.shaft_position,
                                           track.shaft_scale),
                                          ("head", head, track.head_position,
                                           track.head_scale)):
                node = vis[f"{ROOT}/grf/{side}/{part}"]
                node.set_object(obj)
                node.set_transform(_matrix(pos[0], track.quaternion[0], scale[0]))
                node.set_property("visible", bool(track.visible[0]))

    def _place_camera(self, vis: meshcat.Visualizer) -> None:
        d = CAMERA_DIRECTION / np.linalg.norm(CAMERA_DIRECTION) * CAMERA_DISTANCE * self.radius
        # the camera node lives in three.js' frame (y up): (x, y, z)_world -> (x, z, -y)
        vis["/Cameras/default/rotated/<object>"].set_property(
            "position", [float(d[0]), float(d[2]), float(-d[1])])


def _bounds(placements: Placements, radii: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Corners of a box that holds every shape over the whole motion (m)."""
    lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
    for pos, r in zip(placements.positions.values(), radii, strict=True):
        lo = np.minimum(lo, pos.min(axis=0) - r)
        hi = np.maximum(hi, pos.max(axis=0) + r)
    if not np.all(np.isfinite(lo)):
        return np.zeros(3), np.zeros(3)
    return lo, hi


def _arrow_weight(skeleton: Skeleton) -> float:
    """The body weight (N) the force arrows are measured in: the model's m |g| (kept above
    zero, so that a massless or weightless model still draws finite arrows)."""
    return max(skeleton.body_weight, 1e-9)


def _matrix(position: np.ndarray, quaternion: np.ndarray,
            scale: np.ndarray | None = None) -> np.ndarray:
    """4x4 transform from a position, a unit quaternion [x, y, z, w] and a per-axis scale."""
    rot = pin.Quaternion(np.asarray(quaternion, dtype=float)).toRotationMatrix()
    m = np.eye(4)
    m[:3, :3] = rot * (np.ones(3) if scale is None else np.asarray(scale))[None, :]
    m[:3, 3] = position
    return m
