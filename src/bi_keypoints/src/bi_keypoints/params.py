"""keypoints_node's private parameters (loaded by bi_conversions.params.load; README.md lists
them with their units)."""
from dataclasses import dataclass

from bi_conversions.params import param


@dataclass
class KeypointsNodeParams:
    person_id: str = param("", allow_empty=True, from_number=True)   # PersonKeypoints.person_id
    head_frame: str = param("", allow_empty=True)       # "" = head_<person_id>, or bi_head without one
    frame_id: str = param("", allow_empty=True)         # "" = the colour image's frame
    publish_annotated: bool = param(False)
    depth_scale: float = param(0.001, above=0.0)        # m per 16UC1 unit
    sync_slop: float = param(0.010, min=0.0)            # s between colour and depth stamps (0 = exact)
    sync_queue_size: int = param(10, min=1)
    static_image_mode: bool = param(False)              # MediaPipe detection on every frame (no tracking)
    mirrored: bool = param(False)                       # selfie-style mirrored images
    min_detection_confidence: float = param(0.5, min=0.0)
    hand: str = param("right", choices=("right", "left", "nearest"))
    fallback_hand: str = param("right", choices=("right", "left"))
    depth_half_window: int = param(2, min=0)            # a (2h+1)^2 depth window
    min_depth: float = param(0.1, min=0.0)              # m
    max_depth: float = param(10.0, above=0.0)           # m
    min_valid_fraction: float = param(0.25, min=0.0)    # of the window's pixels
    head_depth_scale: bool = param(True)                # rescale the PnP translation by the nose depth

    def check(self):
        out = []
        if not self.max_depth > self.min_depth:
            out.append(("max_depth", f"~max_depth ({self.max_depth}) must exceed ~min_depth ({self.min_depth})"))
        if not self.min_detection_confidence <= 1.0:
            out.append(("min_detection_confidence", "~min_detection_confidence must be within 0-1"))
        if not self.min_valid_fraction <= 1.0:
            out.append(("min_valid_fraction", "~min_valid_fraction must be within 0-1"))
        return out
