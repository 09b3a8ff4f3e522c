"""Which obstacle to publish for a frame: the paper's ellipsoid, or the fallback.

Rule, per keypoints frame (the wrist in the base frame) and the latest intent posterior:

- confident: the posterior's top object has probability >= ``confidence_threshold`` and is a known
  scene object -> the wrist-to-target ellipsoid (KIND_ELLIPSOID) and its spheres;
- otherwise (no posterior yet, posterior stale, top probability below the threshold, or a top
  object the scene does not know) -> the fallback KIND_HAND_SPHERE: one sphere of radius
  ``hand_radius`` (default 0.20 m) centred on the wrist. 0.20 m exceeds the wrist-to-fingertip
  length of an adult hand (about 0.19 m), so it holds the whole hand in any pose plus the last
  0.2 m of forearm, wherever the person goes next: the robot keeps a protected zone around the
  hand for as long as the hand is seen, confident or not;
- the wrist not observed this frame: the last observed wrist stands in for ``wrist_hold_time``
  (default 0.5 s, by message stamps), then KIND_NONE (no person in the workspace: no spheres).

Every decision carries a one-line ``reason`` for logs. No ROS imports.
"""

from dataclasses import dataclass, field

import numpy as np
from bi_msgs.msg import VirtualObstacle

from .ellipsoid import (MIN_SEMI_MAJOR_DEFAULT, R_B_DEFAULT, R_C_DEFAULT, Ellipsoid,
                        ellipsoid_from_reach)
from .spheres import MAX_SPHERES_DEFAULT, SphereSet, decompose

# the kinds are the message's constants (their one definition; the message class needs no
# ROS master, only the workspace's generated bi_msgs)
KIND_NONE = VirtualObstacle.KIND_NONE
KIND_ELLIPSOID = VirtualObstacle.KIND_ELLIPSOID
KIND_HAND_SPHERE = VirtualObstacle.KIND_HAND_SPHERE


@dataclass
class PolicyConfig:
    confidence_threshold: float = 0.6
    r_b: float = R_B_DEFAULT
    r_c: float = R_C_DEFAULT
    min_semi_major: float = MIN_SEMI_MAJOR_DEFAULT
    max_spheres: int = MAX_SPHERES_DEFAULT
    hand_radius: float = 0.20          # m
    wrist_hold_time: float = 0.5       # s

    def validate(self):
        if not 0.0 <= self.confidence_threshold <= 1.0:
            raise ValueError(f"confidence_threshold must be in [0, 1], got {self.confidence_threshold}")
        if not self.hand_radius > 0.0:
            raise ValueError(f"hand_radius must be > 0, got {self.hand_radius}")
        if not self.wrist_hold_time >= 0.0:
            raise ValueError(f"wrist_hold_time must be >= 0, got {self.wrist_hold_time}")
        # Ratios, floor and sphere budget are checked by building one obstacle.
        decompose(ellipsoid_from_reach([0, 0, 0], [1, 0, 0], self.r_b, self.r_c,
                                       self.min_semi_major), self.max_spheres)
        return self


@dataclass
class Obstacle:
    kind: int
    reason: str
    target: str = ""
    probability: float = 0.0
    ellipsoid: Ellipsoid = None        # None for KIND_NONE
    spheres: SphereSet = field(default=None)


def finite_point(p):
    """The point as a (3,) array, or None when missing or not finite."""
    if p is None:
        return None
    a = np.asarray(p, float).reshape(-1)
    return a if a.shape == (3,) and np.all(np.isfinite(a)) else None


class ObstaclePolicy:
    """Stateful only in the last seen wrist and the last reach direction."""

    def __init__(self, config=None):
        self.config = (config or PolicyConfig()).validate()
        self._last_wrist = None
        self._last_wrist_stamp = None
        self._last_direction = None

    @staticmethod
    def none(reason):
        return Obstacle(KIND_NONE, reason)

    def hand_sphere(self, wrist, reason):
        r = self.config.hand_radius
        ell = Ellipsoid(center=np.array(wrist, float), semi_axes=np.full(3, r), rotation=np.eye(3))
        return Obstacle(KIND_HAND_SPHERE, reason, ellipsoid=ell,
                        spheres=SphereSet(np.array([wrist], float), np.array([r]), 0.0))

    def decide(self, stamp, wrist, top_name, top_probability, targets):
        """Obstacle for a frame. wrist: base-frame point or None; targets: {name: position}."""
        cfg = self.config
        w = finite_point(wrist)
        if w is not None:
            self._last_wrist, self._last_wrist_stamp = w, stamp
        elif self._last_wrist is not None and stamp - self._last_wrist_stamp <= cfg.wrist_hold_time:
            w = self._last_wrist
        else:
            return self.none(f"no wrist observed for more than {cfg.wrist_hold_time:g} s:"
                             " nobody in the workspace")
        held = " (last wrist held)" if finite_point(wrist) is None else ""
        if not top_name:
            return self.hand_sphere(w, "no intent posterior" + held)
        if not (np.isfinite(top_probability) and top_probability >= cfg.confidence_threshold):
            return self.hand_sphere(w, f"intent not confident: P({top_name})={top_probability:.2f}"
                                       f" < {cfg.confidence_threshold:g}" + held)
        target = finite_point(targets.get(top_name))
        if target is None:
            return self.hand_sphere(w, f"predicted target '{top_name}' is not a scene object"
                                       f" (known: {sorted(targets)})" + held)
        ell = ellipsoid_from_reach(w, target, cfg.r_b, cfg.r_c, cfg.min_semi_major,
                                   direction_hint=self._last_direction)
        self._last_direction = ell.rotation[:, 0]
        return Obstacle(KIND_ELLIPSOID, f"confident: P({top_name})={top_probability:.2f}" + held,
                        target=top_name, probability=float(top_probability), ellipsoid=ell,
                        spheres=decompose(ell, cfg.max_spheres))

    def expired(self, now):
        """True once no wrist has been seen for wrist_hold_time (a timer publishes KIND_NONE)."""
        return self._last_wrist_stamp is None or now - self._last_wrist_stamp > self.config.wrist_hold_time

    def reset(self):
        self._last_wrist = self._last_wrist_stamp = self._last_direction = None
