#!/usr/bin/env python3
"""rostest: REP-155 TF frames -> rep155_adapter -> intent_node. The test broadcasts a person
(gaze_f1 looking at one object, r_wrist_b1 still, then gaze and wrist moving to another) with a
tf2_ros TransformBroadcaster and checks that the posterior follows; the hand orientation stays
unobserved without a hand frame and is exactly the hand frame's z with one."""
import math
import sys
import threading
import time
import unittest
from pathlib import Path

import numpy as np
import rospy
import tf2_ros

from bi_msgs.msg import IntentPosterior, PersonKeypoints

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402
from bi_ros_testnode_util import run_test_node, wait_for  # noqa: E402

from bi_intent.dataset import load_scene  # noqa: E402
from bi_intent.features import FeatureExtractor  # noqa: E402
from bi_intent.ros import conversions  # noqa: E402

HEAD = np.array([1.10, 0.0, 0.55])
REST = np.array([0.85, 0.10, 0.06])
SPEED = 0.3   # m/s


class Person:
    """Broadcasts gaze_f1, r_wrist_b1 and hand_b1 at 30 Hz from a thread."""

    def __init__(self, positions, look):
        self.pos = positions
        self.look, self.reach = look, None
        self.wrist = REST.copy()
        self.wrist_lost = False
        self.bc = tf2_ros.TransformBroadcaster()
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop and not rospy.is_shutdown():
            if self.reach is not None:
                d = self.pos[self.reach] - self.wrist
                if np.linalg.norm(d) > 0.05:
                    self.wrist = self.wrist + SPEED / 30 * d / np.linalg.norm(d)
            now = rospy.Time.now()
            gaze = F.look_at(HEAD, self.pos[self.look])
            wrist = np.eye(4)
            wrist[:3, 3] = self.wrist
            hand = self.hand_pose()
            tfs = [conversions.transform_stamped(gaze, "base_link", "gaze_f1", now)]
            if not self.wrist_lost:
                tfs += [conversions.transform_stamped(wrist, "base_link", "r_wrist_b1", now),
                        conversions.transform_stamped(hand, "base_link", "hand_b1", now)]
            self.bc.sendTransform(tfs)
            time.sleep(1 / 30)

    def hand_pose(self):
        """Palm tilted 30 degrees from palm-down: z = back-of-hand normal, x = fingers."""
        a = math.radians(30)
        T = np.eye(4)
        T[:3, :3] = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
        T[:3, 3] = self.wrist
        return T


class Rep155(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        scene = load_scene(Path(rospy.get_param("~dataset")) / "scene.yaml")
        cls.scene = scene
        cls.pos = {o.name: np.asarray(o.position, float) for o in scene.objects}
        cls.posts, cls.hand_kps = [], []
        rospy.Subscriber("intent/posterior", IntentPosterior, cls.posts.append, queue_size=1000)
        rospy.Subscriber("with_hand/person/keypoints", PersonKeypoints, cls.hand_kps.append,
                         queue_size=1000)
        cls.person = Person(cls.pos, "cereal")

    @classmethod
    def tearDownClass(cls):
        cls.person.stop = True

    def latest(self):
        return self.posts[-1] if self.posts else None

    def test_posterior_follows_gaze_then_hand(self):
        first, second = "cereal", "milk"
        self.person.look = first
        wait_for(lambda: self.latest() is not None and self.latest().predicted_target == first
                 and self.latest().predicted_probability > 0.9, 10, f"the posterior on {first}")
        ev = {e.modality: e for e in self.latest().evidence}
        self.assertTrue(ev["head"].observed)
        # REP-155 has no hand frame: hand orientation unobserved (marginalised)
        self.assertFalse(ev["hand_orientation"].observed)
        self.assertIn("index_mcp", ev["hand_orientation"].reason)
        self.assertFalse(ev["hand_velocity"].observed)       # the hand is still
        head_theta = dict(zip([h.object_name for h in self.latest().hypotheses], ev["head"].angles))
        # theta is measured from the nose, 5 cm from the gaze origin (sellion): a few degrees
        self.assertLess(head_theta[first], math.radians(5))
        self.assertEqual(min(head_theta, key=head_theta.get), first)
        n = len(self.posts)
        self.person.look, self.person.reach = second, second
        wait_for(lambda: self.latest().predicted_target == second
                 and self.latest().predicted_probability > 0.9, 10, f"the posterior to follow to {second}")
        wait_for(lambda: any({e.modality: e for e in p.evidence}["hand_velocity"].observed
                             for p in self.posts[n:]), 5, "the wrist's motion to reach the filter")
        stamps = [p.header.stamp for p in self.posts]
        self.assertEqual(stamps, sorted(stamps))
        self.assertTrue(all(p.header.frame_id == "base_link" for p in self.posts))

    def test_hand_frame_gives_the_palm_normal(self):
        wait_for(lambda: len(self.hand_kps) >= 3, 10, "keypoints from the adapter with a hand frame")
        msg = self.hand_kps[-1]
        pts, problems = conversions.keypoints_from_msg(msg)
        self.assertEqual(problems, [])
        self.assertEqual(msg.header.frame_id, "base_link")
        self.assertIsNotNone(pts["index_mcp"])
        self.assertIsNotNone(pts["pinky_mcp"])
        f = FeatureExtractor(self.scene.objects, None, hand="right").extract(0.0, pts)
        self.assertTrue(f.hand_ok)
        z = self.person.hand_pose()[:3, 2]
        self.assertGreater(float(np.dot(f.normal, z)), 0.9999)
        self.assertAlmostEqual(f.gamma, math.radians(30), places=4)

    def test_zz_a_lost_wrist_is_unobserved_not_frozen(self):
        # a lost body's frames stay in the TF buffer: past ~max_age (0.5 s) the adapter must
        # report the wrist missing, not keep the last pose (which would read as a still hand)
        self.person.wrist_lost = True
        lost = rospy.Time.now() + rospy.Duration(0.6)

        def wrist_missing():
            p = self.latest()
            ev = {e.modality: e for e in p.evidence}
            return p.header.stamp > lost and ev["hand_velocity"].reason == "wrist missing"
        wait_for(wrist_missing, 5, "the wrist to be reported missing")
        ev = {e.modality: e for e in self.latest().evidence}
        self.assertTrue(ev["head"].observed)   # the face is still tracked


if __name__ == "__main__":
    run_test_node("test_bi_ros_rep155", Rep155)
