#!/usr/bin/env python3
"""rostest node (not a pytest file): /joint_states stopping while the robot moves. Relays the
simulator's joint states (joint_states_sim) to the executive's joint_states, gives the
executive a subtask, cuts the relay once the motion started and restores it later. Asserts what
src/hrc_demo/README.md promises: a joints_stale event after ~joint_timeout, the robot held (the
simulator's own joint velocities fall to zero), no plan or motion while blind, then
joints_fresh and the subtask carried on (a new motion)."""
import json
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from bi_msgs.msg import TaskState

TIMEOUT = 0.5      # the executive's ~joint_timeout in joint_states_stop.test
MOVING = ("plan", "replan", "started")
from executive_probe import publish_task, wait_for_executive


class JointStatesStop(unittest.TestCase):
    def setUp(self):
        rospy.init_node("check_joint_states_stop", anonymous=True)
        self.relay = True
        self.lock = threading.Lock()
        self.events, self.speeds = [], []      # (monotonic, event) / (monotonic, max |dq|)
        self.pub_js = rospy.Publisher("joint_states", JointState, queue_size=10)
        rospy.Subscriber("joint_states_sim", JointState, self.on_sim, queue_size=10)
        rospy.Subscriber("executive/events", String, self.on_event, queue_size=100)
        self.pub_task = rospy.Publisher("/task/state", TaskState, queue_size=1, latch=True)

    def on_sim(self, msg):
        now = time.monotonic()
        if self.relay:
            self.pub_js.publish(msg)
        if msg.velocity:
            with self.lock:
                self.speeds.append((now, float(np.abs(msg.velocity[:6]).max())))

    def on_event(self, msg):
        with self.lock:
            self.events.append((time.monotonic(), json.loads(msg.data)))

    def wait_event(self, kinds, after, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                hit = [(t, e) for t, e in self.events if t >= after and e["kind"] in kinds]
            if hit:
                return hit[0]
            time.sleep(0.05)
        with self.lock:
            seen = [e["kind"] for _, e in self.events]
        self.fail(f"no {kinds} event within {timeout} s (events: {seen})")

    def test_the_robot_holds_while_blind_and_carries_on(self):
        wait_for_executive(self, self.pub_task)
        publish_task(self.pub_task, current="milk", finished=False, event="test: fetch the milk")
        t_started, _ = self.wait_event(("started",), 0.0, 60)

        self.relay = False
        t_cut = time.monotonic()
        t_stale, stale = self.wait_event(("joints_stale",), t_cut, 5)
        self.assertGreaterEqual(stale["age"], TIMEOUT)
        time.sleep(2.0)          # blind for a while: the robot must stand still meanwhile
        with self.lock:
            moving = [e["kind"] for t, e in self.events if t_stale < t and e["kind"] in MOVING]
            still = [v for t, v in self.speeds if t > t_stale + 1.0]
        self.assertEqual(moving, [], "the executive planned or moved without joint states")
        self.assertTrue(still, "no simulator joint states while blind")
        self.assertLess(max(still), 0.02, "the robot did not stop")

        self.relay = True
        t_back = time.monotonic()
        self.wait_event(("joints_fresh",), t_back, 5)
        self.wait_event(("started",), t_back, 60)


if __name__ == "__main__":
    rostest.rosrun("hrc_demo", "joint_states_stop", JointStatesStop)
