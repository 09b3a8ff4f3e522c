"""bi_intent.ros.conversions: messages <-> library types, without a ROS master."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402

import rospy  # noqa: E402
from bi_msgs.msg import IntentPosterior, Keypoint, PersonKeypoints, SceneObjects  # noqa: E402

from bi_intent.dataset import KEYPOINT_NAMES  # noqa: E402
from bi_intent.filter import IntentFilter  # noqa: E402
from bi_intent.ros import conversions as C  # noqa: E402
from bi_geometry import make_transform  # noqa: E402


def random_transform(rng):
    q = rng.normal(size=4)
    return make_transform(rng.normal(size=3), q / np.linalg.norm(q))


def test_transform_round_trip_and_stamped_frames():
    rng = np.random.default_rng(3)
    for _ in range(20):
        T = random_transform(rng)
        back = C.transform_to_matrix(C.matrix_to_transform(T))
        assert np.allclose(back, T, atol=1e-12)
    ts = C.transform_stamped(T, "base_link", "cam", rospy.Time(5))
    assert (ts.header.frame_id, ts.child_frame_id, ts.header.stamp.secs) == ("base_link", "cam", 5)
    assert np.allclose(C.transform_to_matrix(ts), T)


def test_zero_quaternion_in_a_transform_is_an_error_not_identity():
    tf = C.matrix_to_transform(np.eye(4))
    tf.rotation.w = 0.0
    with pytest.raises(ValueError):
        C.transform_to_matrix(tf)


def test_keypoints_round_trip_keeps_nan_as_unobserved():
    pts = {n: np.array([0.1 * i, -0.2, 1.0 + i]) for i, n in enumerate(KEYPOINT_NAMES)}
    pts["chin"] = np.array([np.nan, 0.0, 1.0])
    del pts["pinky_mcp"]
    msg = C.keypoints_to_msg(pts, rospy.Time(1, 5), "camera", hand="left", person_id="p7")
    assert [k.name for k in msg.points] == list(KEYPOINT_NAMES)
    flags = {k.name: k.valid for k in msg.points}
    assert not flags["chin"] and not flags["pinky_mcp"] and flags["nose"]
    back, problems = C.keypoints_from_msg(msg)
    assert problems == []
    assert back["chin"] is None and back["pinky_mcp"] is None
    assert np.allclose(back["wrist"], pts["wrist"])
    assert (msg.hand, msg.person_id, msg.header.frame_id) == ("left", "p7", "camera")


def test_invalid_and_unknown_keypoints_are_dropped_and_reported():
    msg = PersonKeypoints()
    msg.points.append(Keypoint(name="nose", valid=True))
    msg.points[-1].position.x = math.nan
    msg.points.append(Keypoint(name="elbow", valid=True))
    msg.points.append(Keypoint(name="wrist", valid=False))
    msg.points[-1].position.x = 0.3   # invalid flag wins over a plausible position
    pts, problems = C.keypoints_from_msg(msg)
    assert pts["nose"] is None and pts["wrist"] is None
    assert set(pts) == set(KEYPOINT_NAMES)
    assert any("elbow" in p for p in problems) and any("nose" in p for p in problems)


def test_transform_points_matches_matrix_product_and_keeps_none():
    T = random_transform(np.random.default_rng(0))
    pts = {"nose": np.array([0.1, 0.2, 0.3]), "chin": None}
    out = C.transform_points(pts, T)
    assert out["chin"] is None
    assert np.allclose(out["nose"], (T @ np.array([0.1, 0.2, 0.3, 1.0]))[:3])


def _wire(msg):
    import io
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


def test_reused_posterior_message_serialises_as_a_fresh_one():
    """posterior_to_msg with `reuse` refills one message: every frame's bytes are those of a
    message built anew, through an object-set change and frames with modalities unobserved."""
    filt = IntentFilter(F.diagonal_model(), F.objects())
    reuse, seen = {}, set()
    for k in range(12):
        if k == 6:
            filt.set_objects(F.objects()[:2])
        pts = F.person_points("milk", k)
        if k % 4 == 3:
            pts = dict(pts, nose=None, wrist=None)
        post = filt.update(k / 30.0, pts)
        stamp = rospy.Time(3, k)
        fresh = C.posterior_to_msg(post, stamp, "base_link")
        again = C.posterior_to_msg(post, stamp, "base_link", reuse)
        assert _wire(again) == _wire(fresh)
        seen.add(id(again))
        seen.add(tuple(e.observed for e in again.evidence))
    assert len([x for x in seen if isinstance(x, int)]) == 1       # one message, refilled
    assert len([x for x in seen if isinstance(x, tuple)]) > 1      # unobserved frames were among them


def _generated_wire(msg):
    import io
    buf = io.BytesIO()
    IntentPosterior.serialize(msg, buf)            # the genmsg code, not the one-write version
    return buf.getvalue()


def test_fast_posterior_serialises_the_generated_bytes():
    """FastIntentPosterior's one-write serialize against the generated one: non-ASCII and empty
    strings, empty and long float arrays, a set header seq, a bool given as an int; a field of
    the wrong type raises the generated code's error."""
    from bi_msgs.msg import IntentHypothesis, ModalityEvidence
    rng = np.random.default_rng(3)
    for k, n in enumerate((0, 1, 3, 40)):
        msg = C.FastIntentPosterior()
        msg.header.seq, msg.header.stamp, msg.header.frame_id = 7 + k, rospy.Time(5, 123 + k), "bäse"
        msg.model = "ours" if k % 2 else ""
        msg.hypotheses = [IntentHypothesis(f"obj{i}é", float(p)) for i, p in enumerate(rng.random(n))]
        msg.predicted_target, msg.predicted_probability, msg.entropy = "x" * k, 0.25 * k, math.pi
        msg.evidence = [ModalityEvidence("head", True, "", list(rng.random(n)), math.nan, "", list(rng.random(n))),
                        ModalityEvidence("hand_orientation", 1, "wrist missing", [], 0.5, "flexion", [1.0] * n)]
        assert _wire(msg) == _generated_wire(msg)
        assert C.FastIntentPosterior().deserialize(_wire(msg)).hypotheses == msg.hypotheses
    msg.evidence[0].angles = ["not a number"]
    from genpy.message import SerializationError
    with pytest.raises(SerializationError, match="not a float"):
        _wire(msg)


