"""bi_msgs in and out for the two nodes (markers live in markers.py). No rospy here either:
tf2 lookups go through a buffer the node passes in, so these functions test without a master.
"""

import math

import numpy as np
from bi_conversions import sphere_msgs, transform_to_matrix
from bi_geometry import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix
from bi_msgs.msg import TaskState, VirtualObstacle
from geometry_msgs.msg import Point, Quaternion, Vector3
from std_msgs.msg import Header

from .policy import KIND_NONE

class InputError(ValueError):
    """A message the node cannot use; the text names the topic and the field."""


def to_frame(tf_buffer, points, source_frame, target_frame, stamp, timeout):
    """Points (N, 3) from source_frame to target_frame at stamp through a tf2 buffer."""
    pts = np.atleast_2d(np.asarray(points, float))
    if source_frame == target_frame:
        return pts
    tr = tf_buffer.lookup_transform(target_frame, source_frame, stamp, timeout)
    m = transform_to_matrix(tr)
    return pts @ m[:3, :3].T + m[:3, 3]


def posterior(msg, topic="intent posterior"):
    """(probabilities {name: P}, top name, top probability) of a bi_msgs/IntentPosterior."""
    probs = {}
    for h in msg.hypotheses:
        if not h.object_name:
            raise InputError(f"{topic}: hypotheses[].object_name is empty")
        if not (math.isfinite(h.probability) and -1e-9 <= h.probability <= 1 + 1e-9):
            raise InputError(f"{topic}: hypotheses[{h.object_name}].probability="
                             f"{h.probability} is not in [0, 1]")
        probs[h.object_name] = float(h.probability)
    top, p_top = msg.predicted_target, float(msg.predicted_probability)
    if not top and probs:
        top = max(probs, key=probs.get)
        p_top = probs[top]
    if top and top in probs:
        p_top = probs[top]      # the labelled score is the authority
    if not math.isfinite(p_top):
        raise InputError(f"{topic}: predicted_probability is not finite")
    return probs, top, p_top


def scene_objects(msg, topic="scene objects"):
    """{name: (center (3,), size (3,), quaternion_xyzw (4,))} in msg.header.frame_id."""
    if not msg.header.frame_id:
        raise InputError(f"{topic}: header.frame_id is empty")
    out = {}
    for i, o in enumerate(msg.objects):
        if not o.name:
            raise InputError(f"{topic}: objects[{i}].name is empty")
        c = np.array([o.pose.position.x, o.pose.position.y, o.pose.position.z])
        s = np.array([o.size.x, o.size.y, o.size.z])
        q = np.array([o.pose.orientation.x, o.pose.orientation.y, o.pose.orientation.z,
                      o.pose.orientation.w])
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(s))):
            raise InputError(f"{topic}: objects[{i}] ({o.name}) position or size not finite")
        if not np.linalg.norm(q) > 1e-9:
            q = np.array([0.0, 0.0, 0.0, 1.0])     # unset orientation: axis-aligned
        out[o.name] = (c, np.abs(s), q / np.linalg.norm(q))
    return out


def scene_in_frame(objects, tf_buffer, source_frame, target_frame, stamp, timeout):
    """Objects of scene_objects() moved into target_frame (positions and orientations)."""
    if source_frame == target_frame:
        return dict(objects)
    m = transform_to_matrix(tf_buffer.lookup_transform(target_frame, source_frame, stamp, timeout))
    out = {}
    for name, (c, s, q) in objects.items():
        rot = m[:3, :3] @ quaternion_xyzw_to_matrix(q)
        out[name] = (m[:3, :3] @ c + m[:3, 3], s, matrix_to_quaternion_xyzw(rot))
    return out


def obstacle_msg(obstacle, frame_id, stamp):
    msg = VirtualObstacle()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.kind = obstacle.kind
    msg.target = obstacle.target
    msg.target_probability = float(obstacle.probability)
    if obstacle.kind == KIND_NONE:
        msg.orientation.w = 1.0
        return msg
    ell = obstacle.ellipsoid
    msg.center = Point(*map(float, ell.center))
    msg.semi_axes = Vector3(*map(float, ell.semi_axes))
    msg.orientation = Quaternion(*map(float, ell.quaternion_xyzw()))
    msg.spheres = sphere_msgs(zip(obstacle.spheres.centers, obstacle.spheres.radii))
    return msg


def task_state_msg(snapshot, event, frame_id, stamp):
    msg = TaskState()
    msg.header = Header(stamp=stamp, frame_id=frame_id)
    msg.sequence = snapshot["sequence"]
    msg.pending = snapshot["pending"]
    msg.done = snapshot["done"]
    msg.taken_by_person = snapshot["taken_by_person"]
    msg.current = snapshot["current"]
    msg.finished = snapshot["finished"]
    msg.contested = snapshot.get("contested", [])
    msg.event = event
    return msg
