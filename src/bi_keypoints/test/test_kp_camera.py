"""Intrinsics, robust depth and deprojection against the pinhole model on synthetic planes."""
import math

import numpy as np
import pytest

from kp_testutil import camera_info
from bi_keypoints.camera import (CameraInfoError, Intrinsics, deproject_pixels, robust_depth)

INTR = Intrinsics(615.3, 614.8, 321.7, 238.2, 640, 480)


def test_from_camera_info_reads_K_and_rejects_uncalibrated():
    i = Intrinsics.from_camera_info(camera_info(600, 601, 320.5, 240.5, 640, 480))
    assert (i.fx, i.fy, i.cx, i.cy, i.width, i.height) == (600, 601, 320.5, 240.5, 640, 480)
    assert not i.has_distortion()
    with pytest.raises(CameraInfoError, match="/cam/info: K: fx=0"):
        Intrinsics.from_camera_info(camera_info(0, 0, 0, 0, 640, 480), "/cam/info")
    bad = camera_info(600, 600, 320, 240, 640, 480)
    bad.K = [1, 2, 3]
    with pytest.raises(CameraInfoError, match="field K must hold 9"):
        Intrinsics.from_camera_info(bad)


def test_fronto_parallel_plane_matches_pinhole_exactly():
    z0 = 1.237
    depth = np.full((480, 640), z0, np.float32)
    rng = np.random.default_rng(0)
    uv = rng.uniform([3, 3], [636, 476], (50, 2))
    pts = deproject_pixels(INTR, depth, {str(k): tuple(p) for k, p in enumerate(uv)})
    z = float(np.float32(z0))
    for k, (u, v) in enumerate(uv):
        x, y, zz = pts[str(k)]
        assert zz == z
        assert x == (u - INTR.cx) * z / INTR.fx and y == (v - INTR.cy) * z / INTR.fy
        # and it projects back onto its own pixel
        assert math.isclose(INTR.fx * x / zz + INTR.cx, u, abs_tol=1e-9)
        assert math.isclose(INTR.fy * y / zz + INTR.cy, v, abs_tol=1e-9)


def tilted_plane_depth(n, d):
    """Depth image of the plane n.X = d seen by INTR (z along each pixel's ray)."""
    u, v = np.meshgrid(np.arange(640.0), np.arange(480.0))
    ray = np.stack([(u - INTR.cx) / INTR.fx, (v - INTR.cy) / INTR.fy, np.ones_like(u)], -1)
    return d / (ray @ np.asarray(n)), ray


def test_tilted_plane_points_lie_on_the_plane():
    n = np.array([0.2, -0.3, 1.0]); n /= np.linalg.norm(n)
    depth, _ = tilted_plane_depth(n, 0.9)
    px = {"a": (100, 50), "b": (600, 400), "c": (320, 240)}
    exact = deproject_pixels(INTR, depth, px, half_window=0)
    windowed = deproject_pixels(INTR, depth, px, half_window=2)
    for k in px:
        assert abs(np.dot(n, exact[k]) - 0.9) < 1e-12
        assert abs(np.dot(n, windowed[k]) - 0.9) < 1e-3  # median of a 5x5 patch of a tilted plane


def test_invalid_depth_makes_invalid_points_never_zero():
    depth = np.full((480, 640), 1.0, np.float32)
    depth[100:120, 100:120] = 0.0          # RealSense "no return"
    depth[200:220, 200:220] = np.nan
    depth[300:320, 300:320] = 25.0         # beyond max_depth
    pts = deproject_pixels(INTR, depth, {"hole": (110, 110), "nan": (210.4, 209.6),
                                         "far": (310, 310), "outside": (-3, 10),
                                         "nanpix": (float("nan"), 3), "ok": (400, 50)})
    assert pts["hole"] is None and pts["nan"] is None and pts["far"] is None
    assert pts["outside"] is None and pts["nanpix"] is None
    assert pts["ok"] is not None and pts["ok"][2] == 1.0


def test_median_ignores_holes_and_outliers():
    depth = np.full((50, 50), 2.0, np.float32)
    depth[20, 20:23] = 0.0   # 3 holes
    depth[21, 21] = 0.3      # a flying pixel
    assert robust_depth(depth, 21, 21, half_window=2) == 2.0
    depth[19:24, 19:24] = 0.0
    depth[21, 21] = 2.0      # 1 valid of 25 < 25 %
    assert math.isnan(robust_depth(depth, 21, 21, half_window=2))


def test_distortion_is_undone_before_the_ray():
    import cv2

    i = Intrinsics(600, 600, 320, 240, 640, 480, distortion=[0.12, -0.05, 0.001, -0.002, 0.01])
    depth = np.full((480, 640), 1.5, np.float32)
    truth = np.array([[0.3, -0.2, 1.5], [-0.25, 0.15, 1.5]])
    uv, _ = cv2.projectPoints(truth, np.zeros(3), np.zeros(3), i.matrix(), i.distortion)
    uv = uv.reshape(-1, 2)
    pts = deproject_pixels(i, depth, {"p": tuple(uv[0]), "q": tuple(uv[1])})
    np.testing.assert_allclose([pts["p"], pts["q"]], truth, atol=2e-4)
