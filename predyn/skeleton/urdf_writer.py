"""A small, deterministic URDF writer (links, joints, primitive visuals, materials).

Only what the generated human models need: every link and joint frame is aligned with the
world axes in the standing posture (joint origins carry no rotation), so a joint axis is given
directly in world coordinates of the q = 0 pose. Floats are printed with a fixed format, so the
same inputs always give the same text; mirroring a value (x -> -x) mirrors its text exactly.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from predyn.skeleton.anthropometry import MassPiece
from predyn.skeleton.skeleton import twin_name

_SNAP = 1e-13  # |x| below this prints as 0 (round-off of sums that cancel exactly in theory)


def quoteattr(value: str) -> str:
    """``value`` as a double-quoted XML attribute. (Written out rather than taken from
    ``xml.sax.saxutils``, whose import pulls in urllib and http: ~30 ms of every run, measured
    with ``python -X importtime`` after predyn's other imports.)"""
    for raw, escaped in (("&", "&amp;"), ("<", "&lt;"), (">", "&gt;"), ('"', "&quot;"),
                         ("\n", "&#10;"), ("\r", "&#13;"), ("\t", "&#9;")):
        value = value.replace(raw, escaped)
    return f'"{value}"'


def fmt(x: float) -> str:
    """Fixed float format: 12 significant digits, no '-0', tiny round-off snapped to 0."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"non-finite number in URDF: {x}")
    if abs(x) < _SNAP:
        return "0"
    return f"{x:.12g}"


def fmt_vec(v: Iterable[float]) -> str:
    return " ".join(fmt(x) for x in v)


def xml_comment(text: str, indent: str = "  ") -> str:
    """An XML comment line (``--`` is not allowed inside comments)."""
    text = " ".join(text.split())
    while "--" in text:
        text = text.replace("--", "-")
    return f"{indent}<!-- {text} -->\n"


#: left_* <-> right_* (see :func:`predyn.skeleton.skeleton.twin_name`).
mirror_name = twin_name


_S = np.array([1.0, -1.0, 1.0])  # reflection y -> -y


@dataclass(frozen=True)
class Visual:
    """A primitive shape in its link's frame. ``shape`` is box (size = 3 edge lengths),
    cylinder (size = radius, length; axis along local z) or sphere (size = radius)."""

    shape: str
    size: tuple[float, ...]
    xyz: tuple[float, float, float]
    material: str
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def mirrored(self) -> Visual:
        r, p, y = self.rpy
        x, yy, z = self.xyz
        # S Rz(y) Ry(p) Rx(r) S = Rz(-y) Ry(p) Rx(-r)
        return replace(self, xyz=(x, -yy, z), rpy=(-r, p, -y))

    def shifted(self, offset: Sequence[float]) -> Visual:
        return replace(self, xyz=tuple(float(a + b) for a, b in zip(self.xyz, offset, strict=True)))

    def to_xml(self, indent: str) -> str:
        if self.shape == "box":
            geom = f'<box size="{fmt_vec(self.size)}"/>'
        elif self.shape == "cylinder":
            geom = f'<cylinder radius="{fmt(self.size[0])}" length="{fmt(self.size[1])}"/>'
        elif self.shape == "sphere":
            geom = f'<sphere radius="{fmt(self.size[0])}"/>'
        else:
            raise ValueError(f"unknown shape {self.shape!r}")
        return (f"{indent}<visual>\n"
                f'{indent}  <origin xyz="{fmt_vec(self.xyz)}" rpy="{fmt_vec(self.rpy)}"/>\n'
                f"{indent}  <geometry>{geom}</geometry>\n"
                f'{indent}  <material name="{self.material}"/>\n'
                f"{indent}</visual>\n")


@dataclass
class Link:
    """A URDF link. ``inertial`` is expressed in the link frame (CoM relative to its origin)."""

    name: str
    inertial: MassPiece | None = None
    visuals: list[Visual] = field(default_factory=list)
    comment: str = ""

    def mirrored(self) -> Link:
        return Link(mirror_name(self.name),
                    self.inertial.mirrored() if self.inertial is not None else None,
                    [v.mirrored() for v in self.visuals], self.comment)

    def to_xml(self) -> str:
        out = []
        if self.comment:
            out.append(xml_comment(self.comment))
        if self.inertial is None and not self.visuals:
            out.append(f"  <link name={quoteattr(self.name)}/>\n")
            return "".join(out)
        out.append(f"  <link name={quoteattr(self.name)}>\n")
        if self.inertial is not None:
            i = self.inertial.inertia
            out.append("    <inertial>\n"
                       f'      <origin xyz="{fmt_vec(self.inertial.com)}" rpy="0 0 0"/>\n'
                       f'      <mass value="{fmt(self.inertial.mass)}"/>\n'
                       f'      <inertia ixx="{fmt(i[0, 0])}" ixy="{fmt(i[0, 1])}" '
                       f'ixz="{fmt(i[0, 2])}" iyy="{fmt(i[1, 1])}" iyz="{fmt(i[1, 2])}" '
                       f'izz="{fmt(i[2, 2])}"/>\n'
                       "    </inertial>\n")
        for v in self.visuals:
            out.append(v.to_xml("    "))
        out.append("  </link>\n")
        return "".join(out)


@dataclass
class Joint:
    """A URDF joint: revolute, prismatic or fixed; origin relative to the parent link frame."""

    name: str
    type: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    velocity: float = 0.0
    comment: str = ""

    def mirrored(self) -> Joint:
        ax, ay, az = self.axis
        x, y, z = self.xyz
        # A rotation about a maps under y -> -y to a rotation about (-ax, ay, -az) by the same
        # angle, so a twin with the reflected axis has the same sign convention. For a
        # translation the axis itself reflects: (ax, -ay, az).
        axis = (-ax, ay, -az) if self.type == "revolute" else (ax, -ay, az)
        return replace(self, name=mirror_name(self.name), parent=mirror_name(self.parent),
                       child=mirror_name(self.child), xyz=(x, -y, z),
                       axis=tuple(0.0 if a == 0 else a for a in axis))

    def to_xml(self) -> str:
        out = []
        if self.comment:
            out.append(xml_comment(self.comment))
        out.append(f"  <joint name={quoteattr(self.name)} type={quoteattr(self.type)}>\n"
                   f"    <parent link={quoteattr(self.parent)}/>\n"
                   f"    <child link={quoteattr(self.child)}/>\n"
                   f'    <origin xyz="{fmt_vec(self.xyz)}" rpy="0 0 0"/>\n')
        if self.type != "fixed":
            out.append(f'    <axis xyz="{fmt_vec(self.axis)}"/>\n'
                       f'    <limit lower="{fmt(self.lower)}" upper="{fmt(self.upper)}" '
                       f'effort="{fmt(self.effort)}" velocity="{fmt(self.velocity)}"/>\n')
        out.append("  </joint>\n")
        return "".join(out)


def urdf_text(robot: str, materials: dict[str, tuple[float, float, float, float]],
              elements: Sequence[Link | Joint], header: str = "") -> str:
    """The URDF document: header comment, materials, then links and joints in the given order."""
    out = ['<?xml version="1.0"?>\n']
    if header:
        body = header.rstrip("\n")
        while "--" in body:
            body = body.replace("--", "-")
        out.append("<!--\n" + body + "\n-->\n")
    out.append(f"<robot name={quoteattr(robot)}>\n")
    for name, rgba in materials.items():
        out.append(f'  <material name="{name}"><color rgba="{fmt_vec(rgba)}"/></material>\n')
    for element in elements:
        out.append(element.to_xml())
    out.append("</robot>\n")
    return "".join(out)
