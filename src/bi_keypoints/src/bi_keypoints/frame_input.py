"""Turn (colour, depth, camera info) messages into arrays the pipeline takes, with the node's
bad-input policy: no camera info yet -> wait; colour/depth/info that disagree or use an
unsupported encoding -> one clear error per distinct problem, then the frame is skipped and
counted. Duck-typed messages, so it is tested without ROS.
"""
import collections

from .camera import CameraInfoError, Intrinsics
from .image_conv import ImageFormatError, depth_to_metres, image_to_numpy, to_rgb
from .pipeline import FrameMismatchError, check_frame_pair


class FrameInput:
    def __init__(self, colour_topic="colour", depth_topic="depth", info_topic="camera_info",
                 depth_scale=0.001):
        self.topics = {"colour": colour_topic, "depth": depth_topic, "info": info_topic}
        self.depth_scale = depth_scale
        self.intrinsics = None
        self.counts = collections.Counter()
        self._reported = set()

    def set_camera_info(self, info):
        """Returns an error text the first time a given problem is seen, else None."""
        try:
            self.intrinsics = Intrinsics.from_camera_info(info, self.topics["info"])
        except CameraInfoError as e:
            self.counts["bad_camera_info"] += 1
            return self._once(str(e))
        return None

    def prepare(self, colour_msg, depth_msg):
        """-> (rgb, depth_m, None) ready for the pipeline, or (None, None, text) where text is a
        message to log (None when it was already logged or when merely waiting)."""
        if self.intrinsics is None:
            self.counts["waiting_for_camera_info"] += 1
            return None, None, None
        try:
            check_frame_pair((colour_msg.height, colour_msg.width), colour_msg.encoding,
                             (depth_msg.height, depth_msg.width), depth_msg.encoding,
                             self.intrinsics)
            colour = image_to_numpy(colour_msg, self.topics["colour"])
            depth = image_to_numpy(depth_msg, self.topics["depth"])
        except (FrameMismatchError, ImageFormatError) as e:
            self.counts["skipped_bad_frames"] += 1
            text = "%s / %s: %s" % (self.topics["colour"], self.topics["depth"], e) \
                if isinstance(e, FrameMismatchError) else str(e)
            return None, None, self._once(text + "; skipping such frames (counted)")
        return to_rgb(colour, colour_msg.encoding), \
            depth_to_metres(depth, depth_msg.encoding, self.depth_scale), None

    def _once(self, text):
        if text in self._reported:
            return None
        self._reported.add(text)
        return text
