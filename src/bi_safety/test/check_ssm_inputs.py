#!/usr/bin/env python3
"""rostest node (not a pytest file): the monitor node's bad inputs on a real graph
(ssm_inputs.test). This node plays the arm's joint_states (125 Hz, like sim_node) and a person's
keypoints, and reads safety/status and safety/speed_scale: no joint state yet, a joint state
that stopped coming and a NaN one each stop the arm with a reason naming it; fresh ones with the
person far away give full speed; a command on safety/arm_command comes out on arm_controller/command."""
import threading
import unittest

import numpy as np
import rospy
import rostest
from bi_msgs.msg import Keypoint, PersonKeypoints, SafetyStatus
from geometry_msgs.msg import Point
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from bi_robot.joints import UR5_JOINT_NAMES

HOME = [0.0, -1.2, 1.2, -1.5, -1.57, 0.0]
FAR = {"nose": (2.4, 0.1, 0.45), "chin": (2.4, 0.1, 0.38), "wrist": (2.0, 0.1, 0.2)}
WAIT_S = 20.0


class SsmInputs(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.status, self.scales, self.commands = [], [], []
        rospy.Subscriber("/safety/status", SafetyStatus, self.keep(self.status))
        rospy.Subscriber("/safety/speed_scale", Float64, self.keep(self.scales))
        rospy.Subscriber("/arm_controller/command", JointTrajectory, self.keep(self.commands))
        self.js = rospy.Publisher("/joint_states", JointState, queue_size=5)
        self.kp = rospy.Publisher("/person/keypoints", PersonKeypoints, queue_size=5)
        self.cmd = rospy.Publisher("/safety/arm_command", JointTrajectory, queue_size=1, latch=True)
        self.q = list(HOME)
        self.publishing = True
        self.timer = rospy.Timer(rospy.Duration(1 / 125), self.tick)

    def keep(self, into):
        def cb(m):
            with self.lock:
                into.append(m)
        return cb

    def tick(self, _):
        now = rospy.Time.now()
        if self.publishing:
            js = JointState(name=list(UR5_JOINT_NAMES), position=self.q, velocity=[0.0] * 6)
            js.header.stamp = now
            self.js.publish(js)
        kp = PersonKeypoints()
        kp.header.stamp, kp.header.frame_id = now, "base_link"
        kp.points = [Keypoint(name=n, position=Point(*p), valid=True) for n, p in FAR.items()]
        self.kp.publish(kp)

    def wait_status(self, pred, what):
        deadline = rospy.get_time() + WAIT_S
        while rospy.get_time() < deadline and not rospy.is_shutdown():
            with self.lock:
                last = self.status[-1] if self.status else None
            if last is not None and pred(last):
                return last
            rospy.sleep(0.02)
        self.fail(f"{what}: last safety/status {last}")

    def test_bad_joint_states_stop_and_fresh_ones_go(self):
        self.publishing = False
        first = self.wait_status(lambda m: m.protective_stop, "no joint state yet")
        self.assertIn("joint_states", first.reason)
        self.publishing = True
        clear = self.wait_status(lambda m: m.speed_scale == 1.0, "fresh joint states, nobody near")
        self.assertFalse(clear.protective_stop)
        self.assertGreater(clear.separation, 1.0)
        deadline = rospy.get_time() + WAIT_S      # the same cycle's scale, on its own topic
        while rospy.get_time() < deadline and not (self.scales and self.scales[-1].data == 1.0):
            rospy.sleep(0.02)
        self.assertEqual(self.scales[-1].data, 1.0, "safety/speed_scale not 1 when clear")
        self.publishing = False                                  # the arm's state stops coming
        stale = self.wait_status(lambda m: m.protective_stop, "stale joint states")
        self.assertIn("joint_states", stale.reason)
        self.assertIn("old", stale.reason)
        self.q = [0.0, float("nan"), 1.2, -1.5, -1.57, 0.0]
        self.publishing = True
        bad = self.wait_status(lambda m: m.protective_stop and "joint positions" in m.reason,
                               "NaN joint state")
        self.assertEqual(bad.speed_scale, 0.0)
        self.q = list(HOME)
        self.wait_status(lambda m: m.speed_scale == 1.0, "resume after the hold")
        # the command path: what the executive sends comes out unchanged toward the arm
        traj = JointTrajectory(joint_names=list(UR5_JOINT_NAMES))
        traj.points = [JointTrajectoryPoint(positions=HOME, time_from_start=rospy.Duration(1.0))]
        self.cmd.publish(traj)
        deadline = rospy.get_time() + WAIT_S
        while rospy.get_time() < deadline and not self.commands:
            rospy.sleep(0.02)
        self.assertTrue(self.commands, "nothing forwarded to arm_controller/command")
        self.assertEqual(list(self.commands[-1].points[0].positions), HOME)


if __name__ == "__main__":
    rospy.init_node("check_ssm_inputs")
    rostest.rosrun("bi_safety", "ssm_inputs", SsmInputs)
