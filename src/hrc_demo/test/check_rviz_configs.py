#!/usr/bin/env python3
"""rostest node (not a pytest file): every shipped rviz view (rviz/*.rviz, src/*/rviz/*.rviz)
loads with no display in error.

The graph (rviz_configs.test) has what the views are used with: the UR5 description and
robot_state_publisher; this node publishes joint states, a static base_link -> camera
transform, and intent, obstacle and safety markers built by the real builders
(bi_intent.ros.markers, ur5_virtual_obstacle.markers, bi_safety.ros_io). Each view is opened in
rviz under its own Xvfb with the Displays panel shown (hrc_demo.rviz_status.panel_visible_config)
and judged by the status colours in the panel once they have settled. A view with a deliberately wrong robot description must come out
in error: the detector sees errors here. Screenshots: out/test/rviz_configs/.
"""
import pathlib
import subprocess
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

import numpy as np
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from bi_safety.ros_io import markers as safety_markers
from hrc_demo.rviz_status import in_error, panel_visible_config, status_pixels
from hrc_demo.xvfb import Xvfb, read_rgb, rviz_command, screenshot

ROOT = pathlib.Path(__file__).resolve().parents[3]
SHOTS = ROOT / "out" / "test" / "rviz_configs"
SETTLE_S = 6.0        # after the panel first shows, statuses have this long to settle
DEADLINE_S = 90.0
HOME = [0.0, -1.2, 1.2, -1.5, -1.57, 0.0]     # per view: rviz with software GL starts slowly on a loaded machine


def shipped_configs():
    return sorted(ROOT.glob("rviz/*.rviz")) + sorted(ROOT.glob("src/*/rviz/*.rviz"))


def joint_names(urdf):
    return [j.get("name") for j in ET.fromstring(urdf).iter("joint")
            if j.get("type") not in ("fixed", None)]


def intent_markers(stamp):
    from bi_intent.dataset import SceneObject
    from bi_intent.filter import Evidence, Posterior
    from bi_intent.ros.markers import MarkerBuilder
    objects = [SceneObject("milk", np.array([0.55, 0.2, 0.1]), "flexion"),
               SceneObject("banana", np.array([0.55, 0.0, 0.02]), "neutral"),
               SceneObject("cereal", np.array([0.55, -0.2, 0.15]), "both")]
    p = np.array([0.9, 0.06, 0.04])
    def ev(modality, vector, origin):
        return Evidence(modality=modality, observed=True, reason="", angles=np.zeros(3),
                        palm_angle=float("nan"), hand_state="", likelihood=np.full(3, 1 / 3),
                        vector=np.array(vector), origin=np.array(origin))
    evidence = [ev("head", [-1.0, 0.2, -0.3], [1.2, 0.0, 0.4]),
                ev("hand_velocity", [-1.0, 0.3, 0.0], [0.95, 0.1, 0.2])]
    post = Posterior(["milk", "banana", "cereal"], p, "milk", 0.9, 0.5, evidence)
    return MarkerBuilder("base_link").build(post, objects, stamp)


def obstacle_markers(stamp):
    from ur5_virtual_obstacle.markers import obstacle_markers as build
    from ur5_virtual_obstacle.policy import ObstaclePolicy
    o = ObstaclePolicy().decide(0.0, [0.95, 0.1, 0.2], "milk", 0.9, {"milk": [0.55, 0.2, 0.1]})
    return build(o, "base_link", stamp)


def safety_output():
    """A monitor cycle with a person in front of the arm (the S_p zone, the line S, the text)."""
    from bi_safety.monitor import SsmMonitor
    m = SsmMonitor()
    m.observe(0.0, {"nose": np.array([1.3, 0.1, 0.45]), "chin": np.array([1.3, 0.1, 0.38]),
                    "wrist": np.array([0.95, 0.1, 0.2])})
    return m.step(0.0, HOME, np.array([0.3, 0, 0, 0, 0, 0]))


