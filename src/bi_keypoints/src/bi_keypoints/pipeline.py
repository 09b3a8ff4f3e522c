"""One RGB-D frame -> the person's nine keypoints in the optical frame and the head pose.

Stages (timed separately for the benchmark): landmarks (MediaPipe), deprojection (depth window
+ pinhole), head pose (solvePnP). Plain Python; the node turns the result into messages.
"""
import time

import numpy as np

from .camera import deproject_pixels
from .hand_choice import choose_hand
from .head_pose import estimate_head_pose, scale_to_depth
from .image_conv import COLOUR_ENCODINGS, DEPTH_ENCODINGS
from .landmarks import FACE_NAMES, HAND_NAMES

KEYPOINT_NAMES = FACE_NAMES + HAND_NAMES


class FrameMismatchError(ValueError):
    """Colour and depth (or camera info) that do not describe the same aligned image."""


def check_frame_pair(colour_shape, colour_encoding, depth_shape, depth_encoding, intrinsics=None):
    """Raise FrameMismatchError (naming what differs) unless the colour image, the aligned depth
    image and the intrinsics agree in size and the encodings are supported."""
    if colour_encoding not in COLOUR_ENCODINGS:
        raise FrameMismatchError("colour encoding '%s' not supported (use %s)"
                                 % (colour_encoding, " or ".join(COLOUR_ENCODINGS)))
    if depth_encoding not in DEPTH_ENCODINGS:
        raise FrameMismatchError("depth encoding '%s' not supported (use %s)"
                                 % (depth_encoding, ", ".join(DEPTH_ENCODINGS)))
    ch, cw = colour_shape[:2]
    dh, dw = depth_shape[:2]
    if (ch, cw) != (dh, dw):
        raise FrameMismatchError(
            "colour is %dx%d but depth is %dx%d: depth must be aligned to colour "
            "(RealSense: align_depth:=true, topic aligned_depth_to_color/image_raw)" % (cw, ch, dw, dh))
    if intrinsics is not None and (intrinsics.width, intrinsics.height) not in ((cw, ch), (0, 0)):
        raise FrameMismatchError(
            "camera info is %dx%d but the images are %dx%d: use the colour stream's camera_info"
            % (intrinsics.width, intrinsics.height, cw, ch))


class FrameResult:
    """points {name: (x, y, z) or None} in the optical frame, pixels {name: (u, v)}, hand label,
    head pose (HeadPose or None), timings_ms {stage: ms}."""

    def __init__(self, points, pixels, hand, head_pose, timings_ms, hands_seen):
        self.points, self.pixels, self.hand = points, pixels, hand
        self.head_pose, self.timings_ms, self.hands_seen = head_pose, timings_ms, hands_seen

    def valid_names(self):
        return [n for n in KEYPOINT_NAMES if self.points.get(n) is not None]


class KeypointPipeline:
    """Landmarks -> working hand -> deprojection -> head pose, for aligned RGB-D frames.

    detector: a LandmarkDetector (or anything with detect(rgb) -> Landmarks).
    hand_policy: 'right', 'left' or 'nearest' (needs `objects` in the optical frame per call).
    depth_half_window: the depth median window is (2 h + 1)^2 pixels.
    head_depth_scale: rescale the PnP translation so the nose tip sits at its measured depth.
    """

    def __init__(self, detector, hand_policy="right", fallback_hand="right", depth_half_window=2,
                 min_depth=0.1, max_depth=10.0, min_valid_fraction=0.25, head_depth_scale=True):
        self.detector = detector
        self.hand_policy, self.fallback_hand = hand_policy, fallback_hand
        self.depth_args = dict(half_window=depth_half_window, min_depth=min_depth,
                               max_depth=max_depth, min_valid=min_valid_fraction)
        self.head_depth_scale = head_depth_scale
        choose_hand([], hand_policy, fallback=fallback_hand)  # validates both names now

    def process(self, rgb, depth_m, intrinsics, objects=None):
        """rgb (H, W, 3) uint8, depth_m (H, W) float metres (0/NaN = none), Intrinsics."""
        check_frame_pair(rgb.shape, "rgb8", depth_m.shape, "32FC1", intrinsics)
        t0 = time.perf_counter()
        lm = self.detector.detect(rgb)
        t1 = time.perf_counter()

        pixels = dict(lm.face or {})
        face_xyz = deproject_pixels(intrinsics, depth_m, pixels, **self.depth_args)
        wrists = [deproject_pixels(intrinsics, depth_m, {"wrist": h.pixels["wrist"]},
                                   **self.depth_args)["wrist"] for h in lm.hands]
        hand, label = choose_hand(lm.hands, self.hand_policy, wrists, objects, self.fallback_hand)
        hand_xyz = {}
        if hand is not None:
            pixels.update(hand.pixels)
            hand_xyz = deproject_pixels(intrinsics, depth_m, hand.pixels, **self.depth_args)
        points = {n: None for n in KEYPOINT_NAMES}
        points.update(face_xyz)
        points.update(hand_xyz)
        t2 = time.perf_counter()

        pose = estimate_head_pose(lm.face, intrinsics)
        if pose is not None and self.head_depth_scale and points["nose"] is not None:
            pose = scale_to_depth(pose, "nose", points["nose"][2])
        t3 = time.perf_counter()
        timings = {"landmarks": (t1 - t0) * 1e3, "deprojection": (t2 - t1) * 1e3,
                   "head_pose": (t3 - t2) * 1e3}
        for k, v in getattr(self.detector, "last_timings_ms", {}).items():
            timings["landmarks_" + k] = v  # face / hands split, when the detector reports it
        return FrameResult(points, pixels, label, pose, timings, len(lm.hands))


def annotate(rgb, result, intrinsics=None):
    """A copy of `rgb` with the keypoints drawn (green: 3-D valid, red: no depth) and the head
    axes (x red, y green, z blue, 10 cm) when a pose exists."""
    import cv2

    out = np.ascontiguousarray(rgb).copy()
    for name, (u, v) in result.pixels.items():
        colour = (0, 200, 0) if result.points.get(name) is not None else (220, 0, 0)
        cv2.circle(out, (int(round(u)), int(round(v))), 4, colour, -1)
    if result.head_pose is not None and intrinsics is not None:
        p = result.head_pose
        axes = np.array([[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]], float)
        cam = (p.R @ axes.T).T + p.t
        if np.all(cam[:, 2] > 0):
            uv = np.stack([intrinsics.fx * cam[:, 0] / cam[:, 2] + intrinsics.cx,
                           intrinsics.fy * cam[:, 1] / cam[:, 2] + intrinsics.cy], axis=1)
            o = tuple(int(round(c)) for c in uv[0])
            for k, colour in enumerate([(255, 0, 0), (0, 255, 0), (0, 0, 255)], start=1):
                cv2.line(out, o, tuple(int(round(c)) for c in uv[k]), colour, 2)
    return out
