#!/usr/bin/env python3
"""rostest node (not a pytest file): rviz under Xvfb (hrc_demo/headless_rviz, software GL)
really draws markers, each where it should be. Three cubes in base_link seen from above
(render_test.rviz: TopDownOrtho, x to the right, y up): red at +x, blue at +y, green at -x.
The screenshot (`import -window root`) must show each colour as a blob, placed accordingly."""
import pathlib
import tempfile
import time
import unittest

import numpy as np
import rospkg
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from visualization_msgs.msg import Marker, MarkerArray

from hrc_demo.xvfb import read_rgb, screenshot

CUBES = {"red": ((0.6, 0.0), (1.0, 0.0, 0.0)), "blue": ((0.0, 0.6), (0.0, 0.0, 1.0)),
         "green": ((-0.6, 0.0), (0.0, 1.0, 0.0))}


def markers():
    out = []
    for k, (name, ((x, y), rgb)) in enumerate(CUBES.items()):
        m = Marker()
        m.header.frame_id = "base_link"
        m.ns, m.id, m.type, m.action = "render_test", k, Marker.CUBE, Marker.ADD
        m.pose.position.x, m.pose.position.y = x, y
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = 0.2
        m.color.r, m.color.g, m.color.b, m.color.a = (*rgb, 1.0)
        out.append(m)
    return MarkerArray(markers=out)


def blobs(img):
    """Centroid (x, y) in pixels and pixel count of each pure colour."""
    r, g, b = (img[:, :, i].astype(int) for i in range(3))
    masks = {"red": (r > 150) & (g < 80) & (b < 80), "green": (g > 150) & (r < 80) & (b < 80),
             "blue": (b > 150) & (r < 80) & (g < 80)}
    out = {}
    for name, m in masks.items():
        ys, xs = np.nonzero(m)
        out[name] = (float(xs.mean()) if len(xs) else None, float(ys.mean()) if len(ys) else None,
                     int(m.sum()))
    return out


class RvizRender(unittest.TestCase):
    def test_markers_are_drawn_in_place(self):
        rospy.init_node("check_rviz_render", anonymous=True)
        tfb = tf2_ros.StaticTransformBroadcaster()
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = "base_link", "render_test_frame"
        t.transform.rotation.w = 1.0
        tfb.sendTransform(t)
        pub = rospy.Publisher("/render_test/markers", MarkerArray, queue_size=1, latch=True)
        pub.publish(markers())
        deadline = time.monotonic() + 90  # rviz with software GL starts slowly on a loaded machine
        display = ""
        while time.monotonic() < deadline and not display:
            display = rospy.get_param("/headless_display", "")
            time.sleep(0.2)
        self.assertTrue(display, "headless_rviz never set /headless_display")
        # rviz's output goes beside the nodes' logs, not into the system temp folder
        logs = list(pathlib.Path(rospkg.get_log_dir()).glob(f"headless_rviz_{display[1:]}_*.log"))
        self.assertTrue(logs, f"no headless_rviz_{display[1:]}_*.log in {rospkg.get_log_dir()}")
        shot = pathlib.Path(tempfile.mkdtemp()) / "render.png"
        found = None
        while time.monotonic() < deadline:
            pub.publish(markers())
            if screenshot(display, shot):
                found = blobs(read_rgb(shot))
                if all(v[2] > 200 for v in found.values()):
                    break
            time.sleep(1.0)
        self.assertIsNotNone(found, "no screenshot taken")
        for name, (_, _, n) in found.items():
            self.assertGreater(n, 200, f"{name} marker not drawn: {found}")
        (rx, ry, _), (bx, by, _), (gx, gy, _) = found["red"], found["blue"], found["green"]
        # +x to the right, +y up on screen; 0.6 m at 250 px/m is 150 px
        self.assertGreater(rx - gx, 200, found)
        self.assertLess(abs(ry - gy), 20, found)
        self.assertLess(by, ry - 100, found)
        self.assertLess(abs(bx - (rx + gx) / 2), 20, found)


if __name__ == "__main__":
    rostest.rosrun("hrc_demo", "check_rviz_render", RvizRender)
