"""The simulated person's body from the replayed keypoints (robot base frame).

An `mrl-1` trajectory has face points (nose, chin, eyes, mouth corners) and hand points (wrist,
index and pinky knuckles) only. The body the simulator needs is built from them:

- head: a capsule from the chin up through the eyes, radius HEAD_RADIUS, set back from the
  face by FACE_DEPTH along the face's backward normal (the face points lie on its front);
- shoulder: below the head by NECK_DROP and SHOULDER_HALF_WIDTH to the side of the working
  hand; the body faces `facing` (default -x of the base frame: the person stands at the far end
  of the table facing the robot, bi_tabletop), not the eye line, since the head turns
  toward the objects while the shoulders stay;
- elbow: two-link inverse kinematics from the shoulder to the wrist with the segment lengths
  UPPER_ARM and FOREARM, the elbow bent downward and outward (a natural reaching pose); when the
  wrist is farther than both segments the arm is straight;
- upper arm shoulder->elbow, forearm elbow->wrist, hand wrist->knuckles, each a capsule.

When a keypoint is missing, the last known value is used (a body does not vanish for one
dropped frame); `PersonModel.update` returns None until both the face and the wrist were seen.
"""
from dataclasses import dataclass

import numpy as np

HEAD_RADIUS = 0.10
FACE_DEPTH = 0.07
NECK_DROP = 0.25
SHOULDER_HALF_WIDTH = 0.18
UPPER_ARM = 0.30
FOREARM = 0.28
UPPER_ARM_RADIUS = 0.05
FOREARM_RADIUS = 0.04
HAND_RADIUS = 0.035

FACE = ("nose", "chin", "left_eye", "right_eye", "left_mouth", "right_mouth")


@dataclass
class Capsule:
    name: str
    a: np.ndarray      # end points, base frame, m
    b: np.ndarray
    radius: float


def _valid(p):
    return p is not None and np.all(np.isfinite(np.asarray(p, dtype=float)))


def _unit(v, fallback):
    n = np.linalg.norm(v)
    return v / n if n > 1e-9 else np.asarray(fallback, dtype=float)


def elbow_position(shoulder, wrist, lateral, upper=UPPER_ARM, fore=FOREARM):
    """Elbow of a two-link arm shoulder->wrist, bent toward down-and-`lateral`."""
    d = wrist - shoulder
    dist = np.linalg.norm(d)
    axis = _unit(d, [1.0, 0.0, 0.0])
    if dist >= upper + fore - 1e-6:
        return shoulder + axis * upper
    dist = max(dist, abs(upper - fore) + 1e-6)
    # distance along the axis to the elbow's foot point, and the elbow's offset from the axis
    x = (upper**2 - fore**2 + dist**2) / (2 * dist)
    r = np.sqrt(max(upper**2 - x**2, 0.0))
    down = np.array([0.0, 0.0, -1.0])
    down = down - axis * np.dot(down, axis)
    side = np.asarray(lateral, dtype=float) - axis * np.dot(lateral, axis)
    pole = down + 0.5 * side
    if pole[2] > 0 and np.linalg.norm(down) > 1e-6:
        pole = down                       # never an elbow raised above the arm's line
    pole = _unit(pole, side if np.linalg.norm(side) > 1e-6 else [1.0, 0.0, 0.0])
    return shoulder + axis * x + pole * r


class PersonModel:
    """Turns keypoints (base frame, dict name -> xyz or None/NaN) into body capsules."""

    def __init__(self, hand="right", facing=(-1.0, 0.0, 0.0)):
        if hand not in ("right", "left"):
            raise ValueError(f"hand: expected 'right' or 'left', got {hand!r}")
        self.hand = hand
        f = np.array(facing, dtype=float)
        f[2] = 0.0
        self.forward = _unit(f, [-1.0, 0.0, 0.0])
        self._last = {}

    def reset(self):
        self._last = {}

    def update(self, points):
        for name, p in points.items():
            if _valid(p):
                self._last[name] = np.asarray(p, dtype=float).copy()
        face = [self._last[n] for n in FACE if n in self._last]
        if not face or "wrist" not in self._last:
            return None
        return self.capsules()

    def capsules(self):
        L = self._last
        face = np.mean([L[n] for n in FACE if n in L], axis=0)
        wrist = L["wrist"]
        up = np.array([0.0, 0.0, 1.0])
        forward = self.forward
        left = np.cross(up, forward)          # body frame x forward, y left, z up
        centre = face - forward * FACE_DEPTH
        chin = L.get("chin", face - 0.08 * up)
        head_a = centre + (chin - face)[2] * up
        head_b = centre + 0.08 * up
        side = -left if self.hand == "right" else left
        shoulder = centre - NECK_DROP * up + SHOULDER_HALF_WIDTH * side
        elbow = elbow_position(shoulder, wrist, side)
        knuckles = [L[n] for n in ("index_mcp", "pinky_mcp") if n in L]
        hand_end = np.mean(knuckles, axis=0) if knuckles else wrist + 0.08 * _unit(wrist - elbow, up)
        return [
            Capsule("head", head_a, head_b, HEAD_RADIUS),
            Capsule("upper_arm", shoulder, elbow, UPPER_ARM_RADIUS),
            Capsule("forearm", elbow, wrist, FOREARM_RADIUS),
            Capsule("hand", wrist, hand_end, HAND_RADIUS),
        ]

    @property
    def wrist(self):
        return self._last.get("wrist")
