#!/usr/bin/env python3
"""rostest node (not a pytest file): the executive's trajectories reach the simulator 0.3 s
late (relayed by this node). Asserts what src/hrc_demo/README.md promises: the executive waits
for the simulator to start each trajectory (it judges a motion's end by the simulator's status,
not by the clock), so the subtask completes with every leg in order (grasped, released, home),
every trajectory sent is the one the simulator follows, and none is lost."""
import json
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

from bi_msgs.msg import SimStatus, TaskState

DELAY = 0.3
from executive_probe import publish_task, wait_for_executive


class CommandDelayed(unittest.TestCase):
    def setUp(self):
        rospy.init_node("check_command_delayed", anonymous=True)
        self.lock = threading.Lock()
        self.events, self.sent, self.followed = [], [], set()
        self.pub_cmd = rospy.Publisher("/sim/command", JointTrajectory, queue_size=10)
        rospy.Subscriber("/sim/command_delayed", JointTrajectory, self.on_command, queue_size=10)
        rospy.Subscriber("/sim/status", SimStatus, self.on_status, queue_size=100)
        rospy.Subscriber("executive/events", String, self.on_event, queue_size=100)
        self.pub_task = rospy.Publisher("/task/state", TaskState, queue_size=1, latch=True)

    def on_command(self, msg):
        with self.lock:
            self.sent.append(msg.header.stamp)
        threading.Timer(DELAY, self.pub_cmd.publish, args=(msg,)).start()

    def on_status(self, msg):
        if not msg.trajectory_stamp.is_zero():
            with self.lock:
                self.followed.add(msg.trajectory_stamp)

    def on_event(self, msg):
        with self.lock:
            self.events.append(json.loads(msg.data)["kind"])

    def wait(self, cond, timeout, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            time.sleep(0.05)
        with self.lock:
            self.fail(f"timed out after {timeout} s waiting for {what} (events {self.events})")

    def publish(self, **kw):
        publish_task(self.pub_task, **kw)

    def test_a_delayed_command_topic_loses_nothing(self):
        wait_for_executive(self, self.pub_task)
        self.publish(current="milk", finished=False, event="test: fetch the milk")
        self.wait(lambda: "grasped" in self.events, 90, "the milk grasped")
        self.publish(current="", done=["milk"], finished=True, event="test: sequence finished")
        self.wait(lambda: "home" in self.events, 90, "the robot home")
        with self.lock:
            order = [k for k in self.events if k in ("started", "grasped", "released", "home")]
            self.assertEqual(order, ["started", "grasped", "released", "home"], self.events)
            self.assertNotIn("plan_failed", self.events)
            self.assertGreaterEqual(len(self.sent), 4)
            missing = [s for s in self.sent if s not in self.followed]
        self.assertEqual(missing, [], "trajectories sent that the simulator never followed")


if __name__ == "__main__":
    rostest.rosrun("hrc_demo", "command_delayed", CommandDelayed)
