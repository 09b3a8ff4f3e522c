#!/usr/bin/env python3
"""rostest: fault injection against intent_node on a real master. Each case feeds the node
something hostile or careless and then asserts what README_ROS.md promises: the node alive, every
good frame sent afterwards (or alongside) processed, each within LATENCY s of being published.

Cases: a stamp an hour ahead; a stale stamp and a duplicate; a stamp that jumps ahead inside
the window (recovers by itself, on ~reset and on a new person id); a second publisher node in
a frame with no transform, flooding, beside a good 30 Hz stream (its drops on /diagnostics);
a flood at ten times the camera rate; a camera frame whose transform arrives after the
keypoints (parked, not blocked); scene objects republished with a duplicate and a NaN; a model
with NaN counts (and a recomputed checksum) at start-up."""
import json
import math
import sys
import tempfile
import threading
import time
import unittest
from pathlib import Path

import rospy
import tf2_ros
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Log
from std_msgs.msg import Int32
from std_srvs.srv import Trigger

from bi_msgs.msg import IntentPosterior, PersonKeypoints, SceneObjects

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bi_ros_testnode_util import refused_model_output, run_test_node, stats_client, wait_for  # noqa: E402

from bi_intent import model_io  # noqa: E402
from bi_intent.dataset import load_dataset  # noqa: E402
from bi_intent.ros import conversions  # noqa: E402

BASE = "base_link"
MOVING = "moving_camera"      # the camera frame again, but on /tf at 30 Hz (dynamic)
LATENCY = 1.0                 # s, the promise: a good frame's posterior within this of publishing


