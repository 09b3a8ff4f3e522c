"""Shared by the executive's fault rostests (check_*.py): wait for the executive on /task/state
and hand it a one-object task sequence."""
import time

import rospy

from bi_msgs.msg import TaskState


def wait_for_executive(case, pub_task, timeout=30.0):
    """Fail `case` unless the executive subscribes to `pub_task` within `timeout` s."""
    end = time.monotonic() + timeout
    while pub_task.get_num_connections() == 0 and time.monotonic() < end:
        time.sleep(0.1)
    case.assertGreater(pub_task.get_num_connections(), 0, "executive not on /task/state")


def publish_task(pub_task, obj="milk", **kw):
    """A TaskState of the sequence [obj] stamped now (kw: current, done, finished, event)."""
    task = TaskState(sequence=[obj], pending=[], **kw)
    task.header.stamp = rospy.Time.now()
    pub_task.publish(task)
