"""2-D face and hand landmarks with MediaPipe 0.10.14 (legacy `solutions` API, models in-wheel).

Face: FaceMesh's 468-point topology; the paper's six points are taken from it. The mesh is
indexed from the subject's point of view: 33 is the outer corner of the subject's RIGHT eye
(image left for a person facing the camera), 263 of the LEFT eye; 61 / 291 the right / left
mouth corners; 1 the nose tip; 152 the chin (menton).

Hands: MediaPipe Hands' 21 points; wrist 0, index MCP 5, pinky MCP 17. Its handedness label
assumes a mirrored (selfie) image; a RealSense image is not mirrored, so by default the label is
swapped to give the person's own hand (`mirrored=False`).
"""
import time

import numpy as np

FACE_INDICES = {
    "nose": 1,
    "chin": 152,
    "left_eye": 263,
    "right_eye": 33,
    "left_mouth": 291,
    "right_mouth": 61,
}
FACE_NAMES = tuple(FACE_INDICES)
HAND_INDICES = {"wrist": 0, "index_mcp": 5, "pinky_mcp": 17}
HAND_NAMES = tuple(HAND_INDICES)


def person_hand_label(mediapipe_label, mirrored=False):
    """MediaPipe's 'Left'/'Right' (which assumes a mirrored image) -> the person's own hand,
    'left' or 'right', for an image that is `mirrored` or not."""
    label = mediapipe_label.lower()
    if label not in ("left", "right"):
        raise ValueError("unexpected MediaPipe handedness %r" % mediapipe_label)
    if mirrored:
        return label
    return "left" if label == "right" else "right"


class HandDetection:
    """One detected hand: `label` 'right'/'left' (the person's hand), `score`, `pixels`
    {name: (u, v)} for the three hand points."""

    def __init__(self, label, score, pixels):
        self.label, self.score, self.pixels = label, float(score), pixels

    def __repr__(self):
        return "HandDetection(%s, %.2f, %s)" % (self.label, self.score, self.pixels)


class Landmarks:
    """The 2-D result of one frame: `face` {name: (u, v)} or None, `hands` [HandDetection]."""

    def __init__(self, face=None, hands=()):
        self.face, self.hands = face, list(hands)


class LandmarkDetector:
    """FaceMesh + Hands on RGB uint8 frames.

    static_image_mode=False tracks between frames (the fast path for video); True runs the
    detectors on every frame (used for single photographs). Call close() when done.
    """

    def __init__(self, static_image_mode=False, max_num_hands=2, mirrored=False,
                 min_detection_confidence=0.5, min_tracking_confidence=0.5, hands=True):
        import warnings

        # protobuf's deprecation notice, raised by mediapipe's own graph code on every process()
        warnings.filterwarnings("ignore", message="SymbolDatabase.GetPrototype")
        import mediapipe as mp  # imported here: a second of start-up, only when needed

        self._face = mp.solutions.face_mesh.FaceMesh(
            static_image_mode=static_image_mode, max_num_faces=1, refine_landmarks=False,
            min_detection_confidence=min_detection_confidence,
            min_tracking_confidence=min_tracking_confidence)
        self._hands = None
        if hands:
            self._hands = mp.solutions.hands.Hands(
                static_image_mode=static_image_mode, max_num_hands=max_num_hands,
                model_complexity=1, min_detection_confidence=min_detection_confidence,
                min_tracking_confidence=min_tracking_confidence)
        self.mirrored = mirrored
        self.last_timings_ms = {}  # {"face": ms, "hands": ms} of the latest detect()

    def detect(self, rgb):
        """RGB uint8 (H, W, 3) -> Landmarks in pixel coordinates of that image."""
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            raise ValueError("detect wants an RGB uint8 HxWx3 image, got %s %s"
                             % (rgb.dtype, rgb.shape))
        h, w = rgb.shape[:2]
        rgb = np.ascontiguousarray(rgb)
        face = None
        t0 = time.perf_counter()
        res = self._face.process(rgb)
        if res.multi_face_landmarks:
            lm = res.multi_face_landmarks[0].landmark
            face = {n: (lm[i].x * w, lm[i].y * h) for n, i in FACE_INDICES.items()}
        t1 = time.perf_counter()
        hands = []
        if self._hands is not None:
            res = self._hands.process(rgb)
            if res.multi_hand_landmarks:
                for hl, hn in zip(res.multi_hand_landmarks, res.multi_handedness):
                    cls = hn.classification[0]
                    label = person_hand_label(cls.label, self.mirrored)
                    px = {n: (hl.landmark[i].x * w, hl.landmark[i].y * h)
                          for n, i in HAND_INDICES.items()}
                    hands.append(HandDetection(label, cls.score, px))
        self.last_timings_ms = {"face": (t1 - t0) * 1e3, "hands": (time.perf_counter() - t1) * 1e3}
        return Landmarks(face, hands)

    def close(self):
        self._face.close()
        if self._hands is not None:
            self._hands.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
