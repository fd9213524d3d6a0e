"""An OpenSim model (``.osim``, OpenSim 4 XML) of a predyn skeleton, written without OpenSim.

Bodies carry the segments' masses, centres of mass and inertias (about the centre of mass, in
the body frame, kg m^2) and the visual shapes of the URDF (boxes, cylinders, spheres); each
chain of 1-DOF joints becomes one ``CustomJoint`` whose coordinates have the predyn DOF names,
axes and ranges (see :mod:`predyn.export.segments`). The model stands in OpenSim's y-up ground
(:mod:`predyn.export.opensim_frame`): the root joint's parent frame is rotated by -90 deg about
x, so the generalized coordinates, and therefore any ``.mot`` of predyn's q, are unchanged.
Virtual markers (:mod:`predyn.export.markers`) are written into the model's MarkerSet.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from predyn.atomic import atomic_write_text
from predyn.export.markers import Marker
from predyn.export.opensim_frame import R_OPENSIM_WORLD
from predyn.export.segments import Segment, segments
from predyn.skeleton import Skeleton


def _vec(values: np.ndarray) -> str:
    return " ".join(f"{float(x):.12g}" for x in np.ravel(values))


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrib: str) -> ET.Element:
    el = ET.SubElement(parent, tag, attrib)
    if text is not None:
        el.text = text
    return el


def _offset_frame(parent: ET.Element, name: str, socket: str, placement: pin.SE3) -> ET.Element:
    frame = _sub(parent, "PhysicalOffsetFrame", name=name)
    _sub(frame, "socket_parent", socket)
    _sub(frame, "translation", _vec(placement.translation))
    # OpenSim's orientation: body-fixed X-Y-Z Euler angles (rad)
    _sub(frame, "orientation", _vec(Rotation.from_matrix(placement.rotation).as_euler("XYZ")))
    return frame


def _complete_axes(axes: list[np.ndarray]) -> list[np.ndarray]:
    """Three independent rotation axes: the given ones, then unit vectors completing them."""
    out = list(axes)
    for e in np.eye(3):
        if len(out) == 3:
            break
        trial = np.array(out + [e])
        if np.linalg.matrix_rank(trial, tol=1e-6) == len(out) + 1:
            out.append(e)
    return out


def _transform_axis(parent: ET.Element, name: str, axis: np.ndarray,
                    coordinate: str | None) -> None:
    ta = _sub(parent, "TransformAxis", name=name)
    _sub(ta, "coordinates", coordinate or "")
    _sub(ta, "axis", _vec(axis))
    fn = _sub(ta, "function")
    if coordinate:
        _sub(_sub(fn, "LinearFunction"), "coefficients", "1 0")
    else:
        _sub(_sub(fn, "Constant"), "value", "0")


def _joint(jointset: ET.Element, seg: Segment) -> None:
    joint = _sub(jointset, "CustomJoint", name=seg.joint)
    parent_path = "/ground" if seg.parent == "ground" else f"/bodyset/{seg.parent}"
    _sub(joint, "socket_parent_frame", f"{seg.parent}_offset")
    _sub(joint, "socket_child_frame", f"{seg.body}_offset")
    coords = _sub(joint, "coordinates")
    for ax in seg.axes:
        c = _sub(coords, "Coordinate", name=ax.name)
        _sub(c, "default_value", "0")
        lo = ax.lower if np.isfinite(ax.lower) else -1e3
        hi = ax.upper if np.isfinite(ax.upper) else 1e3
        _sub(c, "range", _vec([lo, hi]))
        _sub(c, "clamped", "false")
        _sub(c, "locked", "false")
    frames = _sub(joint, "frames")
    placement = seg.placement
    if seg.parent == "ground":
        placement = pin.SE3(R_OPENSIM_WORLD, np.zeros(3)) * placement
    _offset_frame(frames, f"{seg.parent}_offset", parent_path, placement)
    _offset_frame(frames, f"{seg.body}_offset", f"/bodyset/{seg.body}", pin.SE3.Identity())
    st = _sub(joint, "SpatialTransform")
    rot = [a for a in seg.axes if a.kind == "rotation"]
    trans = [a for a in seg.axes if a.kind == "translation"]
    rot_axes = _complete_axes([a.axis for a in rot])
    for k in range(3):
        _transform_axis(st, f"rotation{k + 1}", rot_axes[k], rot[k].name if k < len(rot) else None)
    trans_axes = _complete_axes([a.axis for a in trans])
    for k in range(3):
        _transform_axis(st, f"translation{k + 1}", trans_axes[k],
                        trans[k].name if k < len(trans) else None)


def _geometry(owner: ET.Element, geom: pin.GeometryObject) -> None:
    shape = geom.geometry
    kind = type(shape).__name__
    placement = geom.placement
    if kind == "Box":
        tag, props = "Brick", {"half_lengths": _vec(shape.halfSide)}
    elif kind == "Cylinder":
        # OpenSim's cylinder lies along its y axis, coal's along z: turn y onto z.
        placement = placement * pin.SE3(pin.utils.rotate("x", np.pi / 2), np.zeros(3))
        tag, props = "Cylinder", {"radius": f"{shape.radius:.12g}",
                                  "half_height": f"{shape.halfLength:.12g}"}
    elif kind == "Sphere":
        tag, props = "Sphere", {"radius": f"{shape.radius:.12g}"}
    else:
        return  # meshes: no file to point OpenSim to
    frame = _offset_frame(owner, f"{geom.name}_frame", "..", placement)
    attached = _sub(frame, "attached_geometry")
    g = _sub(attached, tag, name=geom.name)
    _sub(g, "socket_frame", "..")
    appearance = _sub(g, "appearance")
    _sub(appearance, "opacity", f"{geom.meshColor[3]:.3g}")
    _sub(appearance, "color", " ".join(f"{c:.4g}" for c in geom.meshColor[:3]))
    for key, value in props.items():
        _sub(g, key, value)


def osim_text(skeleton: Skeleton, markers: list[Marker], name: str | None = None) -> str:
    """The ``.osim`` XML of ``skeleton`` with ``markers`` in its MarkerSet."""
    segs = segments(skeleton)
    doc = ET.Element("OpenSimDocument", Version="40000")
    m = _sub(doc, "Model", name=name or (skeleton.path.stem if skeleton.path else "predyn"))
    _sub(m, "credits", "written by predyn from a Pinocchio model")
    _sub(m, "length_units", "meters")
    _sub(m, "force_units", "N")
    _sub(m, "gravity", _vec(R_OPENSIM_WORLD @ skeleton.gravity))
    bodyset = _sub(_sub(m, "BodySet", name="bodyset"), "objects")
    geoms = skeleton.visual_model.geometryObjects if skeleton.visual_model else []
    for seg in segs:
        body = _sub(bodyset, "Body", name=seg.body)
        comps = _sub(body, "components")
        for geom in geoms:
            if geom.parentJoint == seg.joint_ids[-1]:
                _geometry(comps, geom)
        inertia = seg.inertia
        _sub(body, "mass", f"{inertia.mass:.12g}")
        _sub(body, "mass_center", _vec(inertia.lever))
        I = inertia.inertia
        _sub(body, "inertia", _vec([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]]))
    jointset = _sub(_sub(m, "JointSet", name="jointset"), "objects")
    for seg in segs:
        _joint(jointset, seg)
    markerset = _sub(_sub(m, "MarkerSet", name="markerset"), "objects")
    for mk in markers:
        el = _sub(markerset, "Marker", name=mk.name)
        _sub(el, "socket_parent_frame", f"/bodyset/{mk.body}")
        _sub(el, "location", _vec(mk.location))
        _sub(el, "fixed", "false")
    ET.indent(doc)
    return '<?xml version="1.0" encoding="UTF-8" ?>\n' + ET.tostring(doc, encoding="unicode") \
        + "\n"


def write_osim(path: Path, skeleton: Skeleton, markers: list[Marker]) -> Path:
    """Write the model atomically."""
    return atomic_write_text(path, osim_text(skeleton, markers))
