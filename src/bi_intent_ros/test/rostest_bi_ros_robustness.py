#!/usr/bin/env python3
"""rostest: intent_node's robustness on a real graph. Tests run in name order, each leaving the
node in a working state: transform not yet available, NaN / invalid keypoints, stale and out of
order stamps, a keypoints clock offset (logged), objects removed and added (markers cleared), an empty object list, a corrupt model
file (a second node refuses to start), and the node still alive at the end."""
import math
import sys
import tempfile
import time
import unittest
from pathlib import Path

import numpy as np
import rospy
import tf2_ros
from rosgraph_msgs.msg import Log
from std_srvs.srv import Trigger
from visualization_msgs.msg import Marker, MarkerArray

from bi_msgs.msg import IntentPosterior, PersonKeypoints, SceneObjects

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bi_ros_testnode_util import refused_model_output, run_test_node, stats_client, wait_for  # noqa: E402

from bi_intent import model_io  # noqa: E402
from bi_intent.dataset import load_dataset  # noqa: E402
from bi_conversions.clock import DEFAULT_WINDOW as CLOCK_WINDOW  # noqa: E402
from bi_intent.filter import IntentFilter  # noqa: E402
from bi_intent.ros import conversions  # noqa: E402

BASE = "base_link"


class Robustness(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ds = load_dataset(rospy.get_param("~dataset"))
        cls.scene = cls.ds.scene
        cls.traj = cls.ds.trajectories[cls.ds.splits["test"][0]]
        cls.k = 0
        cls.posts, cls.markers, cls.logs = [], [], []
        rospy.Subscriber("intent/posterior", IntentPosterior, cls.posts.append, queue_size=1000)
        rospy.Subscriber("intent/markers", MarkerArray, cls.markers.append, queue_size=1000)
        rospy.Subscriber("/rosout", Log, lambda m: cls.logs.append(m) if m.name == "/intent_node" else None,
                         queue_size=1000)
        cls.pub = rospy.Publisher("person/keypoints", PersonKeypoints, queue_size=1000)
        cls.pub_objects = rospy.Publisher("scene/objects", SceneObjects, queue_size=10, latch=True)
        cls.stats = staticmethod(stats_client(15))
        wait_for(lambda: cls.pub.get_num_connections() > 0, 10, "intent_node on person/keypoints")
        wait_for(lambda: cls.pub_objects.get_num_connections() > 0, 10, "intent_node on scene/objects")

    # --- helpers ---------------------------------------------------------------------------

    def frame_msg(self, stamp=None):
        """The next frame of a test trajectory as a PersonKeypoints (camera frame)."""
        tr = self.traj
        k = Robustness.k % len(tr)
        Robustness.k += 1
        pts = tr.frame(k)
        return conversions.keypoints_to_msg(pts, stamp or rospy.Time.now(), self.scene.frame)

    def send(self, msg):
        """Publish and wait until the node has taken it (its 'received' counter moved)."""
        before = self.stats().get("received", 0)
        self.pub.publish(msg)
        wait_for(lambda: self.stats().get("received", 0) > before, 5, "the node to take a message")
        return msg

    def posterior_for(self, stamp, timeout=5.0):
        found = []
        wait_for(lambda: found.extend(p for p in self.posts if p.header.stamp == stamp) or found,
                 timeout, f"a posterior stamped {stamp.to_sec()}")
        return found[0]

    def assert_no_posterior_for(self, stamp):
        # the node has processed the message (send() waited); a posterior would be on its way
        # before the next message is handled: send a probe after it and wait for the probe
        self.assertFalse(any(p.header.stamp == stamp for p in self.posts))

    def objects_msg(self, names):
        objs = [o for o in self.scene.objects if o.name in names]
        return conversions.scene_objects_to_msg(objs, BASE, rospy.Time.now())

    # --- tests -----------------------------------------------------------------------------

    def test_1_waits_for_the_transform_then_starts(self):
        t0 = time.monotonic()
        for _ in range(40):
            self.send(self.frame_msg())
        waited = time.monotonic() - t0
        self.assertEqual(self.posts, [], "a posterior was published without camera->base")
        st = self.stats()
        self.assertGreaterEqual(st.get("no transform", 0), 40, st)
        warnings = [m for m in self.logs if "waiting for the transform" in m.msg]
        self.assertGreaterEqual(len(warnings), 1)
        # throttled: about one per warn_period (1 s), not one per message
        self.assertLessEqual(len(warnings), math.ceil(waited / 1.0) + 1, f"{len(warnings)} in {waited:.1f} s")
        # the transform arrives: the next messages give posteriors
        bc = tf2_ros.StaticTransformBroadcaster()
        bc.sendTransform(conversions.transform_stamped(self.scene.base_T_camera, BASE,
                                                       self.scene.frame, rospy.Time.now()))
        Robustness.static_tf = bc
        deadline = time.monotonic() + 5
        while not self.posts and time.monotonic() < deadline:
            self.send(self.frame_msg())
        self.assertTrue(self.posts, "no posterior after the transform arrived")
        p = self.posts[-1]
        self.assertEqual(p.header.frame_id, BASE)
        self.assertAlmostEqual(sum(h.probability for h in p.hypotheses), 1.0, places=9)
        self.assertEqual([h.object_name for h in p.hypotheses], [o.name for o in self.scene.objects])

    def test_2_nan_and_invalid_keypoints_skip_their_modality(self):
        msg = self.frame_msg()
        for kp in msg.points:
            if kp.name == "nose":
                kp.valid = True                  # flagged valid, but NaN
                kp.position.x = float("nan")
            if kp.name == "index_mcp":
                kp.valid = False
        self.send(msg)
        post = self.posterior_for(msg.header.stamp)
        ev = {e.modality: e for e in post.evidence}
        self.assertFalse(ev["head"].observed)
        self.assertIn("nose", ev["head"].reason)
        self.assertFalse(ev["hand_orientation"].observed)
        self.assertIn("index_mcp", ev["hand_orientation"].reason)
        self.assertTrue(all(math.isfinite(h.probability) for h in post.hypotheses))
        wait_for(lambda: any("nose flagged valid but not finite" in m.msg for m in self.logs), 5,
                 "the warning about the NaN nose on /rosout")

    def test_3_stale_and_out_of_order_stamps_are_dropped_and_counted(self):
        good = self.send(self.frame_msg())
        self.posterior_for(good.header.stamp)
        before = self.stats()
        old = self.send(self.frame_msg(good.header.stamp - rospy.Duration(0.2)))   # out of order
        stale = self.send(self.frame_msg(rospy.Time.now() - rospy.Duration(5.0)))  # > max_age
        probe = self.send(self.frame_msg())
        self.posterior_for(probe.header.stamp)
        self.assert_no_posterior_for(old.header.stamp)
        self.assert_no_posterior_for(stale.header.stamp)
        after = self.stats()
        self.assertEqual(after.get("out of order", 0) - before.get("out of order", 0), 1, after)
        self.assertEqual(after.get("too old", 0) - before.get("too old", 0), 1, after)

    def test_3b_a_keypoints_clock_offset_is_named_in_the_log(self):
        """A keypoints source whose clock is 2 s behind (dropped by the max_age gate, the offset
        named as the cause once a window of frames showed it), then 0.5 s ahead (taken: no gate
        sees it, but the log says so at once), then in step again (said once)."""
        def said(*words):
            return [m.msg for m in self.logs[n_logs:] if all(w in m.msg for w in words)]
        n_logs = len(self.logs)
        before = self.stats().get("too old", 0)
        behind = [self.send(self.frame_msg(rospy.Time.now() - rospy.Duration(2.0)))
                  for _ in range(CLOCK_WINDOW)]
        self.assertEqual(self.stats().get("too old", 0) - before, CLOCK_WINDOW)
        for m in behind:
            self.assert_no_posterior_for(m.header.stamp)
        wait_for(lambda: said("clock offset: person/keypoints", "behind", "max_age"), 5,
                 "the clock offset (behind) on /rosout")
        ahead = self.send(self.frame_msg(rospy.Time.now() + rospy.Duration(0.5)))
        self.posterior_for(ahead.header.stamp)
        wait_for(lambda: said("clock offset: person/keypoints", "ahead of"), 5,
                 "the clock offset (ahead) on /rosout")
        # frames in step are out of order until this clock passes the ahead stamp
        wait_for(lambda: rospy.Time.now() > ahead.header.stamp, 5, "the ahead stamp to pass")
        for _ in range(CLOCK_WINDOW):
            probe = self.send(self.frame_msg())
        self.posterior_for(probe.header.stamp)
        wait_for(lambda: said("person/keypoints stamps are back within"), 5,
                 "the end of the clock offset on /rosout")
        self.assertEqual(len(said("clock offset")), 3, said("clock offset"))

    def test_4_objects_removed_and_added_resize_the_posterior_and_markers(self):
        kept = ["milk", "cereal"]
        n_markers = len(self.markers)
        self.pub_objects.publish(self.objects_msg(kept))
        wait_for(lambda: self.stats()["objects"] == kept, 5, "the node to take 2 objects")
        msg = self.send(self.frame_msg())
        post = self.posterior_for(msg.header.stamp)
        self.assertEqual([h.object_name for h in post.hypotheses], kept)
        self.assertAlmostEqual(sum(h.probability for h in post.hypotheses), 1.0, places=9)
        # the object change cleared rviz (DELETEALL, empty ns) before drawing the 2 objects
        wait_for(lambda: any(a.markers and a.markers[0].action == Marker.DELETEALL
                             and a.markers[0].ns == "" for a in self.markers[n_markers:]),
                 5, "a DELETEALL after the object change")
        wait_for(lambda: any(m.header.stamp == msg.header.stamp for a in self.markers[n_markers:]
                             for m in a.markers), 5, "the markers of the new posterior")
        last = next(a for a in reversed(self.markers)
                    if any(m.header.stamp == msg.header.stamp for m in a.markers))
        objs = [m for m in last.markers if m.ns == "objects" and m.action == Marker.ADD]
        self.assertEqual(len(objs), 2)
        texts = sorted(m.text.split()[0] for m in last.markers if m.ns == "probability")
        self.assertEqual(texts, sorted(kept))
        # all three again
        names = [o.name for o in self.scene.objects]
        self.pub_objects.publish(self.objects_msg(names))
        wait_for(lambda: self.stats()["objects"] == names, 5, "the node to take 3 objects")
        msg = self.send(self.frame_msg())
        self.assertEqual(len(self.posterior_for(msg.header.stamp).hypotheses), 3)

    def test_4b_an_object_the_model_does_not_know_is_rejected(self):
        names = [o.name for o in self.scene.objects]
        msg = self.objects_msg(names)
        spoon = type(msg.objects[0])()
        spoon.name, spoon.affordance = "spoon", "flexion"
        spoon.pose.orientation.w = 1.0
        msg.objects.append(spoon)
        self.pub_objects.publish(msg)
        wait_for(lambda: any("scene/objects rejected" in m.msg and "spoon" in m.msg
                             for m in self.logs), 5, "the rejection warning")
        self.assertEqual(self.stats()["objects"], names)
        k = self.send(self.frame_msg())
        self.assertEqual(len(self.posterior_for(k.header.stamp).hypotheses), 3)

    def test_5_empty_object_list_publishes_no_posterior_and_warns(self):
        self.pub_objects.publish(self.objects_msg([]))
        wait_for(lambda: self.stats()["objects"] == [], 5, "the node to take no objects")
        wait_for(lambda: any(m.action == Marker.DELETEALL for m in self.markers[-1].markers),
                 5, "markers cleared")
        before = self.stats().get("no objects", 0)
        msgs = [self.send(self.frame_msg()) for _ in range(3)]
        for m in msgs:
            self.assert_no_posterior_for(m.header.stamp)
        self.assertEqual(self.stats().get("no objects", 0) - before, 3)
        wait_for(lambda: any("scene/objects is empty" in m.msg for m in self.logs), 5,
                 "the empty-objects warning on /rosout")
        names = [o.name for o in self.scene.objects]
        self.pub_objects.publish(self.objects_msg(names))
        wait_for(lambda: self.stats()["objects"] == names, 5, "objects back")
        msg = self.send(self.frame_msg())
        self.posterior_for(msg.header.stamp)

    def test_6_corrupt_model_file_refuses_to_start(self):
        text = model_io.default_model_path().read_text()
        bad = Path(tempfile.mkdtemp()) / "corrupt.yaml"
        bad.write_text(text[: len(text) // 2])
        out = refused_model_output(self, bad, "intent_node_corrupt")
        self.assertIn(str(bad), out)

    def test_7_reset_service_and_topic_restart_from_the_prior(self):
        from std_msgs.msg import Empty
        # concentrate the posterior first
        for _ in range(15):
            last = self.send(self.frame_msg())
        before = self.posterior_for(last.header.stamp)
        self.assertGreater(before.predicted_probability, 0.5)
        n0 = self.stats().get("reset", 0)
        res = rospy.ServiceProxy("intent_node/reset", Trigger)()
        self.assertTrue(res.success)
        self.assertEqual(self.stats().get("reset", 0), n0 + 1)
        pub = rospy.Publisher("intent/reset", Empty, queue_size=1)
        wait_for(lambda: pub.get_num_connections() > 0, 5, "intent_node on intent/reset")
        pub.publish(Empty())
        wait_for(lambda: self.stats().get("reset", 0) == n0 + 2, 5, "the reset topic to act")
        # the next posterior is a fresh filter's on that frame
        msg = self.send(self.frame_msg())
        got = self.posterior_for(msg.header.stamp)
        pts, _ = conversions.keypoints_from_msg(msg)
        ref = IntentFilter(model_io.load_model(), self.scene.objects, self.scene.camera).update(
            msg.header.stamp.to_sec(), conversions.transform_points(pts, self.scene.base_T_camera),
            self.scene.base_T_camera)
        np.testing.assert_allclose([h.probability for h in got.hypotheses], ref.probabilities,
                                   atol=1e-9)

    def test_8_every_marker_has_the_base_frame_and_the_node_is_alive(self):
        self.assertTrue(self.markers)
        for a in self.markers:
            for m in a.markers:
                self.assertEqual(m.header.frame_id, BASE)
        msg = self.send(self.frame_msg())
        self.posterior_for(msg.header.stamp)
        self.assertNotIn("filter error", self.stats())


if __name__ == "__main__":
    run_test_node("test_bi_ros_robustness", Robustness)
