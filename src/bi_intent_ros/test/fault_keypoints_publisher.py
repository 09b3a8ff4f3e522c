#!/usr/bin/env python3
"""A hostile or careless keypoints publisher for the fault-injection rostest: a node of its own
(so intent_node sees it as a separate source), idle until `fault/go` (std_msgs/Int32 = number
of messages) arrives, then publishes that many keypoints messages in `~frame` at `~rate` Hz,
stamped now (`~stamp_offset` s added), as fast as it can when `~rate` is 0. Publishes
`fault/done` (Int32, messages sent) at the end. Not a test itself."""
import rospy
from std_msgs.msg import Int32

from bi_intent.dataset import load_dataset
from bi_intent.ros import conversions
from bi_msgs.msg import PersonKeypoints


def main():
    rospy.init_node("fault_keypoints_publisher")
    ds = load_dataset(rospy.get_param("~dataset"))
    frame = rospy.get_param("~frame", "nosuch_frame")
    rate = float(rospy.get_param("~rate", 0.0))
    offset = rospy.Duration(float(rospy.get_param("~stamp_offset", 0.0)))
    tr = ds.trajectories[ds.splits["test"][0]]
    points = tr.frames()
    pub = rospy.Publisher("person/keypoints", PersonKeypoints, queue_size=10000)
    done = rospy.Publisher("fault/done", Int32, queue_size=10, latch=True)

    def go(msg):
        r = rospy.Rate(rate) if rate > 0 else None
        for k in range(msg.data):
            pub.publish(conversions.keypoints_to_msg(points[k % len(points)],
                                                     rospy.Time.now() + offset, frame,
                                                     person_id="intruder"))
            if r:
                r.sleep()
        done.publish(Int32(msg.data))

    rospy.Subscriber("fault/go", Int32, go, queue_size=1)
    rospy.spin()


if __name__ == "__main__":
    main()
