"""Pinhole intrinsics from a CameraInfo-like object, robust depth sampling and deprojection.

Conventions: pixel (u, v) with u to the right and v down, (0, 0) the centre of the top-left
pixel; the optical frame has x right, y down, z forward (REP-103 `_optical_frame`).
"""
import math

import numpy as np


class CameraInfoError(ValueError):
    """A CameraInfo this package cannot use; the text names the field."""


class Intrinsics:
    """fx, fy, cx, cy (pixels) of an image of width x height, plus optional distortion."""

    def __init__(self, fx, fy, cx, cy, width, height, distortion=None, model="plumb_bob"):
        self.fx, self.fy, self.cx, self.cy = float(fx), float(fy), float(cx), float(cy)
        self.width, self.height = int(width), int(height)
        self.distortion = np.zeros(0) if distortion is None else np.asarray(distortion, float)
        self.model = model or "plumb_bob"
        if not (self.fx > 0 and self.fy > 0 and math.isfinite(self.cx) and math.isfinite(self.cy)):
            raise CameraInfoError("K: fx=%g fy=%g must be > 0 (an all-zero K means the camera "
                                  "is uncalibrated)" % (self.fx, self.fy))

    @classmethod
    def from_camera_info(cls, info, topic="camera_info"):
        """From a sensor_msgs/CameraInfo (ROS 1 names K/D, ROS 2 names k/d both accepted)."""
        K = getattr(info, "K", None)
        if K is None:
            K = getattr(info, "k", None)
        D = getattr(info, "D", None)
        if D is None:
            D = getattr(info, "d", ())
        if K is None or len(K) != 9:
            raise CameraInfoError("%s: field K must hold 9 numbers" % topic)
        try:
            return cls(K[0], K[4], K[2], K[5], info.width, info.height, list(D),
                       getattr(info, "distortion_model", "plumb_bob"))
        except CameraInfoError as e:
            raise CameraInfoError("%s: %s" % (topic, e)) from None

    def matrix(self):
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def has_distortion(self):
        return self.distortion.size > 0 and bool(np.any(self.distortion != 0.0))

    def undistort_pixels(self, uv):
        """Distorted pixels (N, 2) -> ideal pinhole pixels (N, 2). Identity without distortion.

        RealSense colour streams report plumb_bob / Brown-Conrady coefficients (often zero);
        cv2's model covers plumb_bob and rational_polynomial.
        """
        uv = np.asarray(uv, float).reshape(-1, 2)
        if not self.has_distortion() or uv.size == 0:
            return uv
        import cv2

        pts = cv2.undistortPoints(uv.reshape(-1, 1, 2), self.matrix(), self.distortion,
                                  P=self.matrix())
        return pts.reshape(-1, 2)

    def deproject(self, u, v, z):
        """Pixel (u, v) at depth z (metres along the optical axis) -> (x, y, z) in the optical
        frame, by the pinhole model x = (u - cx) z / fx, y = (v - cy) z / fy."""
        return ((u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z)


def robust_depth(depth_m, u, v, half_window=2, min_depth=0.1, max_depth=10.0, min_valid=0.25):
    """Median of the valid depths in the (2*half_window+1)^2 window centred on pixel (u, v).

    Valid means finite and within [min_depth, max_depth] (RealSense reports 0 for no return).
    Returns NaN when the pixel is outside the image or fewer than `min_valid` of the window's
    pixels inside the image are valid: an invalid point, never a zero.
    """
    h, w = depth_m.shape[:2]
    if not (math.isfinite(u) and math.isfinite(v)):
        return float("nan")
    iu, iv = int(round(u)), int(round(v))
    if iu < 0 or iv < 0 or iu >= w or iv >= h:
        return float("nan")
    r = int(half_window)
    patch = depth_m[max(0, iv - r): iv + r + 1, max(0, iu - r): iu + r + 1]
    vals = patch[np.isfinite(patch)]
    vals = vals[(vals >= min_depth) & (vals <= max_depth)]
    if vals.size == 0 or vals.size < min_valid * patch.size:
        return float("nan")
    return float(np.median(vals))


def deproject_pixels(intr, depth_m, pixels, half_window=2, min_depth=0.1, max_depth=10.0,
                     min_valid=0.25):
    """{name: (u, v)} -> {name: (x, y, z) or None} in the optical frame.

    The depth is sampled at the measured (distorted) pixel, since the aligned depth image is
    registered to the raw colour image; the ray direction uses the undistorted pixel.
    """
    names = list(pixels)
    out = {}
    if not names:
        return out
    raw = np.array([pixels[n] for n in names], float)
    ideal = intr.undistort_pixels(raw)
    for name, (u, v), (ui, vi) in zip(names, raw, ideal):
        z = robust_depth(depth_m, u, v, half_window, min_depth, max_depth, min_valid)
        out[name] = None if math.isnan(z) else intr.deproject(ui, vi, z)
    return out
