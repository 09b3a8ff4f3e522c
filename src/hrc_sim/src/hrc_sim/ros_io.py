"""The simulator's scene as rviz markers (the message conversions are bi_conversions')."""
import numpy as np
from visualization_msgs.msg import Marker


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
