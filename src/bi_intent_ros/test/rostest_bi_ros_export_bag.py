#!/usr/bin/env python3
"""rostest: a replay recorded with `rosbag record /person/keypoints /scene/objects /tf_static`
(the topics of README_ROS.md "Your own recordings") and exported with `bi-intent export-bag`
gives back the replayed trajectories (frames, points, one label each, the true one), the fps,
the objects and base_T_camera of the dataset."""
import os
import signal
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np
import rospy
from std_msgs.msg import Bool

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402
from bi_ros_testnode_util import run_test_node, wait_for  # noqa: E402

from bi_intent.dataset import KEYPOINT_NAMES, load_dataset  # noqa: E402

TOPICS = ["/person/keypoints", "/scene/objects", "/tf_static"]


class ExportBag(unittest.TestCase):
    def test_recorded_replay_exports_to_the_dataset(self):
        data = Path(rospy.get_param("~dataset"))
        ds = load_dataset(data)
        tmp = Path(tempfile.mkdtemp(prefix="bi_ros_export_"))
        bag = tmp / "session.bag"
        done = []
        rospy.Subscriber("replay/done", Bool, lambda m: done.append(m.data))
        rec = subprocess.Popen(["rosbag", "record", "-O", str(bag)] + TOPICS + ["__name:=recorder"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
        try:
            wait_for(lambda: True in done, 45, "replay/done")
            rospy.sleep(0.5)        # sim time: let the recorder write the last frames
        finally:
            os.killpg(rec.pid, signal.SIGINT)
            rec.wait(20)
        out = tmp / "out"
        r = F.run_cli("export-bag", bag, out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        got = load_dataset(out)
        ids = ds.splits["test"]
        self.assertEqual(len(got.trajectories), len(ids), r.stdout)
        for rid, tid in zip(sorted(got.trajectories), ids):
            g, truth = got.trajectories[rid], ds.trajectories[tid]
            self.assertEqual(len(g), len(truth), tid)
            self.assertEqual(set(g.target), {truth.main_target}, tid)
            for n in KEYPOINT_NAMES:
                self.assertTrue(np.allclose(g.points[n], truth.points[n], atol=1e-4,
                                            equal_nan=True), f"{tid} {n}")
        self.assertEqual(got.scene.fps, ds.scene.fps)
        self.assertEqual(got.scene.frame, ds.scene.frame)
        self.assertTrue(np.allclose(got.scene.base_T_camera, ds.scene.base_T_camera, atol=1e-5))
        self.assertEqual([(o.name, o.affordance) for o in got.scene.objects],
                         [(o.name, o.affordance) for o in ds.scene.objects])
        for a, b in zip(got.scene.objects, ds.scene.objects):
            self.assertTrue(np.allclose(a.position, b.position, atol=1e-6))


if __name__ == "__main__":
    run_test_node("test_bi_ros_export_bag", ExportBag)
