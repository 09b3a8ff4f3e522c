"""The monitor's output as bi_msgs/SafetyStatus and back (the demo's recorder reads it back),
and the rviz markers with and without a person."""
import math

import numpy as np
import pytest
import rospy
from visualization_msgs.msg import Marker

from bi_safety import ros_io
from bi_safety.monitor import SsmMonitor
from bi_safety.params import SsmParams
from bi_safety.record import SsmRecord

Q = np.zeros(6)
DQ = np.array([0.3, 0, 0, 0, 0, 0])


@pytest.fixture(scope="module")
def outputs():
    m = SsmMonitor(SsmParams())
    m.observe(0.0, {"nose": np.array([1.4, 0.0, 0.45]), "chin": np.array([1.4, 0.0, 0.38]),
                    "wrist": np.array([1.0, 0.0, 0.1])})
    seen = m.step(0.0, Q, DQ)
    nobody = SsmMonitor(SsmParams()).step(0.0, Q, DQ)
    return seen, nobody


def test_status_round_trip_keeps_what_the_record_uses(outputs):
    seen, _ = outputs
    msg = ros_io.status_msg(seen, 3, rospy.Time(12.5), "base_link")
    assert msg.protective_stops == 3 and msg.header.frame_id == "base_link"
    assert msg.protective_distance == pytest.approx(seen.terms["S_p"])
    assert msg.person_term == pytest.approx(seen.terms["S_h"])
    back = ros_io.output_from_status(msg)
    for k in ("scale", "stop", "state", "reason", "S", "S_p", "margin", "moving", "first_sight",
              "arm_link", "person_part"):
        assert getattr(back, k) == pytest.approx(getattr(seen, k)) if isinstance(
            getattr(seen, k), float) else getattr(back, k) == getattr(seen, k), k
    assert back.t == pytest.approx(12.5)
    assert back.arm_point == pytest.approx(seen.arm_point)
    a, b = SsmRecord(), SsmRecord()
    a.add(seen, 0.02)
    b.add(back, 0.02)
    assert a.summary() == b.summary()


def test_markers_show_s_p_around_the_arm_and_the_scale(outputs):
    seen, nobody = outputs
    zone, line, text = ros_io.markers(seen, rospy.Time(1.0), "base_link")
    assert zone.action == Marker.ADD and zone.scale.x == pytest.approx(2 * seen.S_p)
    assert (zone.pose.position.x, zone.pose.position.y) == pytest.approx(seen.arm_point[:2])
    assert f"{100 * seen.scale:.0f} %" in text.text
    zone, line, text = ros_io.markers(nobody, rospy.Time(1.0), "base_link")
    assert zone.action == Marker.DELETE and line.action == Marker.DELETE
    assert "speed 100 %" in text.text and not math.isfinite(nobody.S)
    back = ros_io.output_from_status(ros_io.status_msg(nobody, 0, rospy.Time(1.0), "base_link"))
    assert back.arm_point is None and back.S == math.inf
