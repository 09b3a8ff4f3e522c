#!/usr/bin/env python3
"""rostest node (not a pytest file): on the ROS graph of ssm_stop.test (sim_node, ssm_monitor),
the simulated person walks into the arm's path (ssm_scenario.py) and the arm stops before
contact, with S - S_p >= 0 throughout its motion; after the person leaves it finishes its reach.
Then keypoints in a frame with no transform to the base: a stop naming it, lifted after the hold.

This node publishes the person's keypoints (base frame, 30 Hz) and the arm's trajectory (to
safety/arm_command: the monitor forwards it to arm_controller/command), and records safety/status,
sim/status and joint_states."""
import pathlib
import sys
import threading
import unittest

import numpy as np
import rospy
import rostest
from bi_msgs.msg import Keypoint, PersonKeypoints, SafetyStatus, SimStatus
from geometry_msgs.msg import Point
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from bi_robot.joints import UR5_JOINT_NAMES

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import ssm_scenario as sc  # noqa: E402

END_S = 13.0      # the person leaves at 6 s; lost_hold 2 s + hold 0.5 s, then the rest of the reach


class SsmStop(unittest.TestCase):
    def test_arm_stops_before_contact(self):
        lock = threading.Lock()
        status, sim, joints = [], [], []

        def on_status(m):
            with lock:
                status.append((m.header.stamp.to_sec(), m.arm_moving, m.margin, m.protective_stop,
                               m.speed_scale, m.separation, m.reason))

        def on_sim(m):
            with lock:
                sim.append((m.header.stamp.to_sec(), m.contacts, m.trajectory_done))

        def on_js(m):
            with lock:
                joints.append((m.header.stamp.to_sec(), float(np.abs(m.velocity[:6]).max()),
                               np.array(m.position[:6])))

        rospy.Subscriber("/safety/status", SafetyStatus, on_status, tcp_nodelay=True)
        rospy.Subscriber("/sim/status", SimStatus, on_sim, tcp_nodelay=True)
        rospy.Subscriber("/joint_states", JointState, on_js, tcp_nodelay=True)
        kp_pub = rospy.Publisher("/person/keypoints", PersonKeypoints, queue_size=5)
        cmd_pub = rospy.Publisher("/safety/arm_command", JointTrajectory, queue_size=1, latch=True)
        deadline = rospy.get_time() + 60.0
        while not (status and sim and joints) and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        self.assertTrue(status and sim and joints, "no safety/status, sim/status or joint_states")
        rospy.sleep(0.5)                          # subscriptions to our publishers settle
        t0 = rospy.get_time()
        sent = False
        rate = rospy.Rate(30)
        while rospy.get_time() - t0 < END_S and not rospy.is_shutdown():
            t = rospy.get_time() - t0
            pts = sc.person_points(t)
            if pts is not None:
                msg = PersonKeypoints()
                msg.header.stamp, msg.header.frame_id = rospy.Time.now(), "base_link"
                msg.points = [Keypoint(name=n, position=Point(*p), valid=True)
                              for n, p in pts.items()]
                kp_pub.publish(msg)
            if not sent and t >= sc.TRAJ_START:
                traj = JointTrajectory(joint_names=list(UR5_JOINT_NAMES))
                traj.header.stamp = rospy.Time(0)
                traj.points = [JointTrajectoryPoint(positions=sc.HOME.tolist(), velocities=[0.0] * 6,
                                                    time_from_start=rospy.Duration(0.0)),
                               JointTrajectoryPoint(positions=sc.REACH.tolist(), velocities=[0.0] * 6,
                                                    time_from_start=rospy.Duration(sc.TRAJ_DURATION))]
                cmd_pub.publish(traj)
                sent = True
            rate.sleep()
        rospy.sleep(0.5)
        with lock:
            status_, sim_, joints_ = list(status), list(sim), list(joints)
        since = [s for s in status_ if s[0] >= t0]
        moving = [s for s in since if s[1]]
        self.assertTrue(moving, "the arm never moved")
        self.assertTrue(any(s[3] for s in since), "no protective stop")
        worst = min(moving, key=lambda s: s[2])
        self.assertGreaterEqual(worst[2], 0.0, f"S - S_p < 0 while moving: {worst}")
        contacts = [s for s in sim_ if s[0] >= t0 and s[1] > 0]
        self.assertEqual(contacts, [], "arm-person contact")
        # at rest while the person stands in its path (they stand from ~2.1 s to 6 s)
        standing = [v for ts, v, _ in joints_ if t0 + 4.5 <= ts < t0 + sc.LEAVE_AT]
        self.assertTrue(standing)
        self.assertLess(max(standing), 0.01, "the arm moved while the person stood in its path")
        # and after they left, the reach was completed
        self.assertLess(float(np.abs(joints_[-1][2] - sc.REACH).max()), 5e-3,
                        f"the reach did not finish: {joints_[-1][2]}")

    def test_keypoints_without_a_transform_stop_the_arm(self):
        """(runs after the reach: unittest takes the methods in name order)"""
        last = []
        rospy.Subscriber("/safety/status", SafetyStatus, last.append, tcp_nodelay=True)
        kp_pub = rospy.Publisher("/person/keypoints", PersonKeypoints, queue_size=5)

        def wait_for(pred, seconds, publish_bad):
            deadline = rospy.get_time() + seconds
            while rospy.get_time() < deadline and not rospy.is_shutdown():
                if publish_bad:
                    msg = PersonKeypoints()
                    msg.header.stamp, msg.header.frame_id = rospy.Time.now(), "no_such_camera"
                    msg.points = [Keypoint(name=n, position=Point(*p), valid=True)
                                  for n, p in sc.person_points(0.0).items()]
                    kp_pub.publish(msg)
                if last and pred(last[-1]):
                    return last[-1]
                rospy.sleep(1 / 30)
            return None

        clear = wait_for(lambda m: m.speed_scale == 1.0, 30.0, False)
        self.assertIsNotNone(clear, "the monitor is not clear before the test")
        stop = wait_for(lambda m: m.protective_stop, 10.0, True)
        self.assertIsNotNone(stop, "keypoints without a transform did not stop the arm")
        self.assertIn("no transform no_such_camera", stop.reason)
        self.assertEqual(stop.speed_scale, 0.0)
        resumed = wait_for(lambda m: m.speed_scale == 1.0, 10.0, False)
        self.assertIsNotNone(resumed, "no resume after the bad frames stopped")


if __name__ == "__main__":
    rospy.init_node("check_ssm_stop")
    rostest.rosrun("bi_safety", "ssm_stop", SsmStop)
