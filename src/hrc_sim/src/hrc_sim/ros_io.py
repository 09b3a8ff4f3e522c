"""Message <-> library conversions for the simulator node (the only module here importing ROS
message types; rospy itself is not needed)."""
import numpy as np
from visualization_msgs.msg import Marker

from hrc_sim.trajectory import JointPath, TrajectoryError


def path_from_joint_trajectory(msg, joint_names):
    """A JointPath in `joint_names` order from a trajectory_msgs/JointTrajectory.
    Raises TrajectoryError naming the field that is wrong."""
    if not msg.points:
        raise TrajectoryError("JointTrajectory.points is empty")
    names = list(msg.joint_names) or list(joint_names)
    missing = [n for n in joint_names if n not in names]
    if missing:
        raise TrajectoryError(f"JointTrajectory.joint_names lacks {missing}")
    order = [names.index(n) for n in joint_names]
    times, pos, vel = [], [], []
    for k, pt in enumerate(msg.points):
        if len(pt.positions) != len(names):
            raise TrajectoryError(f"JointTrajectory.points[{k}].positions has {len(pt.positions)} "
                                  f"values for {len(names)} joint_names")
        times.append(pt.time_from_start.to_sec())
        pos.append([pt.positions[i] for i in order])
        vel.append([pt.velocities[i] for i in order] if len(pt.velocities) == len(names) else None)
    velocities = None if any(v is None for v in vel) else vel
    return JointPath.from_arrays(times, pos, velocities, n_joints=len(joint_names))


def keypoints_to_dict(msg):
    """{name: xyz or None} of a bi_msgs/PersonKeypoints (in its header frame)."""
    out = {}
    for kp in msg.points:
        p = np.array([kp.position.x, kp.position.y, kp.position.z])
        out[kp.name] = p if kp.valid and np.all(np.isfinite(p)) else None
    return out


def transform_points(points, T):
    """Apply a 4x4 transform to every non-None point of a dict."""
    return {n: (None if p is None else T[:3, :3] @ p + T[:3, 3]) for n, p in points.items()}


def scene_markers(sim, frame_id, stamp):
    """MarkerArray content: the table, the bowl, the objects and the person's capsules as the
    simulator has them now (ns "hrc_sim", fixed ids, replaced in place every time)."""
    import pybullet as pb
    markers = []

    def box(mid, center, size, rgba, ns="hrc_sim"):
        m = Marker()
        m.header.frame_id, m.header.stamp = frame_id, stamp
        m.ns, m.id, m.type, m.action = ns, mid, Marker.CUBE, Marker.ADD
        m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in center)
        m.pose.orientation.w = 1.0
        m.scale.x, m.scale.y, m.scale.z = (max(float(v), 1e-3) for v in size)
        m.color.r, m.color.g, m.color.b, m.color.a = rgba
        return m

    lay = sim.layout
    markers.append(box(0, lay.table.center, lay.table.size, (0.55, 0.45, 0.35, 1.0)))
    bc = np.asarray(lay.bowl_center, dtype=float)
    markers.append(box(1, bc + [0, 0, lay.bowl_size[2] / 2], lay.bowl_size, (0.9, 0.9, 0.85, 0.6)))
    for k, spec in enumerate(lay.objects):
        p = sim.object_position(spec.name)
        markers.append(box(10 + k, p, spec.size, tuple(spec.color)))
    for k, (name, cap) in enumerate(sim._capsules.items()):
        pos, q = pb.getBasePositionAndOrientation(cap["body"], physicsClientId=sim.cid)
        m = Marker()
        m.header.frame_id, m.header.stamp = frame_id, stamp
        m.ns, m.id, m.type = "hrc_sim_person", k, Marker.CYLINDER
        m.action = Marker.ADD if sim.person_present else Marker.DELETE
        m.pose.position.x, m.pose.position.y, m.pose.position.z = pos
        m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w = q
        m.scale.x = m.scale.y = 2 * cap["radius"]
        m.scale.z = cap["length"] + 2 * cap["radius"]
        m.color.r, m.color.g, m.color.b, m.color.a = 0.95, 0.75, 0.6, 0.9
        markers.append(m)
    return markers
