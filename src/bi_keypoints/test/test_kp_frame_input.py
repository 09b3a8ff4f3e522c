"""The node's bad-input policy (FrameInput), on real encoded messages, without ROS."""
import numpy as np

from kp_testutil import camera_info, image_msg
from bi_keypoints.frame_input import FrameInput

COLOUR = np.zeros((48, 64, 3), np.uint8)
COLOUR[..., 0] = 200  # red in RGB
DEPTH_MM = np.full((48, 64), 812, np.uint16)


def make():
    return FrameInput("/camera/color/image_raw", "/camera/aligned_depth_to_color/image_raw",
                      "/camera/color/camera_info")


def test_waits_for_camera_info_then_converts():
    fi = make()
    rgb, depth, err = fi.prepare(image_msg(COLOUR, "rgb8"), image_msg(DEPTH_MM, "16UC1"))
    assert rgb is None and err is None and fi.counts["waiting_for_camera_info"] == 1
    assert fi.set_camera_info(camera_info(60, 60, 31.5, 23.5, 64, 48)) is None
    rgb, depth, err = fi.prepare(image_msg(COLOUR[..., ::-1], "bgr8"), image_msg(DEPTH_MM, "16UC1"))
    assert err is None and rgb[0, 0].tolist() == [200, 0, 0]  # bgr8 turned into RGB
    assert depth.dtype == np.float32 and abs(depth[5, 5] - 0.812) < 1e-6


def test_size_mismatch_reported_once_then_counted():
    fi = make()
    fi.set_camera_info(camera_info(60, 60, 31.5, 23.5, 64, 48))
    small = image_msg(np.zeros((24, 32), np.uint16), "16UC1")
    errs = [fi.prepare(image_msg(COLOUR, "rgb8"), small)[2] for _ in range(4)]
    assert "colour is 64x48 but depth is 32x24" in errs[0]
    assert "/camera/aligned_depth_to_color/image_raw" in errs[0] and "align_depth" in errs[0]
    assert errs[1:] == [None, None, None] and fi.counts["skipped_bad_frames"] == 4


def test_encoding_mismatch_and_camera_info_of_another_stream():
    fi = make()
    fi.set_camera_info(camera_info(60, 60, 31.5, 23.5, 64, 48))
    _, _, err = fi.prepare(image_msg(COLOUR, "rgb8"), image_msg(COLOUR, "rgb8"))
    assert "depth encoding 'rgb8' not supported" in err
    _, _, err = fi.prepare(image_msg(DEPTH_MM, "16UC1"), image_msg(DEPTH_MM, "16UC1"))
    assert "colour encoding '16UC1' not supported" in err
    fi.set_camera_info(camera_info(60, 60, 31.5, 23.5, 1280, 800))
    _, _, err = fi.prepare(image_msg(COLOUR, "rgb8"), image_msg(DEPTH_MM, "16UC1"))
    assert "camera info is 1280x800 but the images are 64x48" in err
    assert fi.counts["skipped_bad_frames"] == 3


def test_bad_camera_info_is_reported_and_keeps_waiting():
    fi = make()
    err = fi.set_camera_info(camera_info(0, 0, 0, 0, 64, 48))
    assert "/camera/color/camera_info" in err and "uncalibrated" in err
    assert fi.intrinsics is None and fi.set_camera_info(camera_info(0, 0, 0, 0, 64, 48)) is None
    assert fi.prepare(image_msg(COLOUR, "rgb8"), image_msg(DEPTH_MM, "16UC1"))[0] is None
