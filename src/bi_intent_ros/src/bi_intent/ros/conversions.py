"""Conversions between bi_msgs / geometry_msgs messages and the library's plain types.

Quaternions are ROS's (x, y, z, w) and go through bi_geometry, the workspace's one place for
them. The conversions every package shares (a transform to a 4 x 4, keypoints to points,
applying a transform to them) are bi_conversions'; this module adds the intent side's own
(the model's keypoint names, scene objects, the posterior). Nothing here needs a ROS master.
"""
import struct

import bi_conversions as conv
import numpy as np
from bi_conversions import transform_points, transform_to_matrix  # noqa: F401 (this module's API)
from bi_geometry import matrix_to_quaternion_xyzw, quaternion_xyzw_to_matrix
from geometry_msgs.msg import Point, Pose, Quaternion, Transform, TransformStamped, Vector3

from bi_msgs.msg import (IntentHypothesis, IntentPosterior, Keypoint, ModalityEvidence,
                         PersonKeypoints, SceneObject as SceneObjectMsg, SceneObjects)

from bi_intent.dataset import AFFORDANCES, KEYPOINT_NAMES, SceneObject

# The library's names, not the bi_msgs string constants: a msg string constant runs to the end
# of its line, so SceneObject.AFFORDANCE_* and some PersonKeypoints names carry their comments.


# --- rotations and transforms -------------------------------------------------------------

def matrix_to_transform(T):
    """geometry_msgs/Transform of a 4x4 homogeneous matrix."""
    T = np.asarray(T, dtype=float)
    q = matrix_to_quaternion_xyzw(T[:3, :3])
    return Transform(translation=Vector3(*T[:3, 3]), rotation=Quaternion(*q))


def transform_stamped(T, parent, child, stamp):
    """TransformStamped parent <- child (the pose of child in parent) from a 4x4 matrix."""
    msg = TransformStamped()
    msg.header.frame_id = parent
    msg.header.stamp = stamp
    msg.child_frame_id = child
    msg.transform = matrix_to_transform(T)
    return msg


def pose_to_matrix(pose):
    T = np.eye(4)
    o = pose.orientation
    if o.x == 0 and o.y == 0 and o.z == 0 and o.w == 0:
        pass  # an unset orientation means identity, as rviz assumes
    else:
        T[:3, :3] = quaternion_xyzw_to_matrix((o.x, o.y, o.z, o.w))
    T[:3, 3] = (pose.position.x, pose.position.y, pose.position.z)
    return T


class MatrixCache:
    """transform_to_matrix of tf2 lookups that mostly return the same transform (a fixed
    camera): the 4 x 4 is rebuilt only when the transform's values change, so the caller gets
    the same array object back; treat it as read-only."""

    def __init__(self):
        self._key = None
        self._T = None

    def __call__(self, tf):
        t = tf.transform if isinstance(tf, TransformStamped) else tf
        a, r = t.translation, t.rotation
        key = (a.x, a.y, a.z, r.x, r.y, r.z, r.w)
        if key != self._key:
            T = transform_to_matrix(t)
            T.flags.writeable = False
            self._key, self._T = key, T
        return self._T


# --- keypoints ---------------------------------------------------------------------------

def keypoints_from_msg(msg):
    """PersonKeypoints -> ({name: (x, y, z) or None}, [problems]) over KEYPOINT_NAMES (every
    name in the dict; missing, invalid or non-finite points None, that modality then goes
    unobserved in the filter): bi_conversions.keypoints_from_msg with the model's names."""
    return conv.keypoints_from_msg(msg, KEYPOINT_NAMES)


def keypoints_to_msg(points, stamp, frame_id, hand=PersonKeypoints.HAND_RIGHT, person_id=""):
    """{name: xyz (NaN/None = unobserved)} in frame_id -> PersonKeypoints (every name listed,
    unobserved ones with valid=False and a zero position)."""
    msg = PersonKeypoints()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.person_id = person_id
    msg.hand = hand
    for name in KEYPOINT_NAMES:
        p = points.get(name)
        ok = p is not None and bool(np.all(np.isfinite(p)))
        pos = Point(*(float(v) for v in p)) if ok else Point()
        msg.points.append(Keypoint(name=name, position=pos, valid=ok))
    return msg


# --- scene objects -----------------------------------------------------------------------

def scene_objects_from_msg(msg, base_T_frame=None):
    """SceneObjects -> list[SceneObject] with positions in the base frame.

    base_T_frame: 4x4 from the message's header frame to the base frame (None = already base).
    Raises ValueError naming the object and field for an empty/duplicate name, a non-finite
    position or an unknown affordance.
    """
    out, seen = [], set()
    for i, o in enumerate(msg.objects):
        if not o.name:
            raise ValueError(f"SceneObjects.objects[{i}].name is empty")
        if o.name in seen:
            raise ValueError(f"SceneObjects.objects[{i}].name {o.name!r} is a duplicate")
        seen.add(o.name)
        if o.affordance not in AFFORDANCES:
            raise ValueError(f"SceneObjects object {o.name!r}: affordance {o.affordance!r} is not "
                             f"one of {AFFORDANCES}")
        p = np.array((o.pose.position.x, o.pose.position.y, o.pose.position.z), dtype=float)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"SceneObjects object {o.name!r}: pose.position is not finite")
        if base_T_frame is not None:
            p = base_T_frame[:3, :3] @ p + base_T_frame[:3, 3]
        size = np.array((o.size.x, o.size.y, o.size.z), dtype=float)
        out.append(SceneObject(name=o.name, position=p, affordance=o.affordance, size=size))
    return out


