"""bi_msgs / trajectory_msgs <-> library conversions: the one place where messages become
arrays (and quaternions are turned into rotation matrices).

Works on message objects by attribute access; message classes are imported only where a
message is built, so the rest of chomp_lite never needs ROS. Quaternions go through
bi_geometry (the rest of chomp_lite only sees rotation matrices; python-fcl gets matrices too).
"""

import numpy as np
from bi_geometry import quaternion_xyzw_to_matrix as quaternion_xyzw_to_matrix_

from .geometry import BoxObstacle, SphereObstacle

KIND_NONE, KIND_ELLIPSOID, KIND_HAND_SPHERE = 0, 1, 2
KIND_NAMES = {KIND_NONE: "NONE", KIND_ELLIPSOID: "ELLIPSOID", KIND_HAND_SPHERE: "HAND_SPHERE"}


class RequestError(ValueError):
    """A request field that cannot be used; the message names the field."""


def quaternion_xyzw_to_matrix(q, where="orientation"):
    """Rotation matrix of a ROS (x, y, z, w) quaternion (bi_geometry, the workspace's one home
    of the conversion); rejects zero/NaN quaternions and norms far from 1, naming the field."""
    q = np.asarray(q, float)
    if q.shape != (4,) or not np.all(np.isfinite(q)):
        raise RequestError(f"{where}: not a valid quaternion (x, y, z, w): {q.tolist()}")
    n = np.linalg.norm(q)
    if abs(n - 1.0) > 1e-2:
        raise RequestError(f"{where}: quaternion (x, y, z, w) {q.tolist()} has norm {n:.4f}, not 1")
    try:
        return quaternion_xyzw_to_matrix_(q)
    except ValueError as exc:
        raise RequestError(f"{where}: {exc}") from None


def _xyz(p):
    return np.array([p.x, p.y, p.z], float)


def reorder(values, names, arm_joints, field):
    """Values given in ``names`` order -> arm joint order (names empty = already in that order)."""
    values = list(values)
    if not names:
        return np.asarray(values, float)
    names = list(names)
    if sorted(names) != sorted(arm_joints) or len(set(names)) != len(names):
        raise RequestError(f"joint_names must be a permutation of {list(arm_joints)}, got {names}")
    if len(values) != len(names):
        raise RequestError(f"{field} has {len(values)} values for {len(names)} joint_names")
    idx = [names.index(n) for n in arm_joints]
    return np.asarray(values, float)[idx]


def obstacle_spheres(obstacles, base_frame, field="obstacles"):
    """SphereObstacles of a list of bi_msgs/VirtualObstacle (checked; see RequestError)."""
    out = []
    for i, ob in enumerate(obstacles):
        where = f"{field}[{i}]"
        frame = ob.header.frame_id.lstrip("/")
        if frame and frame != base_frame:
            raise RequestError(f"{where}.header.frame_id is '{ob.header.frame_id}', expected "
                               f"'{base_frame}' (transform the obstacle into the base frame first)")
        kind = int(ob.kind)
        if kind not in KIND_NAMES:
            raise RequestError(f"{where}.kind = {kind} is not one of {KIND_NAMES}")
        if kind != KIND_NONE and not ob.spheres:
            raise RequestError(f"{where}: kind {KIND_NAMES[kind]} with an empty sphere list: the "
                               "person's space is unknown, refusing to plan through it")
        for k, s in enumerate(ob.spheres):
            c = _xyz(s.center)
            r = float(s.radius)
            if not np.all(np.isfinite(c)):
                raise RequestError(f"{where}.spheres[{k}].center contains NaN/inf")
            if not (np.isfinite(r) and r > 0):
                raise RequestError(f"{where}.spheres[{k}].radius = {r} must be > 0")
            label = f"{where}.spheres[{k}]" + (f" ({ob.target})" if ob.target else "")
            out.append(SphereObstacle(c, r, label, "person"))
    return out


def collision_boxes(boxes, field="boxes"):
    out = []
    for i, b in enumerate(boxes):
        where = f"{field}[{i}]" + (f" '{b.name}'" if b.name else "")
        c = _xyz(b.pose.position)
        s = np.array([b.size.x, b.size.y, b.size.z], float)
        if not np.all(np.isfinite(c)):
            raise RequestError(f"{where}.pose.position contains NaN/inf")
        if not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise RequestError(f"{where}.size must be > 0 on every axis, got {s.tolist()}")
        o = b.pose.orientation
        R = quaternion_xyzw_to_matrix([o.x, o.y, o.z, o.w], where + ".pose.orientation")
        out.append(BoxObstacle(c, s, R, b.name or f"{field}[{i}]", "static"))
    return out


def plan_request(req, arm_joints, base_frame="base_link"):
    """PlanTrajectory request -> dict(start, goal, spheres, boxes, time_limit). NaN values are
    passed through (the planner reports them with the joint names)."""
    start = reorder(req.start, req.joint_names, arm_joints, "start")
    goal = reorder(req.goal, req.joint_names, arm_joints, "goal")
    t = float(req.max_planning_time)
    if not np.isfinite(t) or t < 0:
        raise RequestError(f"max_planning_time = {t} must be >= 0 (0 = default)")
    return {"start": start, "goal": goal,
            "spheres": obstacle_spheres(req.obstacles, base_frame),
            "boxes": collision_boxes(req.boxes),
            "time_limit": t or None}


def trajectory_arrays(msg, arm_joints):
    """(positions (K, dof), times (K,) from the header stamp, stamp seconds) of a JointTrajectory."""
    names = list(msg.joint_names)
    if not msg.points:
        raise RequestError("trajectory has no points")
    pos = np.array([reorder(p.positions, names, arm_joints, f"points[{k}].positions")
                    for k, p in enumerate(msg.points)])
    times = np.array([p.time_from_start.to_sec() for p in msg.points])
    if not np.all(np.isfinite(pos)) or not np.all(np.isfinite(times)):
        raise RequestError("trajectory contains NaN")
    if np.any(np.diff(times) < 0):
        raise RequestError("trajectory time_from_start is not increasing")
    return pos, times, msg.header.stamp.to_sec()


def to_joint_trajectory(result, frame_id="base_link", stamp=None):
    """trajectory_msgs/JointTrajectory of a PlanResult (empty when it failed)."""
    import rospy
    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
    msg = JointTrajectory()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.joint_names = list(result.joint_names)
    if not result.success:
        return msg
    for q, v, t in zip(result.trajectory, result.velocities, result.times):
        pt = JointTrajectoryPoint()
        pt.positions = [float(x) for x in q]
        pt.velocities = [float(x) for x in v]
        pt.time_from_start = rospy.Duration.from_sec(float(t))
        msg.points.append(pt)
    return msg


def fill_response(resp, result, frame_id="base_link"):
    resp.trajectory = to_joint_trajectory(result, frame_id)
    resp.success = bool(result.success)
    resp.reason = result.reason
    resp.planning_time = float(result.planning_time)
    mc = result.min_clearance
    resp.min_clearance = float(mc) if np.isfinite(mc) else (1e9 if mc == np.inf else float("nan"))
    resp.iterations = int(result.iterations)
    resp.code = int(result.code)
    return resp