def test_matrix_cache_rebuilds_only_on_a_new_transform():
    cache = C.MatrixCache()
    T1 = make_transform((0.1, 0.2, 0.3), (0.0, 0.0, math.sin(0.2), math.cos(0.2)))
    tf = C.transform_stamped(T1, "base_link", "camera", rospy.Time(1))
    a = cache(tf)
    np.testing.assert_allclose(a, T1, atol=1e-12)
    assert cache(C.transform_stamped(T1, "base_link", "camera", rospy.Time(2))) is a
    with pytest.raises(ValueError):
        a[0, 3] = 5.0                                               # shared: read-only
    T2 = make_transform((0.1, 0.2, 0.31), (0.0, 0.0, math.sin(0.2), math.cos(0.2)))
    b = cache(C.transform_stamped(T2, "base_link", "camera", rospy.Time(3)))
    assert b is not a
    np.testing.assert_allclose(b, T2, atol=1e-12)
    np.testing.assert_allclose(cache(tf.transform), T1, atol=1e-12)


def test_scene_objects_round_trip_and_frame_change():
    objs = F.objects()
    msg = C.scene_objects_to_msg(objs, "base_link", rospy.Time(2))
    back = C.scene_objects_from_msg(msg)
    assert [o.name for o in back] == list(F.NAMES)
    assert all(np.allclose(a.position, b.position) and a.affordance == b.affordance
               for a, b in zip(objs, back))
    T = make_transform([1.0, 2.0, 3.0], [0, 0, 0, 1])
    moved = C.scene_objects_from_msg(msg, T)
    assert np.allclose(moved[0].position, objs[0].position + [1, 2, 3])


@pytest.mark.parametrize("field,value,words", [
    ("name", "", "empty"), ("name", "milk", "duplicate"), ("affordance", "pinch", "affordance")])
def test_bad_scene_objects_name_the_object_and_field(field, value, words):
    msg = C.scene_objects_to_msg(F.objects(), "base_link", rospy.Time(0))
    setattr(msg.objects[0], field, value)
    with pytest.raises(ValueError, match=words):
        C.scene_objects_from_msg(msg)


def test_scene_objects_reject_nan_positions():
    msg = C.scene_objects_to_msg(F.objects(), "base_link", rospy.Time(0))
    msg.objects[1].pose.position.y = math.nan
    with pytest.raises(ValueError, match="milk"):
        C.scene_objects_from_msg(msg)
    assert C.scene_objects_from_msg(SceneObjects()) == []


def test_posterior_message_carries_the_filter_posterior():
    filt = IntentFilter(F.diagonal_model(), F.objects())
    for k in range(8):
        post = filt.update(k / 30.0, F.person_points("milk", k))
    msg = C.posterior_to_msg(post, rospy.Time(3, 0), "base_link")
    assert [h.object_name for h in msg.hypotheses] == post.names
    assert math.isclose(sum(h.probability for h in msg.hypotheses), 1.0, rel_tol=1e-9)
    assert msg.predicted_target == post.predicted == "milk"
    assert msg.predicted_probability == pytest.approx(max(post.probabilities))
    assert [e.modality for e in msg.evidence] == ["head", "hand_orientation", "hand_velocity"]
    assert all(e.observed for e in msg.evidence)
    assert len(msg.evidence[0].angles) == 3 and len(msg.evidence[1].angles) == 0
    assert msg.evidence[1].hand_state == "flexion"
    assert msg.model == "bayesian_intention"
