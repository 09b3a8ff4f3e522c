#!/usr/bin/env python3
"""Test helper (not a pytest file): a PlanTrajectory service that dies in the middle of its
first request (marks ~requested, then the process exits without answering)."""
import os
import time

import rospy
from bi_msgs.srv import PlanTrajectory


def handle(_req):
    rospy.set_param("~requested", True)
    time.sleep(0.2)
    os._exit(3)


if __name__ == "__main__":
    rospy.init_node("dying_planner")
    rospy.Service("/dying_planner", PlanTrajectory, handle)
    rospy.spin()
