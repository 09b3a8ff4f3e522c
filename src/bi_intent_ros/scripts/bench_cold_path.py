#!/usr/bin/env python3
"""Why intent_node is slower at 30 Hz than at 1 kHz: the same per-message work, timed step by
step in one process (no ROS master), back to back and with a camera frame's idle gap between
messages. Prints the median microseconds of each step for both.

    bin/ws-env python src/bi_intent_ros/scripts/bench_cold_path.py [--gap-ms 33] [--repeats 3]
"""
import argparse
import io
import pathlib
import time

import numpy as np
import rospy
from bi_msgs.msg import Keypoint, PersonKeypoints

from bi_intent.dataset import load_dataset
from bi_intent.filter import IntentFilter
from bi_intent.model_io import load_model
from bi_intent.ros import conversions

STEPS = ("deserialize", "message to points", "features", "step", "posterior+evidence",
         "posterior message", "serialize")


def serialized_frames(traj, frame):
    """Every frame of a trajectory as a serialized PersonKeypoints, as it arrives off the wire."""
    out = []
    for k in range(len(traj.t)):
        msg = PersonKeypoints()
        msg.header.frame_id = frame
        msg.header.stamp = rospy.Time.from_sec(float(traj.t[k]) + 1.0)
        for name, xyz in traj.points.items():
            kp = Keypoint(name=name, valid=bool(np.all(np.isfinite(xyz[k]))))
            if kp.valid:
                kp.position.x, kp.position.y, kp.position.z = (float(v) for v in xyz[k])
            msg.points.append(kp)
        buf = io.BytesIO()
        msg.serialize(buf)
        out.append(buf.getvalue())
    return out


def one_message(raw, filt, base_T_camera, reuse):
    """The node's per-message path (IntentPipeline.step's filter call split into its parts):
    the filter moves the camera-frame points it reads to the base frame itself."""
    t = [time.perf_counter()]
    msg = PersonKeypoints().deserialize(raw)
    t.append(time.perf_counter())
    points, _ = conversions.keypoints_from_msg(msg)
    t.append(time.perf_counter())
    frame = filt.features(msg.header.stamp.to_sec(), points, base_T_camera, base_T_camera)
    t.append(time.perf_counter())
    filt.step(frame)
    t.append(time.perf_counter())
    post = filt.posterior(frame)
    t.append(time.perf_counter())
    out = conversions.posterior_to_msg(post, msg.header.stamp, "base_link", reuse)
    t.append(time.perf_counter())
    out.serialize(io.BytesIO())
    t.append(time.perf_counter())
    return np.diff(t) * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--gap-ms", type=float, default=1000.0 / 30.0)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args(argv)
    root = pathlib.Path(__file__).resolve().parents[1]
    ds = load_dataset(root / "data/mrl1_default")
    traj = ds.trajectories[ds.splits["test"][0]]
    frames = serialized_frames(traj, ds.scene.frame) * args.repeats
    filt = IntentFilter(load_model(), ds.scene.objects, camera=ds.scene.camera)
    print(f"{len(frames)} keypoints messages of {traj.id}, median us per step")
    print(f"{'gap':>8} " + " ".join(f"{s:>18}" for s in STEPS) + f" {'total':>8}")
    for gap in (0.0, args.gap_ms / 1000.0):
        filt.reset()
        rows, reuse = [], {}
        for raw in frames:
            rows.append(one_message(raw, filt, ds.scene.base_T_camera, reuse))
            if gap:
                time.sleep(gap)
        med = np.median(np.array(rows), axis=0)
        print(f"{gap * 1000:6.1f}ms " + " ".join(f"{v:18.0f}" for v in med) + f" {med.sum():8.0f}")


if __name__ == "__main__":
    main()
