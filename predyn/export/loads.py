r"""Ground reaction forces for OpenSim: a ``.mot`` of forces, points, torques and the
ExternalLoads ``.xml`` that applies them to the segments.

The contact points of one segment (the foot's heel and metatarsal heads, ...) are reduced to
one wrench per segment: the force F = \sum_p f_p (N), applied at the centre of pressure
P = \sum_p x_p f_{z,p} / \sum_p f_{z,p} (m; while the segment carries less than 1 N, its
first point), and the torque T = \sum_p (x_p - P) \times f_p (N m; the free moment, plus the
small moment of friction forces about P). Applied at P with T, this wrench is exactly the
point forces' on that segment, so inverse dynamics over it reproduces predyn's tau.
All three are the ground's action on the body, in OpenSim's ground frame (y up); columns
``<body>_force_v{x,y,z}``, ``<body>_force_p{x,y,z}``, ``<body>_torque_{x,y,z}``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from predyn.atomic import atomic_write_text
from predyn.export.markers import Marker, marker_positions
from predyn.export.opensim_frame import to_opensim
from predyn.export.storage import write_storage
from predyn.skeleton import Skeleton

#: below this vertical load (N) a segment's centre of pressure is undefined.
MIN_LOAD = 1.0


@dataclass
class SegmentLoad:
    """One segment's ground reaction in predyn's world frame: (3, M) each."""

    body: str
    force: np.ndarray
    point: np.ndarray
    torque: np.ndarray


@dataclass
class ContactForces:
    """Point forces with their points, (3, M, P) each (N and m, world): the one evaluation
    of the contact points' kinematics that every reduction (per segment, per foot) shares."""

    contacts: list[Marker]
    position: np.ndarray
    force: np.ndarray


def contact_forces(skeleton: Skeleton, contacts: list[Marker], forces: np.ndarray,
                   q: np.ndarray) -> ContactForces:
    """Point forces ``forces`` (3 P, M; N, world, in ``contacts`` order) at the contact points'
    positions along the motion ``q`` (nq, M)."""
    x = marker_positions(skeleton, contacts, q)  # (3, M, P)
    f = np.asarray(forces).reshape(len(contacts), 3, -1).transpose(1, 2, 0)
    return ContactForces(list(contacts), x, f)


def segment_loads(points: ContactForces, group: Callable[[Marker], str] | None = None
                  ) -> list[SegmentLoad]:
    """Reduce the point forces to one wrench per group of points (module docstring).

    ``group(contact)`` names the wrench a point belongs to (default: its body); the C3D
    groups by foot instead, one virtual force plate per foot.
    """
    group = group or (lambda c: c.body)
    contacts, x, f = points.contacts, points.position, points.force
    out = []
    for body in dict.fromkeys(group(c) for c in contacts):
        idx = [k for k, c in enumerate(contacts) if group(c) == body]
        fp, xp = f[:, :, idx], x[:, :, idx]
        force = fp.sum(axis=2)
        fz = fp[2]
        load = fz.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            point = np.einsum("cmp,mp->cm", xp, fz) / load
        unloaded = load < MIN_LOAD
        point[:, unloaded] = xp[:, unloaded, 0]
        torque = np.cross(xp - point[:, :, None], fp, axis=0).sum(axis=2)
        out.append(SegmentLoad(body, force, point, torque))
    return out


def load_labels(body: str) -> list[str]:
    return ([f"{body}_force_v{c}" for c in "xyz"] + [f"{body}_force_p{c}" for c in "xyz"]
            + [f"{body}_torque_{c}" for c in "xyz"])


def write_loads(mot: Path, xml: Path, t: np.ndarray, loads: list[SegmentLoad]) -> list[Path]:
    """The forces ``.mot`` and the ExternalLoads ``.xml`` that names it."""
    labels, rows = [], []
    for ld in loads:
        labels += load_labels(ld.body)
        rows += [to_opensim(ld.force), to_opensim(ld.point), to_opensim(ld.torque)]
    write_storage(mot, t, labels, np.vstack(rows), in_degrees=False)
    doc = ET.Element("OpenSimDocument", Version="40000")
    el = ET.SubElement(doc, "ExternalLoads", name="externalloads")
    objects = ET.SubElement(el, "objects")
    for ld in loads:
        ef = ET.SubElement(objects, "ExternalForce", name=f"{ld.body}_ground")
        for tag, text in (("applied_to_body", ld.body), ("force_expressed_in_body", "ground"),
                          ("point_expressed_in_body", "ground"),
                          ("force_identifier", f"{ld.body}_force_v"),
                          ("point_identifier", f"{ld.body}_force_p"),
                          ("torque_identifier", f"{ld.body}_torque_"),
                          ("data_source_name", mot.name)):
            ET.SubElement(ef, tag).text = text
    ET.SubElement(el, "groups")
    ET.SubElement(el, "datafile").text = mot.name
    ET.indent(doc)
    atomic_write_text(xml, '<?xml version="1.0" encoding="UTF-8" ?>\n'
                      + ET.tostring(doc, encoding="unicode") + "\n")
    return [mot, xml]