def scene_objects_to_msg(objects, frame_id, stamp):
    msg = SceneObjects()
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    for o in objects:
        pose = Pose(position=Point(*(float(v) for v in o.position)),
                    orientation=Quaternion(0.0, 0.0, 0.0, 1.0))
        size = Vector3(*(float(v) for v in o.size)) if o.size is not None else Vector3()
        msg.objects.append(SceneObjectMsg(name=o.name, pose=pose, affordance=o.affordance,
                                          size=size))
    return msg


# --- posterior ---------------------------------------------------------------------------

_U32, _U8, _F64 = struct.Struct("<I"), struct.Struct("<B"), struct.Struct("<d")
_HEADER, _TWO_F64 = struct.Struct("<3I"), struct.Struct("<2d")


class _WireStrings(dict):
    """str -> its ROS wire form (uint32 length, UTF-8 bytes). A posterior's strings (frame,
    model, object names, modalities, reasons, hand states) come from small fixed sets."""
    LIMIT = 4096

    def __missing__(self, s):
        b = s.encode("utf-8")
        if len(self) >= self.LIMIT:
            self.clear()
        v = self[s] = _U32.pack(len(b)) + b
        return v


class _WireArrays(dict):
    """n -> the Struct of a float64[] of n (uint32 length, n doubles)."""

    def __missing__(self, n):
        v = self[n] = struct.Struct(f"<I{n}d")
        return v


_STRINGS, _ARRAYS = _WireStrings(), _WireArrays()


class FastIntentPosterior(IntentPosterior):
    """IntentPosterior whose serialize writes the same bytes as the generated one in one
    buffer write (cached string encodings and Structs; the generated code builds a Struct
    per string field and writes ~40 times). Anything it cannot handle (a field of a wrong
    type) goes to the generated serialize, which raises its usual errors."""
    __slots__ = ()

    def serialize(self, buff):
        try:
            wire = self._wire()
        except (struct.error, TypeError, AttributeError, ValueError):
            return super().serialize(buff)
        buff.write(wire)

    def _wire(self):
        S, A = _STRINGS, _ARRAYS
        h = self.header
        parts = [_HEADER.pack(h.seq, h.stamp.secs, h.stamp.nsecs), S[h.frame_id], S[self.model],
                 _U32.pack(len(self.hypotheses))]
        for x in self.hypotheses:
            parts.append(S[x.object_name])
            parts.append(_F64.pack(x.probability))
        parts += [S[self.predicted_target], _TWO_F64.pack(self.predicted_probability, self.entropy),
                  _U32.pack(len(self.evidence))]
        for e in self.evidence:
            a, lik = e.angles, e.likelihood
            parts += [S[e.modality], _U8.pack(e.observed), S[e.reason], A[len(a)].pack(len(a), *a),
                      _F64.pack(e.palm_angle), S[e.hand_state], A[len(lik)].pack(len(lik), *lik)]
        return b"".join(parts)


def _floats(values):
    if values is None:
        return []
    if isinstance(values, np.ndarray):
        return values.tolist() if values.dtype == np.float64 else values.astype(float).tolist()
    return [float(v) for v in values]


def posterior_to_msg(posterior, stamp, frame_id, reuse=None):
    """Library Posterior -> bi_msgs/IntentPosterior (stamp = the keypoints' stamp).

    `reuse`: a dict the caller keeps between frames; the message, its hypotheses and its
    evidence messages are then built once (per object set, per modality list) and refilled
    each frame (at 1000 objects that halves the cost, at 3 it saves the message constructors).
    The same message object comes back every call: only for a message that is serialised before
    the next call (rospy's synchronous publish). It is a FastIntentPosterior (the same bytes,
    serialised in one write)."""
    probs = np.asarray(posterior.probabilities, float).tolist()
    if reuse is None:
        msg = IntentPosterior()
        msg.hypotheses = [IntentHypothesis(n, p) for n, p in zip(posterior.names, probs)]
        msg.evidence = [ModalityEvidence() for _ in posterior.evidence]
    else:
        msg = reuse.get("msg")
        if msg is None:
            msg = reuse["msg"] = FastIntentPosterior()
        if reuse.get("names") != posterior.names:
            reuse["names"] = list(posterior.names)
            msg.hypotheses = [IntentHypothesis(n, 0.0) for n in posterior.names]
        for h, p in zip(msg.hypotheses, probs):
            h.probability = p
        if len(msg.evidence) != len(posterior.evidence):
            msg.evidence = [ModalityEvidence() for _ in posterior.evidence]
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.model = posterior.model
    msg.predicted_target = posterior.predicted
    msg.predicted_probability = float(posterior.predicted_probability)
    msg.entropy = float(posterior.entropy_bits)
    for m, ev in zip(msg.evidence, posterior.evidence):
        m.modality = ev.modality
        m.observed = bool(ev.observed)
        m.reason = ev.reason or ""
        m.angles = _floats(ev.plain("angles"))
        m.palm_angle = float(ev.palm_angle)
        m.hand_state = ev.hand_state or ""
        m.likelihood = _floats(ev.plain("likelihood"))
    return msg