class RvizConfigs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_rviz_configs", anonymous=True)
        SHOTS.mkdir(parents=True, exist_ok=True)
        cls.tmp = pathlib.Path(tempfile.mkdtemp(prefix="rviz_configs_"))
        tfb = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = "base_link", "camera"
        t.transform.translation.x, t.transform.translation.z = 1.3, 0.5
        t.transform.rotation.w = 1.0
        tfb.sendTransform(t)
        cls.tfb = tfb
        urdf = rospy.get_param("/robot_description")
        names = joint_names(urdf)
        js = rospy.Publisher("/joint_states", JointState, queue_size=1)
        intent = rospy.Publisher("/intent/markers", MarkerArray, queue_size=1, latch=True)
        obstacle = rospy.Publisher("/virtual_obstacle/markers", MarkerArray, queue_size=1, latch=True)
        safety = rospy.Publisher("/safety/markers", MarkerArray, queue_size=1, latch=True)
        safety_out = safety_output()

        def tick(_):
            now = rospy.Time.now()
            msg = JointState(name=names, position=HOME[:len(names)] + [0.0] * max(0, len(names) - 6))
            msg.header.stamp = now
            js.publish(msg)
            intent.publish(intent_markers(now))
            obstacle.publish(obstacle_markers(now))
            safety.publish(MarkerArray(markers=safety_markers(safety_out, now, "base_link")))

        cls.timer = rospy.Timer(rospy.Duration(0.2), tick)

    def settle(self, config_path, name):
        """Open one view; return (status pixel counts, screenshot path) once settled."""
        cfg = self.tmp / f"{name}.rviz"
        cfg.write_text(panel_visible_config(pathlib.Path(config_path).read_text()))
        shot = SHOTS / f"{name}.png"
        log = open(self.tmp / f"{name}.log", "w")
        with Xvfb("1280x800") as x:
            rviz = subprocess.Popen(rviz_command(cfg), env=x.env(), stdout=log, stderr=subprocess.STDOUT)
            try:
                start, first_seen, history = time.monotonic(), None, []
                while time.monotonic() - start < DEADLINE_S:
                    time.sleep(1.0)
                    self.assertIsNone(rviz.poll(), f"rviz exited on {config_path} (log {log.name})")
                    if not screenshot(x.display, shot):
                        continue
                    counts = status_pixels(read_rgb(shot))
                    if counts["ok"] + counts["error"] + counts["warn"] < 50:
                        continue            # panel not drawn yet
                    first_seen = first_seen or time.monotonic()
                    history.append(counts)
                    if time.monotonic() - first_seen >= SETTLE_S and len(history) >= 3 and \
                            len({in_error(c) for c in history[-3:]}) == 1:
                        return counts, shot
                self.fail(f"{config_path}: rviz's Displays panel never settled in {DEADLINE_S:.0f} s "
                          f"(last screenshot {shot}, rviz log {log.name})")
            finally:
                rviz.terminate()
                try:
                    rviz.wait(timeout=5)
                except subprocess.TimeoutExpired:
                    rviz.kill()
                log.close()

    def test_detector_sees_an_error(self):
        demo = ROOT / "rviz" / "demo.rviz"
        broken = self.tmp / "broken.rviz"
        broken.write_text(demo.read_text().replace("Robot Description: robot_description",
                                                   "Robot Description: no_such_description"))
        counts, shot = self.settle(broken, "control_robot_description_missing")
        self.assertTrue(in_error(counts), f"a RobotModel with no description not seen in error: "
                                          f"{counts}, {shot}")

    def test_shipped_views_have_no_display_in_error(self):
        configs = shipped_configs()
        self.assertGreaterEqual(len(configs), 3, configs)
        bad = {}
        for path in configs:
            counts, shot = self.settle(path, path.stem)
            rospy.loginfo(f"check_rviz_configs: {path.relative_to(ROOT)}: {counts} ({shot})")
            if in_error(counts):
                bad[str(path.relative_to(ROOT))] = (counts, str(shot))
        self.assertEqual(bad, {}, "views with a display in error (screenshots beside)")


if __name__ == "__main__":
    rostest.rosrun("hrc_demo", "check_rviz_configs", RvizConfigs)
