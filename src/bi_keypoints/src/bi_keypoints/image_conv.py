"""sensor_msgs/Image <-> numpy for the encodings this package uses, without cv_bridge.

Colour: rgb8, bgr8 (H x W x 3 uint8). Depth: 16UC1 / mono16 (uint16, RealSense millimetres)
and 32FC1 (float32 metres). The message side is duck-typed (height, width, encoding,
is_bigendian, step, data), so the conversion is tested without ROS.
"""
import numpy as np

COLOUR_ENCODINGS = ("rgb8", "bgr8")
DEPTH_ENCODINGS = ("16UC1", "mono16", "32FC1")

# encoding -> (dtype, channels)
_LAYOUT = {
    "rgb8": (np.uint8, 3),
    "bgr8": (np.uint8, 3),
    "16UC1": (np.uint16, 1),
    "mono16": (np.uint16, 1),
    "32FC1": (np.float32, 1),
}


class ImageFormatError(ValueError):
    """An Image message this package cannot read; the text names the offending field."""


def image_to_numpy(msg, topic="image"):
    """Return the pixels of a sensor_msgs/Image as a (H, W) or (H, W, 3) array (a copy).

    Honours `step` (row padding) and `is_bigendian`. Raises ImageFormatError naming the field
    and `topic` when the encoding is unsupported or the data size does not match.
    """
    enc = msg.encoding
    if enc not in _LAYOUT:
        raise ImageFormatError(
            "%s: encoding '%s' not supported (use one of %s)" % (topic, enc, ", ".join(_LAYOUT)))
    dtype, channels = _LAYOUT[enc]
    h, w = int(msg.height), int(msg.width)
    itemsize = np.dtype(dtype).itemsize
    row_bytes = w * channels * itemsize
    step = int(msg.step)
    if h <= 0 or w <= 0:
        raise ImageFormatError("%s: height/width %dx%d is empty" % (topic, w, h))
    if step < row_bytes:
        raise ImageFormatError(
            "%s: step %d smaller than width*channels*bytes = %d" % (topic, step, row_bytes))
    data = msg.data
    buf = np.frombuffer(bytes(data) if not isinstance(data, (bytes, bytearray)) else data,
                        dtype=np.uint8)
    if buf.size < step * h:
        raise ImageFormatError(
            "%s: data has %d bytes, expected step*height = %d" % (topic, buf.size, step * h))
    rows = buf[: step * h].reshape(h, step)[:, :row_bytes]
    big = bool(msg.is_bigendian)
    dt = np.dtype(dtype).newbyteorder(">" if big else "<") if itemsize > 1 else np.dtype(dtype)
    arr = np.ascontiguousarray(rows).view(dt).reshape((h, w, channels) if channels > 1 else (h, w))
    return arr.astype(dtype, copy=True)  # native byte order, owned memory


def to_rgb(arr, encoding):
    """Colour array in `encoding` (rgb8/bgr8) -> RGB uint8 array (MediaPipe's input)."""
    if encoding == "rgb8":
        return arr
    if encoding == "bgr8":
        return np.ascontiguousarray(arr[:, :, ::-1])
    raise ImageFormatError("colour encoding '%s' not supported (use rgb8 or bgr8)" % encoding)


def depth_to_metres(arr, encoding, depth_scale=0.001):
    """Depth array -> float32 metres. 16UC1/mono16 are integer units of `depth_scale` metres
    (0.001 for RealSense); 32FC1 is metres already. Zero stays zero (= no depth)."""
    if encoding in ("16UC1", "mono16"):
        return arr.astype(np.float32) * np.float32(depth_scale)
    if encoding == "32FC1":
        return arr.astype(np.float32, copy=False)
    raise ImageFormatError(
        "depth encoding '%s' not supported (use 16UC1, mono16 or 32FC1)" % encoding)


def numpy_to_image_fields(arr, encoding):
    """(height, width, step, data bytes) for building a sensor_msgs/Image from `arr`."""
    if encoding not in _LAYOUT:
        raise ImageFormatError("encoding '%s' not supported" % encoding)
    dtype, channels = _LAYOUT[encoding]
    a = np.ascontiguousarray(arr, dtype=np.dtype(dtype).newbyteorder("<"))
    if (channels == 1 and a.ndim != 2) or (channels > 1 and (a.ndim != 3 or a.shape[2] != channels)):
        raise ImageFormatError("array of shape %s does not fit encoding %s" % (a.shape, encoding))
    h, w = a.shape[:2]
    return h, w, w * channels * a.itemsize, a.tobytes()


def numpy_to_image(arr, encoding, header=None):
    """Build a sensor_msgs/Image (little-endian, no row padding). Imports ROS lazily."""
    from sensor_msgs.msg import Image

    msg = Image()
    if header is not None:
        msg.header = header
    msg.height, msg.width, msg.step, msg.data = numpy_to_image_fields(arr, encoding)
    msg.encoding = encoding
    msg.is_bigendian = 0
    return msg
