import numpy as np
import pytest

from kp_testutil import image_msg
from bi_keypoints.image_conv import (ImageFormatError, depth_to_metres, image_to_numpy,
                                     numpy_to_image_fields, to_rgb)

RNG = np.random.default_rng(3)


@pytest.mark.parametrize("encoding,dtype,shape", [
    ("rgb8", np.uint8, (7, 5, 3)), ("bgr8", np.uint8, (7, 5, 3)),
    ("16UC1", np.uint16, (6, 9)), ("mono16", np.uint16, (6, 9)), ("32FC1", np.float32, (4, 3))])
def test_round_trip(encoding, dtype, shape):
    if dtype == np.float32:
        arr = RNG.normal(1.0, 0.3, shape).astype(dtype)
    else:
        arr = RNG.integers(0, np.iinfo(dtype).max, shape, dtype=dtype)
    back = image_to_numpy(image_msg(arr, encoding))
    assert back.dtype == dtype and back.shape == shape
    np.testing.assert_array_equal(back, arr)


def test_row_padding_and_big_endian():
    arr = np.arange(12, dtype=np.uint16).reshape(3, 4) * 1000
    rows = [arr[r].astype(">u2").tobytes() + b"\xff" * 6 for r in range(3)]  # 6 pad bytes/row
    msg = image_msg(arr, "16UC1")
    msg.data, msg.step, msg.is_bigendian = b"".join(rows), 14, 1
    np.testing.assert_array_equal(image_to_numpy(msg), arr)


def test_bgr_to_rgb_and_depth_units():
    bgr = np.zeros((2, 2, 3), np.uint8)
    bgr[..., 0] = 255  # blue
    assert to_rgb(bgr, "bgr8")[0, 0].tolist() == [0, 0, 255]
    mm = np.array([[0, 1234]], np.uint16)
    np.testing.assert_allclose(depth_to_metres(mm, "16UC1"), [[0.0, 1.234]], rtol=1e-6)
    m = np.array([[np.nan, 2.5]], np.float32)
    assert np.isnan(depth_to_metres(m, "32FC1")[0, 0]) and depth_to_metres(m, "32FC1")[0, 1] == 2.5


def test_errors_name_topic_and_field():
    msg = image_msg(np.zeros((2, 2, 3), np.uint8), "rgb8")
    msg.encoding = "yuv422"
    with pytest.raises(ImageFormatError, match=r"/cam/x: encoding 'yuv422'"):
        image_to_numpy(msg, "/cam/x")
    msg = image_msg(np.zeros((4, 4), np.uint16), "16UC1")
    msg.data = msg.data[:-2]
    with pytest.raises(ImageFormatError, match="data has 30 bytes"):
        image_to_numpy(msg, "/d")
    msg = image_msg(np.zeros((4, 4), np.uint16), "16UC1")
    msg.step = 4
    with pytest.raises(ImageFormatError, match="step 4"):
        image_to_numpy(msg)
    with pytest.raises(ImageFormatError, match="does not fit"):
        numpy_to_image_fields(np.zeros((3, 3)), "rgb8")
