"""A small URDF reader: links, joints and primitive collision geometry.

Only what the planner needs: the kinematic tree (fixed, revolute, continuous and prismatic
joints with origin, axis and limits) and each link's <collision> primitives (box, cylinder,
sphere). Meshes are rejected with an error naming the link, because the planner's geometry must
be primitives (the UR5 URDF of ur5_description is written that way).
"""

import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np


class UrdfError(ValueError):
    """A URDF problem; the message names the file and the element."""


@dataclass
class Primitive:
    kind: str                 # "box" | "cylinder" | "sphere"
    params: tuple             # box: (sx, sy, sz); cylinder: (radius, length); sphere: (radius,)
    origin: np.ndarray        # 4x4, link frame <- primitive frame


@dataclass
class Link:
    name: str
    collisions: list = field(default_factory=list)


@dataclass
class Joint:
    name: str
    type: str                 # fixed | revolute | continuous | prismatic
    parent: str
    child: str
    origin: np.ndarray        # 4x4, parent link frame <- joint frame at q = 0
    axis: np.ndarray          # unit 3-vector in the joint frame
    lower: float = -np.inf
    upper: float = np.inf
    velocity: float = np.inf


@dataclass
class RobotModel:
    name: str
    path: str
    links: dict               # name -> Link
    joints: dict              # name -> Joint
    root: str
    child_joints: dict        # link name -> [Joint] whose parent is that link

    def parent_joint(self, link):
        for j in self.joints.values():
            if j.child == link:
                return j
        return None

    def chain(self, tip):
        """Joints from the root to ``tip`` (root first)."""
        out = []
        link = tip
        while link != self.root:
            j = self.parent_joint(link)
            if j is None:
                raise UrdfError(f"{self.path}: link '{tip}' is not connected to root '{self.root}'")
            out.append(j)
            link = j.parent
        return out[::-1]


def rpy_matrix(rpy):
    """Rotation matrix of URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz(y) Ry(p) Rx(r))."""
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def _floats(text, n, where):
    try:
        vals = [float(v) for v in text.split()]
    except (AttributeError, ValueError):
        raise UrdfError(f"{where}: expected {n} numbers, got {text!r}") from None
    if len(vals) != n or not np.all(np.isfinite(vals)):
        raise UrdfError(f"{where}: expected {n} finite numbers, got {text!r}")
    return vals


def _origin(elem, where):
    T = np.eye(4)
    if elem is None:
        return T
    T[:3, :3] = rpy_matrix(_floats(elem.get("rpy", "0 0 0"), 3, where + " rpy"))
    T[:3, 3] = _floats(elem.get("xyz", "0 0 0"), 3, where + " xyz")
    return T


def _primitive(col, where):
    geom = col.find("geometry")
    if geom is None or len(geom) != 1:
        raise UrdfError(f"{where}: <collision> needs exactly one <geometry> child")
    g = geom[0]
    if g.tag == "box":
        params = tuple(_floats(g.get("size"), 3, where + " box size"))
    elif g.tag == "cylinder":
        params = (float(g.get("radius")), float(g.get("length")))
    elif g.tag == "sphere":
        params = (float(g.get("radius")),)
    else:
        raise UrdfError(f"{where}: collision geometry <{g.tag}> not supported "
                        "(the planner needs box, cylinder or sphere primitives)")
    if not all(np.isfinite(params)) or min(params) <= 0:
        raise UrdfError(f"{where}: {g.tag} dimensions must be > 0, got {params}")
    return Primitive(g.tag, params, _origin(col.find("origin"), where + " origin"))


def load_urdf(path):
    """Parse ``path`` into a RobotModel; raises UrdfError naming the file and element."""
    path = os.fspath(path)
    try:
        tree = ET.parse(path)
    except (OSError, ET.ParseError) as exc:
        raise UrdfError(f"{path}: cannot read URDF: {exc}") from None
    robot = tree.getroot()
    if robot.tag != "robot":
        raise UrdfError(f"{path}: root element is <{robot.tag}>, expected <robot>")
    links = {}
    for le in robot.findall("link"):
        name = le.get("name")
        link = Link(name)
        for i, col in enumerate(le.findall("collision")):
            link.collisions.append(_primitive(col, f"{path}: link '{name}' collision {i}"))
        links[name] = link
    joints, child_joints = {}, {n: [] for n in links}
    for je in robot.findall("joint"):
        name, jtype = je.get("name"), je.get("type")
        where = f"{path}: joint '{name}'"
        if jtype not in ("fixed", "revolute", "continuous", "prismatic"):
            raise UrdfError(f"{where}: type '{jtype}' not supported")
        parent, child = je.find("parent").get("link"), je.find("child").get("link")
        for ln in (parent, child):
            if ln not in links:
                raise UrdfError(f"{where}: unknown link '{ln}'")
        axis = np.array(_floats(je.find("axis").get("xyz"), 3, where + " axis")
                        if je.find("axis") is not None else [1.0, 0.0, 0.0])
        if jtype != "fixed":
            n = np.linalg.norm(axis)
            if n < 1e-9:
                raise UrdfError(f"{where}: zero axis")
            axis = axis / n
        j = Joint(name, jtype, parent, child, _origin(je.find("origin"), where + " origin"), axis)
        lim = je.find("limit")
        if jtype in ("revolute", "prismatic"):
            if lim is None:
                raise UrdfError(f"{where}: {jtype} joint needs <limit>")
            j.lower, j.upper = float(lim.get("lower", 0)), float(lim.get("upper", 0))
            if not j.lower <= j.upper:
                raise UrdfError(f"{where}: lower limit {j.lower} > upper {j.upper}")
        if lim is not None and lim.get("velocity") is not None:
            j.velocity = float(lim.get("velocity"))
        joints[name] = j
        child_joints[parent].append(j)
    children = {j.child for j in joints.values()}
    roots = [n for n in links if n not in children]
    if len(roots) != 1:
        raise UrdfError(f"{path}: expected one root link, found {roots}")
    return RobotModel(robot.get("name", ""), path, links, joints, roots[0], child_joints)


def default_urdf_path():
    """The UR5 URDF of ur5_description (source tree next to this package, or via rospkg)."""
    here = os.path.dirname(os.path.abspath(__file__))
    cand = os.path.normpath(os.path.join(here, "..", "..", "..", "ur5_description", "urdf", "ur5.urdf"))
    if os.path.isfile(cand):
        return cand
    try:
        import rospkg
        return os.path.join(rospkg.RosPack().get_path("ur5_description"), "urdf", "ur5.urdf")
    except Exception as exc:  # rospkg missing or package not found
        raise UrdfError(f"cannot find ur5_description/urdf/ur5.urdf (looked at {cand}): {exc}") from None
