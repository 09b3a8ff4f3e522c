#!/usr/bin/env python3
"""The README's rviz picture of the virtual obstacle (src/ur5_virtual_obstacle/doc/rviz_replay.png):
runs `roslaunch ur5_virtual_obstacle replay.launch headless:=true` on a roscore of its own (free
port), replaying one test trajectory, and takes a screenshot of rviz (rviz/replay.rviz under Xvfb)
while the obstacle node shows an ellipsoid, once rviz has had `--rviz-start` seconds to load; of
one reach it keeps the shot with the longest ellipsoid (the hand far from the object). Exits
non-zero when rviz shows a display in error (hrc_demo.rviz_status) or nothing came in time.

  bin/ws-env python scripts/replay_snapshot.py out/figures/rviz_replay.png [--trajectory milk_08]
"""
import argparse
import os
import signal
import socket
import subprocess
import sys
import time

from bi_cli import existing_output


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="PNG to write")
    ap.add_argument("--trajectory", default="milk_08", help="test trajectory to replay (default milk_08)")
    ap.add_argument("--after", type=float, default=0.2,
                    help="seconds between an obstacle message and its screenshot (rviz drawing it; default 0.2)")
    ap.add_argument("--rviz-start", type=float, default=8.0,
                    help="seconds rviz gets to load before a moment counts (default 8)")
    ap.add_argument("--timeout", type=float, default=120.0, help="give up after this many s (default 120)")
    ap.add_argument("--force", action="store_true", help="overwrite an existing picture")
    a = ap.parse_args(argv)
    refused = existing_output(a.out, a.force, "picture", "replay_snapshot")
    if refused:
        ap.exit(2, refused + "\n")
    port = free_port()
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{port}"
    log = open(f"{a.out}.launch.log", "w")
    cmd = ["roslaunch", "-p", str(port), "ur5_virtual_obstacle", "replay.launch", "headless:=true",
           f"trajectory:={a.trajectory}", "loop:=true"]
    print("[replay_snapshot] " + " ".join(cmd), flush=True)
    launch = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        return snapshot(a, launch)
    finally:
        if launch.poll() is None:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
        log.close()


def snapshot(a, launch):
    import rospy
    from bi_msgs.msg import VirtualObstacle

    from hrc_demo.rviz_status import in_error, status_pixels
    from hrc_demo.xvfb import read_rgb, screenshot

    deadline = time.monotonic() + a.timeout
    while time.monotonic() < deadline:          # the master comes up with the launch
        if launch.poll() is not None:
            print(f"[replay_snapshot] FAILED: roslaunch exited ({launch.returncode}), log {a.out}.launch.log")
            return 1
        try:
            rospy.init_node("replay_snapshot", anonymous=True, disable_signals=True)
            break
        except (rospy.ROSException, ConnectionError, OSError):
            time.sleep(0.5)
    state = {"length": 0.0}     # major axis (m) of the ellipsoid shown now, 0 when none

    def on_obstacle(msg):
        state["length"] = (2 * max(msg.semi_axes.x, msg.semi_axes.y, msg.semi_axes.z)
                           if msg.kind == VirtualObstacle.KIND_ELLIPSOID else 0.0)

    rospy.Subscriber("/virtual_obstacle", VirtualObstacle, on_obstacle, queue_size=10)
    display, shown = "", None
    best, tmp = 0.0, f"{a.out}.tmp.png"
    while time.monotonic() < deadline:
        if not display:
            display = rospy.get_param("/headless_display", "")
            shown = time.monotonic() if display else None
            continue
        if time.monotonic() - shown < a.rviz_start:
            time.sleep(0.2)
            continue
        length = state["length"]
        if length == 0.0:
            if best > 0.0:
                break               # one whole reach seen: keep the best shot of it
            time.sleep(0.05)
            continue
        time.sleep(a.after)          # let rviz draw what came in
        if state["length"] > 0.0 and screenshot(display, tmp) and length > best:
            best = length
            os.replace(tmp, a.out)
    if best == 0.0:
        print(f"[replay_snapshot] FAILED: no ellipsoid shown within {a.timeout:.0f} s "
              f"(display {display or 'none'}), log {a.out}.launch.log")
        return 1
    if os.path.exists(tmp):
        os.remove(tmp)
    print(f"[replay_snapshot] the longest ellipsoid of the reach: {best:.2f} m")
    counts = status_pixels(read_rgb(a.out))
    print(f"[replay_snapshot] wrote {a.out}; rviz Displays panel status pixels {counts}")
    if in_error(counts):
        print("[replay_snapshot] FAILED: a display is in error in the screenshot")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
