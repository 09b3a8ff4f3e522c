"""Shared helpers for the bi_keypoints tests (unique name: one pytest run covers every package)."""
import os
import sys
import types

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))

from bi_keypoints.image_conv import numpy_to_image_fields  # noqa: E402


def image_msg(arr, encoding, stamp_ns=0, frame_id="camera_color_optical_frame"):
    """A duck-typed sensor_msgs/Image built by the package's own field encoder."""
    h, w, step, data = numpy_to_image_fields(arr, encoding)
    return types.SimpleNamespace(height=h, width=w, step=step, data=data, encoding=encoding,
                                 is_bigendian=0, stamp_ns=stamp_ns, frame_id=frame_id)


def camera_info(fx, fy, cx, cy, width, height, D=(0.0,) * 5, model="plumb_bob"):
    return types.SimpleNamespace(K=[fx, 0, cx, 0, fy, cy, 0, 0, 1], D=list(D), width=width,
                                 height=height, distortion_model=model)
