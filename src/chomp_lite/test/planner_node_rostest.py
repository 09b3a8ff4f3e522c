#!/usr/bin/env python3
"""rostest node for planner.test: calls planner_node's service and drives its replanning mode."""
import math
import time
import unittest

import numpy as np
import rospy
import rostest
from bi_msgs.msg import Sphere, VirtualObstacle
from bi_msgs.srv import PlanTrajectory, PlanTrajectoryRequest, PlanTrajectoryResponse
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from chomp_lite.planner import Planner
from chomp_lite.scenarios import load_scenarios
from chomp_lite.ros_conversions import trajectory_arrays
import rospkg
import os


def scenario():
    path = os.path.join(rospkg.RosPack().get_path("chomp_lite"), "config", "scenarios.yaml")
    return [s for s in load_scenarios(path) if s.name == "milk_to_cereal_person_banana"][0]


def obstacle_msg(spheres):
    ob = VirtualObstacle()
    ob.header.frame_id = "base_link"
    ob.header.stamp = rospy.Time.now()
    ob.kind = VirtualObstacle.KIND_ELLIPSOID
    ob.target = "banana"
    for s in spheres:
        m = Sphere()
        m.center.x, m.center.y, m.center.z = (float(v) for v in s.center)
        m.radius = float(s.radius)
        ob.spheres.append(m)
    return ob


class PlannerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planner_node_test")
        rospy.wait_for_service("/planner_node/plan", timeout=20.0)
        cls.plan = rospy.ServiceProxy("/planner_node/plan", PlanTrajectory)
        cls.sc = scenario()
        cls.spheres, _ = cls.sc.spheres_and_boxes(0)
        cls.checker = Planner()

    def test_plan_around_person(self):
        req = PlanTrajectoryRequest(start=list(self.sc.start), goal=list(self.sc.goal),
                                    obstacles=[obstacle_msg(self.spheres)])
        resp = self.plan(req)
        self.assertTrue(resp.success, resp.reason)
        self.assertEqual(resp.reason, "ok")
        self.assertEqual(resp.code, PlanTrajectoryResponse.NONE)
        self.assertGreaterEqual(resp.min_clearance, 0.0)
        pos, times, _ = trajectory_arrays(resp.trajectory, self.checker.joint_names)
        self.assertTrue(np.all(np.diff(times) > 0))
        np.testing.assert_allclose(pos[0], self.sc.start, atol=1e-9)
        np.testing.assert_allclose(pos[-1], self.sc.goal, atol=1e-9)
        v = self.checker.build_scene(self.spheres).verify_path(pos, 0.01, (-math.inf,) * 3)
        self.assertGreaterEqual(v.person_distance, 0.03)     # the node's min_clearance parameter

    def test_bad_requests_answered(self):
        bad = list(self.sc.start)
        bad[2] = float("nan")
        resp = self.plan(PlanTrajectoryRequest(start=bad, goal=list(self.sc.goal)))
        self.assertFalse(resp.success)
        self.assertIn("NaN", resp.reason)
        self.assertIn("elbow_joint", resp.reason)
        self.assertEqual(resp.code, PlanTrajectoryResponse.BAD_INPUT)
        self.assertEqual(len(resp.trajectory.points), 0)
        empty = obstacle_msg([])
        resp = self.plan(PlanTrajectoryRequest(start=list(self.sc.start), goal=list(self.sc.goal),
                                               obstacles=[empty]))
        self.assertFalse(resp.success)
        self.assertIn("empty sphere list", resp.reason)
        resp = self.plan(PlanTrajectoryRequest(joint_names=["a"] * 6, start=list(self.sc.start),
                                               goal=list(self.sc.goal)))
        self.assertFalse(resp.success)
        self.assertIn("joint_names", resp.reason)
        self.assertEqual(resp.code, PlanTrajectoryResponse.BAD_INPUT)

    def test_replanning_repairs_cut_trajectory(self):
        got = []
        rospy.Subscriber("/repaired_trajectory", JointTrajectory, got.append)
        traj_pub = rospy.Publisher("/trajectory", JointTrajectory, queue_size=1, latch=True)
        obs_pub = rospy.Publisher("/virtual_obstacle", VirtualObstacle, queue_size=1, latch=True)
        deadline = time.time() + 10.0
        while (traj_pub.get_num_connections() == 0 or obs_pub.get_num_connections() == 0) and time.time() < deadline:
            time.sleep(0.05)
        # a slow straight-line trajectory through the person's space (it cuts the ellipsoid)
        msg = JointTrajectory()
        msg.header.stamp = rospy.Time.now()
        msg.joint_names = list(self.checker.joint_names)
        for k, s in enumerate(np.linspace(0.0, 1.0, 11)):
            pt = JointTrajectoryPoint()
            pt.positions = list(self.sc.start + s * (self.sc.goal - self.sc.start))
            pt.time_from_start = rospy.Duration.from_sec(20.0 * s)
            msg.points.append(pt)
        traj_pub.publish(msg)
        time.sleep(0.3)
        self.assertEqual(got, [], "no obstacle yet: nothing to repair")
        obs_pub.publish(obstacle_msg(self.spheres))
        deadline = time.time() + 10.0
        while not got and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(got, "no repaired trajectory published")
        pos, times, stamp = trajectory_arrays(got[0], self.checker.joint_names)
        self.assertGreater(len(pos), 2)
        np.testing.assert_allclose(pos[-1], self.sc.goal, atol=1e-6)
        v = self.checker.build_scene(self.spheres).verify_path(pos, 0.01, (-math.inf,) * 3)
        self.assertGreaterEqual(v.person_distance, 0.03)
        self.assertGreater(stamp, msg.header.stamp.to_sec())


if __name__ == "__main__":
    rostest.rosrun("chomp_lite", "planner_service_and_replanning", PlannerNodeTest)
