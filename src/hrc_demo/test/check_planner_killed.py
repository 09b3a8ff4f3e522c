#!/usr/bin/env python3
"""rostest node (not a pytest file): the planner service dies in the middle of a request
(dying_planner.py). Asserts what src/hrc_demo/README.md promises: the executive logs that the
service broke, plans that request in-process, carries on (the robot reaches home), no plan fails, and it
stays up."""
import json
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from rosgraph_msgs.msg import Log
from std_msgs.msg import String

from bi_msgs.msg import TaskState
from executive_probe import publish_task, wait_for_executive


class PlannerKilled(unittest.TestCase):
    def setUp(self):
        rospy.init_node("check_planner_killed", anonymous=True)
        self.lock = threading.Lock()
        self.events, self.warnings = [], []
        rospy.Subscriber("executive/events", String, self.on_event, queue_size=100)
        rospy.Subscriber("/rosout", Log, self.on_log, queue_size=1000)
        self.pub_task = rospy.Publisher("/task/state", TaskState, queue_size=1, latch=True)

    def on_event(self, msg):
        with self.lock:
            self.events.append((time.monotonic(), json.loads(msg.data)))

    def on_log(self, msg):
        if msg.name == "/executive" and msg.level >= Log.WARN:
            with self.lock:
                self.warnings.append((time.monotonic(), msg.msg))

    def wait(self, cond, timeout, what):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not rospy.is_shutdown():
            with self.lock:
                got = cond()
            if got:
                return got
            time.sleep(0.05)
        with self.lock:
            self.fail(f"timed out after {timeout} s waiting for {what} "
                      f"(events {[e['kind'] for _, e in self.events]}, warnings {self.warnings[-3:]})")

    def test_a_planner_dying_mid_request_is_survived(self):
        wait_for_executive(self, self.pub_task)
        publish_task(self.pub_task, current="milk", finished=False, event="test: fetch the milk")
        # the legs about the object plan in-process (the request cannot leave it out) and so
        # does the reaction to a new task state; the way home, started by a tick once the milk
        # is released (the sequence finished while it was carried), calls the service
        self.wait(lambda: [e for t, e in self.events if e["kind"] == "grasped"], 90, "the milk grasped")
        publish_task(self.pub_task, done=["milk"], current="", finished=True,
                     event="test: sequence finished")
        self.wait(lambda: rospy.get_param("/dying_planner/requested", False), 30,
                  "a request to the dying planner")
        t_kill = time.monotonic()
        broke = self.wait(lambda: [m for t, m in self.warnings
                                   if "planner service /dying_planner" in m and "in-process" in m],
                          20, "the executive's warning that the service broke")
        self.assertIn("in-process", broke[0])
        self.wait(lambda: [e for t, e in self.events if t > t_kill and e["kind"] == "home"],
                  60, "the robot home after the planner died")
        with self.lock:
            failed = [e for t, e in self.events if e["kind"] == "plan_failed"]
        self.assertEqual(failed, [], "a plan failed although the library could plan it")
        master = rosgraph.Master("/check_planner_killed")
        code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode("/executive")).getPid("/t")
        self.assertEqual(code, 1, "the executive does not answer")
        self.assertGreater(pid, 0)


if __name__ == "__main__":
    rostest.rosrun("hrc_demo", "planner_killed", PlannerKilled)
