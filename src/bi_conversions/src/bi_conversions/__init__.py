"""Messages <-> the libraries' plain types, in one place (see the package's README).

Every function here takes or returns message objects and needs no ROS master; a message that
cannot be used raises an error naming the field (ValueError, or bi_robot's TrajectoryError for
a trajectory), except `keypoints_from_msg`, which reports problems beside its result (the
keypoints keep flowing with the bad points left out).
"""
import math

import numpy as np
from bi_geometry import quaternion_xyzw_to_matrix
import genpy
from bi_msgs.msg import Sphere
from geometry_msgs.msg import Point, TransformStamped
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from bi_robot.trajectory import JointPath, TrajectoryError


# --- transforms ---------------------------------------------------------------------------

def transform_to_matrix(tf):
    """4x4 homogeneous matrix of a geometry_msgs/Transform or TransformStamped (target <-
    source, as tf2's lookup_transform(target, source) returns it)."""
    if isinstance(tf, TransformStamped):
        tf = tf.transform
    T = np.eye(4)
    r = tf.rotation
    T[:3, :3] = quaternion_xyzw_to_matrix((r.x, r.y, r.z, r.w))
    T[:3, 3] = (tf.translation.x, tf.translation.y, tf.translation.z)
    return T


def transform_points(points, T):
    """Apply 4x4 T to every point of a {name: xyz or None} dict (None stays None); one matrix
    product for all points (this runs once per keypoints message)."""
    names = [n for n, p in points.items() if p is not None]
    out = dict.fromkeys(points)
    if names:
        moved = np.array([points[n] for n in names], dtype=float) @ T[:3, :3].T + T[:3, 3]
        out.update(zip(names, moved))
    return out


# --- keypoints ----------------------------------------------------------------------------

def keypoints_from_msg(msg, names=None):
    """bi_msgs/PersonKeypoints -> ({name: (x, y, z) or None}, [problems]).

    With `names`, every one of them is in the dict and other names are reported as unknown;
    without, the message's own names. A point flagged invalid is None; one flagged valid but
    not finite is None and reported."""
    known = names is not None
    points = {name: None for name in names} if known else {}
    problems = []
    for kp in msg.points:
        if known and kp.name not in points:
            problems.append(f"unknown keypoint name {kp.name!r}")
            continue
        points[kp.name] = None
        if not kp.valid:
            continue
        x, y, z = kp.position.x, kp.position.y, kp.position.z
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            problems.append(f"keypoint {kp.name} flagged valid but not finite")
            continue
        points[kp.name] = (x, y, z)
    return points, problems


def keypoint(msg, name):
    """(the named keypoint of a bi_msgs/PersonKeypoints as a (3,) array, or None; the reason
    when None)."""
    for kp in msg.points:
        if kp.name == name:
            if not kp.valid:
                return None, f"{name} not valid in this frame"
            p = np.array([kp.position.x, kp.position.y, kp.position.z])
            if not np.all(np.isfinite(p)):
                return None, f"{name} marked valid but not finite: {p.tolist()}"
            return p, ""
    return None, f"no '{name}' among the keypoints"


# --- joint trajectories -------------------------------------------------------------------

def joint_trajectory_msg(path, joint_names):
    """trajectory_msgs/JointTrajectory of a JointPath (the header left to the caller)."""
    msg = JointTrajectory(joint_names=list(joint_names))
    for k, t in enumerate(path.times):
        pt = JointTrajectoryPoint(positions=[float(v) for v in path.positions[k]],
                                  time_from_start=genpy.Duration.from_sec(float(t)))
        if path.velocities is not None:
            pt.velocities = [float(v) for v in path.velocities[k]]
        msg.points.append(pt)
    return msg


def path_from_joint_trajectory(msg, joint_names, what="JointTrajectory"):
    """A JointPath in `joint_names` order from a trajectory_msgs/JointTrajectory (the message's
    joint_names in any order; empty: `joint_names` assumed). Velocities are kept when every
    point has them. Raises TrajectoryError naming the field (prefixed with `what`)."""
    if not msg.points:
        raise TrajectoryError(f"{what}.points is empty")
    names = list(msg.joint_names) or list(joint_names)
    missing = [n for n in joint_names if n not in names]
    if missing:
        raise TrajectoryError(f"{what}.joint_names lacks {missing}")
    order = [names.index(n) for n in joint_names]
    times, pos, vel = [], [], []
    for k, pt in enumerate(msg.points):
        if len(pt.positions) != len(names):
            raise TrajectoryError(f"{what}.points[{k}].positions has {len(pt.positions)} "
                                  f"values for {len(names)} joint_names")
        times.append(pt.time_from_start.to_sec())
        pos.append([pt.positions[i] for i in order])
        vel.append([pt.velocities[i] for i in order] if len(pt.velocities) == len(names) else None)
    velocities = None if any(v is None for v in vel) else vel
    return JointPath.from_arrays(times, pos, velocities, n_joints=len(joint_names))


# --- the virtual obstacle's spheres -------------------------------------------------------

def sphere_msgs(spheres):
    """[bi_msgs/Sphere] of [(centre (3,), radius)]."""
    return [Sphere(center=Point(*map(float, c)), radius=float(r)) for c, r in spheres]


def spheres_from_obstacle(msg, topic="virtual obstacle"):
    """[(centre (3,) array, radius)] of a bi_msgs/VirtualObstacle. Raises ValueError naming
    the sphere for a centre or radius that is not finite or a radius <= 0."""
    out = []
    for i, s in enumerate(msg.spheres):
        c = np.array([s.center.x, s.center.y, s.center.z], dtype=float)
        r = float(s.radius)
        if not (np.all(np.isfinite(c)) and math.isfinite(r) and r > 0.0):
            raise ValueError(f"{topic}: spheres[{i}] has centre {c.tolist()} radius {r}: "
                             "not finite or radius <= 0")
        out.append((c, r))
    return out
