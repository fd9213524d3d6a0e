"""The skeleton in the scene: one meshcat object per visual, and their placements per frame.

Each visual of the skeleton's :class:`pin.GeometryModel` becomes one scene node
``<root>/skeleton/<visual name>`` holding the shape in the visual's own frame; animating the
node with Pinocchio's world placement of the visual, ``oMg(q)``, moves the shape exactly as the
model does. A model without visuals (or whose meshes could not be found) is drawn as a stick
figure: a ball at each joint and a capsule from each joint to its children.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from predyn.skeleton import Skeleton
from predyn.viz.shapes import PlacedMesh, bounding_radius, geometry_object

STICK_RADIUS = 0.02
STICK_COLOR = np.array([0.75, 0.75, 0.8, 1.0])


@dataclass
class Placements:
    """World placements of the scene's nodes over n frames: (n, 3) positions (m) and (n, 4)
    quaternions [x, y, z, w], keyed by node name."""

    positions: dict[str, np.ndarray]
    quaternions: dict[str, np.ndarray]


class SkeletonScene:
    """The drawable visuals of a skeleton, each with a unique scene-node name."""

    def __init__(self, skeleton: Skeleton):
        self.model = skeleton.model
        visuals = skeleton.visual_model
        if visuals is None or visuals.ngeoms == 0:
            visuals = stick_figure(self.model)
        self.visuals = visuals
        self.names: list[str] = []
        self.objects: list[PlacedMesh] = []
        #: bounding radius of each node's shape about its origin (m)
        self.radii: list[float] = []
        self._ids: list[int] = []
        used: set[str] = set()
        for gid, geom in enumerate(visuals.geometryObjects):
            obj = geometry_object(geom)
            if obj is None:
                continue
            name = _node_name(geom.name, used)
            used.add(name)
            self.names.append(name)
            self.objects.append(obj)
            self.radii.append(bounding_radius(geom))
            self._ids.append(gid)

    def placements(self, q: np.ndarray) -> Placements:
        """Placements of every node at each column of ``q`` (nq, n)."""
        data = self.model.createData()
        gdata = pin.GeometryData(self.visuals)
        n = q.shape[1]
        pos = {name: np.empty((n, 3)) for name in self.names}
        quat = {name: np.empty((n, 4)) for name in self.names}
        for k in range(n):
            pin.forwardKinematics(self.model, data, q[:, k])
            pin.updateGeometryPlacements(self.model, data, self.visuals, gdata)
            for name, gid in zip(self.names, self._ids, strict=True):
                m = gdata.oMg[gid]
                pos[name][k] = m.translation
                quat[name][k] = pin.Quaternion(m.rotation).coeffs()
        return Placements(positions=pos, quaternions=quat)


def stick_figure(model: pin.Model, radius: float = STICK_RADIUS) -> pin.GeometryModel:
    """Balls at the joints and capsules along the segments of ``model`` (for models without
    visuals)."""
    import coal

    gmodel = pin.GeometryModel()
    for jid in range(1, model.njoints):
        ball = pin.GeometryObject(f"{model.names[jid]}_joint", jid, pin.SE3.Identity(),
                                  coal.Sphere(1.5 * radius))
        ball.meshColor = STICK_COLOR
        gmodel.addGeometryObject(ball)
        for child in range(jid + 1, model.njoints):
            if model.parents[child] != jid:
                continue
            offset = np.asarray(model.jointPlacements[child].translation)
            length = float(np.linalg.norm(offset))
            if length < 1e-6:
                continue
            rot = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), offset / length)
            placement = pin.SE3(rot.matrix(), 0.5 * offset)
            bone = pin.GeometryObject(f"{model.names[jid]}_to_{model.names[child]}", jid,
                                      placement, coal.Capsule(radius, 0.5 * length))
            bone.meshColor = STICK_COLOR
            gmodel.addGeometryObject(bone)
    return gmodel


def _node_name(name: str, used: set[str]) -> str:
    """A scene-node name: no slashes, unique among ``used``."""
    base = re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "visual"
    out, i = base, 1
    while out in used:
        i += 1
        out = f"{base}_{i}"
    return out
