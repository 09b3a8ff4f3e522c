#!/usr/bin/env python3
"""The intent node's own work per keypoints message, in process (no master), for 3 to 1000
objects, against the camera's frame period (33 ms at 30 Hz):

    bin/ws-env python src/bi_intent_ros/scripts/bench_node_cost.py [--frames 200] [--sizes 3,30,300,1000]

Per message, as intent_node does it: the keypoints message decoded from its bytes, the
pipeline step (stamp window, camera->base, IntentFilter.update with its evidence), the
posterior message built and serialised, and the marker array built and serialised (what
rospy does on publish). Markers are timed both ways the node can run: every frame, and
throttled to `~marker_rate` = 10 Hz (one array every third frame at 30 Hz), and as the node
did before large scenes were drawn compactly ("before": a marker and a text per object, the
hypothesis messages built anew each frame), in the same run.
The model is `switching_intention` trained on the default dataset (the shipped DiscreteBN is
tied to its three objects); objects beyond 3 are drawn on the table. Figures are medians and
p99 in ms over `--frames` frames of the default test split, with the load average beside them.
"""
import argparse
import io
import statistics
import time
from pathlib import Path

import numpy as np
import rospy
from bi_msgs.msg import PersonKeypoints

from bi_intent.dataset import SceneObject, load_dataset
from bi_intent.filter import IntentFilter
from bi_intent.pipeline import train
from bi_intent.ros import conversions
from bi_intent.ros.intent_pipeline import IntentPipeline
from bi_intent.ros.markers import MarkerBuilder, MarkerStyle, MarkerThrottle

DATA = Path(__file__).resolve().parents[1] / "data" / "mrl1_default"


def table_objects(n, scene, rng):
    if n <= len(scene.objects):
        return list(scene.objects[:n])
    affs = ("flexion", "neutral", "both")
    extra = [SceneObject(f"o{i}", np.array([rng.uniform(0.3, 0.7), rng.uniform(-0.6, 0.6),
                                            rng.uniform(0.0, 0.2)]), affs[i % 3],
                         np.array([0.08, 0.08, 0.2])) for i in range(n - len(scene.objects))]
    return list(scene.objects) + extra


def serialise(msg):
    buf = io.BytesIO()
    msg.serialize(buf)
    return buf.getvalue()


def loadavg():
    return Path("/proc/loadavg").read_text().split()[0]


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(q / 100 * (len(xs) - 1))))]


def run(model, scene, objects, frames, marker_rate, before=False):
    """before=True: the node as it was (a marker per object and text at any size, the
    hypothesis messages built anew each frame), the peer measured in the same run."""
    pipe = IntentPipeline(model, objects, IntentFilter, camera=scene.camera,
                          camera_frame=scene.frame, max_age=0, max_future=0)
    markers = MarkerBuilder(scene.base_frame, MarkerStyle(detail_max_objects=10 ** 9) if before else None)
    throttle = MarkerThrottle(marker_rate)
    reuse = None if before else {}
    parts = {"decode": [], "step": [], "posterior": [], "markers": [], "total": []}
    for k, (stamp, data) in enumerate(frames):
        t0 = time.perf_counter()
        msg = PersonKeypoints().deserialize(data)
        points, _ = conversions.keypoints_from_msg(msg)
        t1 = time.perf_counter()
        res = pipe.step(stamp, stamp, points, scene.base_T_camera, "p", scene.frame)
        t2 = time.perf_counter()
        serialise(conversions.posterior_to_msg(res.posterior, msg.header.stamp, scene.base_frame,
                                              reuse))
        t3 = time.perf_counter()
        if throttle.due(stamp):
            serialise(markers.build(res.posterior, pipe.objects, msg.header.stamp))
        t4 = time.perf_counter()
        for key, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t4 - t0)):
            parts[key].append(dt * 1e3)
    return parts


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--sizes", default="3,30,300,1000")
    a = ap.parse_args(argv)
    ds = load_dataset(DATA)
    model = train(ds, "switching_intention")
    scene = ds.scene
    frames = []
    t = 1000.0
    for tr in ds.split("test"):
        for k in range(len(tr)):
            pts = tr.frame(k)
            msg = conversions.keypoints_to_msg(pts, rospy.Time.from_sec(t), scene.frame, person_id="p")
            frames.append((t, serialise(msg)))
            t += 1 / 30
            if len(frames) >= a.frames:
                break
        if len(frames) >= a.frames:
            break
    rng = np.random.default_rng(0)
    print(f"intent node work per message, {len(frames)} frames, ms (median / p99); frame period 33.3 ms")
    print(f"{'objects':>7s} {'markers':>10s} {'decode':>13s} {'step':>13s} {'posterior':>13s} "
          f"{'marker array':>13s} {'total':>13s}  load")
    for n in [int(x) for x in a.sizes.split(",")]:
        objects = table_objects(n, scene, rng)
        for label, rate, before in (("before", 0.0, True), ("every", 0.0, False), ("10 Hz", 10.0, False)):
            parts = run(model, scene, objects, frames, rate, before)
            cells = " ".join(f"{statistics.median(v):6.2f}/{pct(v, 99):6.2f}" for v in parts.values())
            print(f"{n:7d} {label:>10s} {cells}  {loadavg()}")


if __name__ == "__main__":
    main()
