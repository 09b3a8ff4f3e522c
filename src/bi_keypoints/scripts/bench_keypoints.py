#!/usr/bin/env python3
"""Benchmark of the keypoints pipeline: FPS and per-stage latency at 640x480 and 1280x800.

Input: scikit-image's astronaut photograph scaled to the frame height and padded to the width,
shifted by a few pixels from frame to frame (so tracking has something to follow), with a
synthetic plane 0.8 m away as depth. Stages: landmarks (MediaPipe face mesh + hands), deprojection
(depth window medians + pinhole), head pose (solvePnP). Two modes in the same run:
`tracking` (static_image_mode=False, the node's default for video) and, as the peer,
`static` (detectors on every frame).

    bin/ws-env python src/bi_keypoints/scripts/bench_keypoints.py [--frames 150]
"""
import argparse
import os
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from bi_keypoints.camera import Intrinsics  # noqa: E402
from bi_keypoints.landmarks import LandmarkDetector  # noqa: E402
from bi_keypoints.pipeline import KeypointPipeline  # noqa: E402


def make_frames(width, height, n_shifts=8):
    import cv2
    import skimage.data

    face = cv2.resize(skimage.data.astronaut(), (height, height), interpolation=cv2.INTER_AREA)
    canvas = np.full((height, width, 3), 128, np.uint8)
    x0 = (width - height) // 2
    canvas[:, x0:x0 + height] = face
    return [np.roll(canvas, (k % 4) - 2, axis=1) for k in range(n_shifts)]


def bench(width, height, frames, static):
    imgs = make_frames(width, height)
    depth = np.full((height, width), 0.8, np.float32)
    f = 0.8 * width  # about a 64 degree horizontal field of view, like a D455 colour stream
    intr = Intrinsics(f, f, (width - 1) / 2.0, (height - 1) / 2.0, width, height)
    with LandmarkDetector(static_image_mode=static) as det:
        pipe = KeypointPipeline(det)
        for k in range(5):  # warm-up: graph start, first detection
            pipe.process(imgs[k % len(imgs)], depth, intr)
        stages = {"landmarks": [], "deprojection": [], "head_pose": [], "landmarks_face": [],
                  "landmarks_hands": []}
        totals, faces = [], 0
        t_start = time.perf_counter()
        for k in range(frames):
            t0 = time.perf_counter()
            r = pipe.process(imgs[k % len(imgs)], depth, intr)
            totals.append((time.perf_counter() - t0) * 1e3)
            faces += r.head_pose is not None
            for s, v in r.timings_ms.items():
                stages[s].append(v)
        wall = time.perf_counter() - t_start
    return frames / wall, stages, totals, faces


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=150, help="timed frames per case")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore", message="SymbolDatabase.GetPrototype")
    print("bi_keypoints benchmark: %d frames per case, %d CPUs" % (args.frames, os.cpu_count()))
    print("ms columns: median / p90; landmarks = face mesh + hands (split in the last columns)")
    print("%-9s %-8s %5s %5s | %-13s | %-13s | %-13s | %-13s | %-13s | %s" % (
        "size", "mode", "FPS", "faces", "landmarks", "deprojection", "head_pose", "total",
        "face mesh", "hands"))
    for width, height in ((640, 480), (1280, 800)):
        for static in (False, True):
            fps, stages, totals, faces = bench(width, height, args.frames, static)
            stages["total"] = totals
            cells = ["%5.2f / %5.2f" % (np.median(stages[s]), np.percentile(stages[s], 90))
                     for s in ("landmarks", "deprojection", "head_pose", "total",
                               "landmarks_face", "landmarks_hands")]
            print("%-9s %-8s %5.1f %5d | %s" % (
                "%dx%d" % (width, height), "static" if static else "tracking", fps, faces,
                " | ".join(cells)))


if __name__ == "__main__":
    main()
