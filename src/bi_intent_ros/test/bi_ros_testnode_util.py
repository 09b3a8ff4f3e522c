"""Shared boilerplate of the bi_intent_ros rostest nodes (rostest_bi_ros_*.py): polling with a
timeout in wall time, the intent node's stats service, and the node's entry point. Unique module
name: one pytest run collects the whole workspace (this file holds no tests)."""
import json
import os
import subprocess
import sys
import time

import rospy
import rostest
from std_srvs.srv import Trigger

PKG = "bi_intent_ros"


def wait_for(cond, timeout, what, period=0.02):
    """Poll cond() every `period` s of wall time (some graphs run on sim time) until it is true;
    AssertionError naming `what` after `timeout` s."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return
        time.sleep(period)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def stats_client(timeout, service="intent_node/stats"):
    """Wait up to `timeout` s for the intent node's stats service; returns a function that
    calls it and gives its JSON message as a dict."""
    rospy.wait_for_service(service, timeout)
    proxy = rospy.ServiceProxy(service, Trigger)
    return lambda: json.loads(proxy().message)


def run_test_node(name, case):
    """The `if __name__ == "__main__"` of a rostest node: init the node `name`, run `case`."""
    rospy.init_node(name)
    rostest.rosrun(PKG, name, case, sys.argv)


def refused_model_output(case, model_path, node_name):
    """Start a second intent_node (`node_name`) with the model file `model_path`: `case` fails
    unless it exits non-zero saying it cannot load the model; returns what it printed."""
    node = subprocess.run(
        ["rosrun", PKG, "intent_node", f"__name:={node_name}", f"_model:={model_path}"],
        capture_output=True, text=True, timeout=30, env=dict(os.environ))
    out = node.stdout + node.stderr
    case.assertNotEqual(node.returncode, 0, out)
    case.assertIn("cannot load the model", out)
    return out
