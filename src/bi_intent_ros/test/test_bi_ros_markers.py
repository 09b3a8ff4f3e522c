"""bi_intent.ros.markers: the MarkerArray passes rviz's checks, uses the base frame, shows each
probability, drops stale arrows and clears the display when the objects change."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402

import rospy  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from bi_intent.filter import IntentFilter  # noqa: E402
from bi_intent.ros.markers import ARROW_NS, MarkerBuilder, NS_OBJECTS, NS_PROBABILITY  # noqa: E402


def posterior_after(k, target="banana", drop=()):
    filt = IntentFilter(F.diagonal_model(), F.objects())
    for i in range(k):
        pts = F.person_points(target, i)
        for name in drop:
            pts[name] = None
        post = filt.update(i / 30.0, pts)
    return post


def by_ns(array):
    out = {}
    for m in array.markers:
        out.setdefault(m.ns, []).append(m)
    return out


def test_first_array_clears_then_draws_valid_markers_in_the_base_frame():
    b = MarkerBuilder("base_link")
    post = posterior_after(10)
    arr = b.build(post, F.objects(), rospy.Time(4))
    assert arr.markers[0].action == Marker.DELETEALL and arr.markers[0].ns == ""
    for m in arr.markers:
        F.assert_marker_valid(m)
        assert m.header.frame_id == "base_link"
    ns = by_ns(arr)
    assert len(ns[NS_OBJECTS]) == 3 and len(ns[NS_PROBABILITY]) == 3
    texts = [m.text for m in ns[NS_PROBABILITY]]
    for name, p, text in zip(post.names, post.probabilities, texts):
        assert text == f"{name} {p:.2f}"
    for modality, name in ARROW_NS.items():
        (arrow,) = ns[name]
        assert arrow.action == Marker.ADD and arrow.type == Marker.ARROW and len(arrow.points) == 2
    # the predicted object is the opaque one
    alphas = {m.id: m.color.a for m in ns[NS_OBJECTS]}
    assert alphas[post.names.index(post.predicted)] > max(
        a for i, a in alphas.items() if i != post.names.index(post.predicted))


def test_head_ray_starts_at_the_nose_and_points_along_the_head_direction():
    b = MarkerBuilder("base_link")
    post = posterior_after(5)
    head = next(e for e in post.evidence if e.modality == "head")
    (ray,) = by_ns(b.build(post, F.objects(), rospy.Time(1)))[ARROW_NS["head"]]
    p0 = np.array([ray.points[0].x, ray.points[0].y, ray.points[0].z])
    p1 = np.array([ray.points[1].x, ray.points[1].y, ray.points[1].z])
    assert np.allclose(p0, head.origin)
    d = (p1 - p0) / np.linalg.norm(p1 - p0)
    assert np.allclose(d, head.vector / np.linalg.norm(head.vector), atol=1e-9)
    assert np.linalg.norm(p1 - p0) == pytest.approx(b.style.head_ray_length)


def test_unobserved_modalities_delete_their_arrow():
    b = MarkerBuilder("base_link")
    b.build(posterior_after(5), F.objects(), rospy.Time(1))
    post = posterior_after(5, drop=("nose", "index_mcp"))
    ns = by_ns(b.build(post, F.objects(), rospy.Time(2)))
    assert ns[ARROW_NS["head"]][0].action == Marker.DELETE
    assert ns[ARROW_NS["hand_orientation"]][0].action == Marker.DELETE
    assert ns[ARROW_NS["hand_velocity"]][0].action == Marker.ADD
    # same objects as before: no DELETEALL this time
    assert all(m.action != Marker.DELETEALL for m in b.build(post, F.objects(), rospy.Time(3)).markers)


def test_objects_removed_are_cleared_from_rviz():
    b = MarkerBuilder("base_link")
    b.build(posterior_after(5), F.objects(), rospy.Time(1))
    two = F.objects(("milk", "banana"))
    filt = IntentFilter(F.diagonal_model(("milk", "banana")), two)
    post = filt.update(0.0, F.person_points("milk", 0))
    arr = b.build(post, two, rospy.Time(2))
    assert arr.markers[0].action == Marker.DELETEALL
    ns = by_ns(arr)
    assert [m.text.split()[0] for m in ns[NS_PROBABILITY]] == ["milk", "banana"]
    assert len(ns[NS_OBJECTS]) == 2
    cleared = b.clear(rospy.Time(3))
    assert [m.action for m in cleared.markers] == [Marker.DELETEALL]
    assert cleared.markers[0].header.frame_id == "base_link"


def test_objects_without_a_posterior_are_grey_names_and_zero_sizes_get_a_default():
    objs = F.objects()
    objs[0].size = np.zeros(3)
    ms = MarkerBuilder("world").objects(objs, rospy.Time(0))
    for m in ms:
        F.assert_marker_valid(m)
    texts = [m.text for m in ms if m.ns == NS_PROBABILITY]
    assert texts == list(F.NAMES)


def test_an_empty_frame_id_is_refused():
    with pytest.raises(ValueError, match="frame_id"):
        MarkerBuilder("")


def test_a_large_scene_is_drawn_as_one_cube_list_and_the_top_texts():
    from bi_intent.dataset import SceneObject
    from bi_intent.ros.markers import MarkerBuilder
    objs = [SceneObject(f"o{i}", np.array([0.5, 0.001 * i, 0.0]), "both", np.array([0.1, 0.1, 0.2]))
            for i in range(200)]
    p = np.full(200, 0.5 / 199)
    p[17] = 0.5
    arr = MarkerBuilder("base_link").objects(objs, 0, p, "o17")
    cubes = [m for m in arr if m.ns == "objects"]
    assert len(cubes) == 1 and cubes[0].type == Marker.CUBE_LIST
    assert len(cubes[0].points) == len(cubes[0].colors) == 200
    assert cubes[0].colors[17].a > cubes[0].colors[0].a          # the predicted one is opaque
    texts = [m.text for m in arr if m.ns == "probability"]
    assert len(texts) == 5 and texts[0] == "o17 0.50"
    assert arr[0].action == Marker.DELETEALL                       # a new object set clears first


def test_marker_throttle_lets_one_array_through_per_period():
    from bi_intent.ros.markers import MarkerThrottle
    th = MarkerThrottle(10.0)
    due = [th.due(1.0 + k / 30) for k in range(9)]
    assert due == [True, False, False, True, False, False, True, False, False]
    assert th.due(0.5)                                             # stamps went back: at once
    assert all(MarkerThrottle(0).due(1.0) for _ in range(3))
