"""visualization_msgs/MarkerArray for the virtual obstacle (the only module building markers).

Every array replaces the previous one completely: its first marker is a DELETEALL (empty ``ns``,
which ROS 1 rviz applies to the whole display, and a real ``frame_id``: rviz drops a DELETEALL
without one), then

- ns ``virtual_obstacle/ellipsoid`` id 0: the ellipsoid as a SPHERE marker, scale = 2 x semi-axes
  (rviz scales the unit-diameter sphere mesh), pose = centre and the ellipsoid's rotation,
  translucent;
- ns ``virtual_obstacle/spheres`` ids 0 .. n-1: the covering spheres, scale = 2 r;
- ns ``virtual_obstacle/label`` id 0, only for the hand-sphere fallback: the text "hand (intent
  not confident)". The ellipsoid has no label of its own: each object's name and probability is
  labelled once, by the intent markers (bi_intent.ros.markers, ns ``probability``), and a
  second "milk 0.99" here overlapped it.

KIND_NONE gives the DELETEALL alone. The node latches the topic so a late rviz gets the last set.
"""

from geometry_msgs.msg import Point, Pose, Quaternion, Vector3
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from .policy import KIND_ELLIPSOID, KIND_HAND_SPHERE, KIND_NONE

NS_ELLIPSOID = "virtual_obstacle/ellipsoid"
NS_SPHERES = "virtual_obstacle/spheres"
NS_LABEL = "virtual_obstacle/label"
HAND_LABEL = "hand (intent not confident)"

_COLORS = {  # (ellipsoid, spheres)
    KIND_ELLIPSOID: (ColorRGBA(1.0, 0.55, 0.0, 0.30), ColorRGBA(0.9, 0.1, 0.1, 0.25)),
    KIND_HAND_SPHERE: (ColorRGBA(1.0, 0.9, 0.0, 0.30), ColorRGBA(1.0, 0.9, 0.0, 0.25)),
}


def _marker(header, ns, mid, mtype, action=Marker.ADD):
    m = Marker()
    m.header = header
    m.ns, m.id, m.type, m.action = ns, mid, mtype, action
    m.pose.orientation.w = 1.0
    m.scale = Vector3(1.0, 1.0, 1.0)
    m.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
    return m


def delete_all(frame_id, stamp):
    if not frame_id:
        raise ValueError("markers need a frame_id (rviz ignores a DELETEALL without one)")
    return _marker(Header(stamp=stamp, frame_id=frame_id), "", 0, Marker.SPHERE, Marker.DELETEALL)


def obstacle_markers(obstacle, frame_id, stamp):
    """The MarkerArray for a policy.Obstacle, in frame_id (the base frame)."""
    out = MarkerArray(markers=[delete_all(frame_id, stamp)])
    if obstacle.kind == KIND_NONE:
        return out
    header = Header(stamp=stamp, frame_id=frame_id)
    ell_color, sph_color = _COLORS[obstacle.kind]
    ell = obstacle.ellipsoid
    m = _marker(header, NS_ELLIPSOID, 0, Marker.SPHERE)
    m.pose = Pose(Point(*map(float, ell.center)), Quaternion(*map(float, ell.quaternion_xyzw())))
    m.scale = Vector3(*(2.0 * float(v) for v in ell.semi_axes))
    m.color = ell_color
    out.markers.append(m)
    for i, (c, r) in enumerate(zip(obstacle.spheres.centers, obstacle.spheres.radii)):
        s = _marker(header, NS_SPHERES, i, Marker.SPHERE)
        s.pose.position = Point(*map(float, c))
        s.scale = Vector3(2.0 * float(r), 2.0 * float(r), 2.0 * float(r))
        s.color = sph_color
        out.markers.append(s)
    if obstacle.kind == KIND_HAND_SPHERE:
        t = _marker(header, NS_LABEL, 0, Marker.TEXT_VIEW_FACING)
        t.pose.position = Point(float(ell.center[0]), float(ell.center[1]),
                                float(ell.center[2] + ell.semi_axes.max() + 0.05))
        t.scale.z = 0.05
        t.text = HAND_LABEL
        out.markers.append(t)
    return out