class Faults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ds = load_dataset(rospy.get_param("~dataset"))
        cls.dataset = rospy.get_param("~dataset")
        cls.scene = ds.scene
        tr = ds.trajectories[ds.splits["test"][0]]
        cls.frames = tr.frames()
        cls.k = 0
        cls.arrived = {}          # posterior stamp (ns) -> monotonic arrival time
        cls.diags, cls.logs = [], []
        rospy.Subscriber("intent/posterior", IntentPosterior, cls.on_posterior, queue_size=10000,
                         tcp_nodelay=True)
        rospy.Subscriber("diagnostics", DiagnosticArray, cls.diags.append, queue_size=100)
        rospy.Subscriber("/rosout", Log, lambda m: cls.logs.append(m) if m.name == "/intent_node" else None,
                         queue_size=1000)
        cls.pub = rospy.Publisher("person/keypoints", PersonKeypoints, queue_size=10000)
        cls.pub_objects = rospy.Publisher("scene/objects", SceneObjects, queue_size=10, latch=True)
        cls.go = rospy.Publisher("fault/go", Int32, queue_size=1)
        cls.done = []
        rospy.Subscriber("fault/done", Int32, cls.done.append)
        cls.static = tf2_ros.StaticTransformBroadcaster()
        cls.static.sendTransform(conversions.transform_stamped(
            cls.scene.base_T_camera, BASE, cls.scene.frame, rospy.Time.now()))
        cls.dynamic = tf2_ros.TransformBroadcaster()
        cls.stop = threading.Event()
        threading.Thread(target=cls.broadcast_moving, daemon=True).start()
        cls.stats = staticmethod(stats_client(15))
        wait_for(lambda: cls.pub.get_num_connections() > 0, 10, "intent_node on person/keypoints")
        wait_for(lambda: cls.go.get_num_connections() > 0, 10, "the fault publisher on fault/go")
        # the node has the camera's transform (our static broadcast) once a good frame gets its
        # posterior: before that, frames are dropped for no transform, which is not what the
        # tests probe (in CI the first frames of test 1 came before the transform had)
        end = time.monotonic() + 15
        while time.monotonic() < end:
            m = cls.msg(cls)
            cls.pub.publish(m)
            time.sleep(0.1)
            if m.header.stamp.to_nsec() in cls.arrived:
                break
        else:
            raise AssertionError("intent_node gave no posterior for a good frame within 15 s")

    @classmethod
    def tearDownClass(cls):
        cls.stop.set()

    @classmethod
    def on_posterior(cls, msg):
        cls.arrived[msg.header.stamp.to_nsec()] = time.monotonic()

    @classmethod
    def broadcast_moving(cls):
        while not cls.stop.is_set() and not rospy.is_shutdown():
            cls.dynamic.sendTransform(conversions.transform_stamped(
                cls.scene.base_T_camera, BASE, MOVING, rospy.Time.now()))
            time.sleep(1 / 30)

    # --- helpers ---------------------------------------------------------------------------

    def msg(self, stamp=None, frame=None, person=""):
        pts = self.frames[Faults.k % len(self.frames)]
        Faults.k += 1
        return conversions.keypoints_to_msg(pts, stamp or rospy.Time.now(), frame or self.scene.frame,
                                            person_id=person)

    def send(self, msg):
        """Publish and wait until the node has taken it (its 'received' counter moved)."""
        before = self.stats().get("received", 0)
        self.pub.publish(msg)
        wait_for(lambda: self.stats().get("received", 0) > before, 5, "the node to take a message")
        return msg

    def got(self, msg):
        return msg.header.stamp.to_nsec() in self.arrived

    def stream(self, n, rate, frame=None, person=""):
        """n good frames at `rate` Hz stamped now; returns [(msg, sent monotonic)]."""
        out = []
        period = 1.0 / rate
        t_next = time.monotonic()
        for _ in range(n):
            m = self.msg(frame=frame, person=person)
            self.pub.publish(m)
            out.append((m, time.monotonic()))
            t_next += period
            time.sleep(max(0.0, t_next - time.monotonic()))
        return out

    def assert_all_within_latency(self, sent, what):
        """Every message of `sent` gets its posterior, each within LATENCY s."""
        last = sent[-1][1]
        wait_for(lambda: all(self.got(m) for m, _ in sent), last - time.monotonic() + LATENCY + 5,
                 f"the posteriors of {what}")
        lat = sorted(self.arrived[m.header.stamp.to_nsec()] - t for m, t in sent)
        print(f"{what}: {len(sent)} frames, latency median {lat[len(lat) // 2] * 1e3:.1f} ms, "
              f"max {lat[-1] * 1e3:.1f} ms")
        self.assertLess(lat[-1], LATENCY, f"{what}: slowest posterior {lat[-1]:.3f} s")

    def counter_delta(self, before, key):
        return self.stats().get(key, 0) - before.get(key, 0)

    # --- stamps ----------------------------------------------------------------------------

    def test_1_a_stamp_an_hour_ahead_does_not_blind_the_node(self):
        self.send(self.msg())
        before = self.stats()
        ahead = self.send(self.msg(rospy.Time.now() + rospy.Duration(3600)))
        sent = self.stream(15, 30)
        self.assert_all_within_latency(sent, "frames after a stamp 1 h ahead")
        self.assertFalse(self.got(ahead))
        self.assertEqual(self.counter_delta(before, "from the future"), 1)

    def test_2_stale_and_duplicate_stamps_are_dropped_the_next_frame_is_processed(self):
        good = self.send(self.msg())
        wait_for(lambda: self.got(good), LATENCY, "the good frame's posterior")
        before = self.stats()
        self.send(good)                                                     # duplicate stamp
        stale = self.send(self.msg(rospy.Time.now() - rospy.Duration(5)))  # past the window
        sent = self.stream(5, 30)
        self.assert_all_within_latency(sent, "frames after a stale and a duplicate stamp")
        self.assertFalse(self.got(stale))
        self.assertEqual(self.counter_delta(before, "out of order"), 1)
        self.assertEqual(self.counter_delta(before, "too old"), 1)

    def test_3_a_jump_ahead_inside_the_window_recovers_by_itself_on_reset_and_new_person(self):
        ahead = rospy.Duration(0.3)                                         # window: 0.5 s
        # by itself: frames stamped before the jumped stamp are dropped, later ones are not
        jumped = self.send(self.msg(rospy.Time.now() + ahead))
        wait_for(lambda: self.got(jumped), LATENCY, "the jumped frame's posterior")
        sent = self.stream(21, 30)                                          # 0.7 s
        late = [(m, t) for m, t in sent if m.header.stamp > jumped.header.stamp]
        self.assertGreater(len(late), 5)
        self.assert_all_within_latency(late, "frames past a stamp 0.3 s ahead")
        # ~reset: the next frame is processed at once
        jumped = self.send(self.msg(rospy.Time.now() + ahead))
        blinded = self.send(self.msg())
        rospy.ServiceProxy("intent_node/reset", Trigger)()
        sent = self.stream(3, 30)
        self.assert_all_within_latency(sent, "frames after ~reset")
        self.assertFalse(self.got(blinded))
        # a new person id
        self.send(self.msg(rospy.Time.now() + ahead, person="a"))
        sent = self.stream(3, 30, person="b")
        self.assert_all_within_latency(sent, "frames of a new person")

    # --- sources and rates -----------------------------------------------------------------

    def test_4_a_publisher_in_an_unknown_frame_does_not_starve_a_good_one(self):
        before = self.stats()
        n_bad = 2000
        self.go.publish(Int32(n_bad))                   # the intruder floods from its own node
        sent = self.stream(150, 30)                     # 5 s of a good 30 Hz camera meanwhile
        wait_for(lambda: self.done, 30, "the intruder to finish")
        self.assert_all_within_latency(sent, "a good 30 Hz stream beside an intruder")
        src = {s: c for s, c in self.stats()["sources"].items() if "nosuch_frame" in s}
        self.assertEqual(len(src), 1, self.stats()["sources"])
        (name, counts), = src.items()
        self.assertIn("fault_keypoints_publisher", name)
        self.assertGreater(counts["received"], n_bad // 2)   # rospy may drop from a full queue
        self.assertEqual(counts["dropped"], counts["received"])
        self.assertEqual(counts.get("published", 0), 0)
        self.assertGreaterEqual(self.counter_delta(before, "no transform"), counts["received"])
        # the drops are on /diagnostics, per source, WARN while it loses messages
        wait_for(lambda: any(st.level == st.WARN and "nosuch_frame" in st.name
                             for a in self.diags for st in a.status), 5,
                 "a WARN diagnostic naming the intruder's frame")
        last = next(st for a in reversed(self.diags) for st in a.status if "nosuch_frame" in st.name)
        values = {kv.key: kv.value for kv in last.values}
        self.assertGreater(int(values["dropped"]), 0)
        good = [st for a in self.diags[-1:] for st in a.status if self.scene.frame in st.name]
        self.assertTrue(good and all(st.level == st.OK for st in good), good)

    def test_5_a_flood_at_ten_times_the_camera_rate_loses_nothing(self):
        before = self.stats()
        sent = self.stream(600, 300)                    # 2 s at 300 Hz
        self.assert_all_within_latency(sent, "a flood at 300 Hz")
        self.assertEqual(self.counter_delta(before, "published"), len(sent))

    def test_6_a_transform_after_its_keypoints_is_waited_for_without_blocking(self):
        before = self.stats()
        sent = self.stream(30, 30, frame=MOVING)        # stamped now: tf is up to 33 ms behind
        self.assert_all_within_latency(sent, "frames in a camera frame on /tf")
        src = next(c for s, c in self.stats()["sources"].items() if MOVING in s)
        self.assertGreater(src.get("parked", 0), 0, src)
        self.assertEqual(self.counter_delta(before, "published"), len(sent))

    # --- scene and model -------------------------------------------------------------------

    def test_7_objects_with_a_duplicate_or_nan_are_refused_and_frames_go_on(self):
        names = [o.name for o in self.scene.objects]
        dup = conversions.scene_objects_to_msg(self.scene.objects, BASE, rospy.Time.now())
        dup.objects.append(dup.objects[0])
        self.pub_objects.publish(dup)
        wait_for(lambda: any("duplicate" in m.msg for m in self.logs), 5, "the duplicate warning")
        nan = conversions.scene_objects_to_msg(self.scene.objects, BASE, rospy.Time.now())
        nan.objects[1].pose.position.y = math.nan
        self.pub_objects.publish(nan)
        wait_for(lambda: any("not finite" in m.msg for m in self.logs), 5, "the NaN warning")
        self.assertEqual(self.stats()["objects"], names)
        sent = self.stream(5, 30)
        self.assert_all_within_latency(sent, "frames after bad scene objects")

    def test_8_a_model_with_nan_counts_refuses_to_start_naming_the_field(self):
        doc = yaml.safe_load(model_io.default_model_path().read_text())
        doc["model"]["counts"][3] = float("nan")
        doc["checksum"] = model_io._checksum(doc["model"])     # a careful corruption
        bad = Path(tempfile.mkdtemp()) / "nan_counts.yaml"
        bad.write_text(yaml.safe_dump(doc))
        out = refused_model_output(self, bad, "intent_node_nan")
        self.assertIn("counts", out)

    def test_9_the_node_is_alive_and_processing(self):
        sent = self.stream(5, 30)
        self.assert_all_within_latency(sent, "frames at the end")
        st = self.stats()
        self.assertNotIn("filter error", st)
        self.assertEqual(st["pending"], 0)
        print("final counters:", json.dumps({k: v for k, v in st.items() if k != "sources"}))


if __name__ == "__main__":
    run_test_node("test_bi_ros_faults", Faults)
