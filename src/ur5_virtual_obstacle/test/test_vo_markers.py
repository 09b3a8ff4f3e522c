"""MarkerArray and bi_msgs building: rviz-valid markers, clean replacement, message fields."""
import numpy as np
import rospy
from bi_msgs.msg import IntentHypothesis, IntentPosterior, SceneObject, SceneObjects, VirtualObstacle
from vo_testlib import assert_clean_replacement

from ur5_virtual_obstacle import ros_io
from ur5_virtual_obstacle.markers import (HAND_LABEL, NS_ELLIPSOID, NS_LABEL, NS_SPHERES,
                                          obstacle_markers)
from ur5_virtual_obstacle.policy import (KIND_ELLIPSOID, KIND_HAND_SPHERE, KIND_NONE,
                                         ObstaclePolicy)
from ur5_virtual_obstacle.tasks import TaskSequence

TARGETS = {"banana": [0.5, 0.0, 0.03]}
STAMP = rospy.Time(12, 500)


def test_ellipsoid_markers_valid_scaled_and_framed():
    o = ObstaclePolicy().decide(0.0, [0.9, -0.1, 0.3], "banana", 0.9, TARGETS)
    arr = obstacle_markers(o, "base_link", STAMP)
    assert_clean_replacement(arr)
    assert all(m.header.frame_id == "base_link" and m.header.stamp == STAMP for m in arr.markers)
    ell = [m for m in arr.markers if m.ns == NS_ELLIPSOID]
    assert len(ell) == 1
    np.testing.assert_allclose([ell[0].scale.x, ell[0].scale.y, ell[0].scale.z],
                               2 * o.ellipsoid.semi_axes)
    q = ell[0].pose.orientation
    np.testing.assert_allclose([q.x, q.y, q.z, q.w], o.ellipsoid.quaternion_xyzw())
    assert ell[0].color.a < 1.0                                   # translucent
    sph = [m for m in arr.markers if m.ns == NS_SPHERES]
    assert [m.id for m in sph] == list(range(len(o.spheres)))
    np.testing.assert_allclose([m.scale.x for m in sph], 2 * o.spheres.radii)


def test_replacement_from_ellipsoid_to_hand_to_none():
    p = ObstaclePolicy()
    big = obstacle_markers(p.decide(0.0, [0.9, -0.1, 0.3], "banana", 0.9, TARGETS), "base_link", STAMP)
    hand = obstacle_markers(p.decide(0.1, [0.9, -0.1, 0.3], "banana", 0.2, TARGETS), "base_link", STAMP)
    none = obstacle_markers(p.none("gone"), "base_link", STAMP)
    for arr in (big, hand, none):
        assert_clean_replacement(arr)
    assert len([m for m in hand.markers if m.ns == NS_SPHERES]) == 1
    assert len(none.markers) == 1


def test_one_label_per_object():
    """The ellipsoid's target is labelled by the intent markers alone (no second "milk 0.99");
    the hand-sphere fallback, which no other display explains, keeps its own text."""
    p = ObstaclePolicy()
    big = obstacle_markers(p.decide(0.0, [0.9, -0.1, 0.3], "banana", 0.9, TARGETS), "base_link", STAMP)
    hand = obstacle_markers(p.decide(0.1, [0.9, -0.1, 0.3], "banana", 0.2, TARGETS), "base_link", STAMP)
    assert not [m for m in big.markers if m.type == m.TEXT_VIEW_FACING]
    texts = [m for m in hand.markers if m.type == m.TEXT_VIEW_FACING]
    assert [(m.ns, m.text) for m in texts] == [(NS_LABEL, HAND_LABEL)]


def test_markers_refuse_an_empty_frame():
    import pytest
    with pytest.raises(ValueError, match="frame_id"):
        obstacle_markers(ObstaclePolicy.none("x"), "", STAMP)


def test_obstacle_message_fields():
    o = ObstaclePolicy().decide(0.0, [0.9, -0.1, 0.3], "banana", 0.9, TARGETS)
    m = ros_io.obstacle_msg(o, "base_link", STAMP)
    assert m.kind == VirtualObstacle.KIND_ELLIPSOID and m.target == "banana"
    np.testing.assert_allclose([m.center.x, m.center.y, m.center.z], o.ellipsoid.center)
    np.testing.assert_allclose([m.semi_axes.x, m.semi_axes.y, m.semi_axes.z], o.ellipsoid.semi_axes)
    assert len(m.spheres) == len(o.spheres) and all(s.radius > 0 for s in m.spheres)
    none = ros_io.obstacle_msg(ObstaclePolicy.none("x"), "base_link", STAMP)
    assert none.kind == VirtualObstacle.KIND_NONE and none.spheres == [] and none.orientation.w == 1


def test_parsing_inputs_and_bad_input_errors():
    import pytest
    post = IntentPosterior(hypotheses=[IntentHypothesis("milk", 0.2), IntentHypothesis("banana", 0.8)])
    probs, top, ptop = ros_io.posterior(post)
    assert top == "banana" and ptop == 0.8 and probs == {"milk": 0.2, "banana": 0.8}
    with pytest.raises(ros_io.InputError, match="probability"):
        ros_io.posterior(IntentPosterior(hypotheses=[IntentHypothesis("milk", 1.5)]), "/intent/posterior")
    scene = SceneObjects(objects=[SceneObject(name="milk")])
    with pytest.raises(ros_io.InputError, match="frame_id"):
        ros_io.scene_objects(scene)
    scene.header.frame_id = "base_link"
    objs = ros_io.scene_objects(scene)
    np.testing.assert_allclose(objs["milk"][2], [0, 0, 0, 1])    # unset quaternion -> identity


def test_task_state_message():
    ts = TaskSequence()
    m = ros_io.task_state_msg(ts.snapshot(), "start", "base_link", STAMP)
    assert m.current == "milk" and m.pending == ["banana", "cereal"] and m.event == "start"
    assert m.sequence == ["milk", "banana", "cereal"] and not m.finished
