"""What the intent node does with one keypoints message, without ROS: the gate on stamps, the
object set, the camera->base move and the IntentFilter update. The node only looks up the
transform, calls `step` and publishes what it returns; everything it decides is tested here.

Semantics (documented in README_ROS.md):
- no objects: nothing is published (reason "no objects");
- no camera->base transform: nothing is published (reason "no transform"); the first message
  after the transform arrives is processed normally;
- a stamp older than `max_age` seconds against ROS now is dropped ("too old"), else one not
  newer than the last processed stamp is dropped ("out of order"); both are counted;
- a new PersonKeypoints.person_id resets the filter first (reset_on_person_change), which is how
  a replay starts each trajectory from the prior exactly like `bi-intent evaluate`;
- objects added or removed: IntentFilter.set_objects keeps the kept objects' relative mass.
"""
from collections import Counter
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .conversions import transform_points


@dataclass
class StepResult:
    posterior: Optional[object]   # library Posterior, or None when nothing is to be published
    reason: str = ""              # why not ("" when published)


# reasons a message is not turned into a posterior; the counters use the same keys
NO_OBJECTS = "no objects"
NO_TRANSFORM = "no transform"
OUT_OF_ORDER = "out of order"
TOO_OLD = "too old"
FILTER_ERROR = "filter error"


def same_objects(a, b):
    """Same names, positions and affordances, in the same order."""
    return len(a) == len(b) and all(
        x.name == y.name and x.affordance == y.affordance
        and np.array_equal(np.asarray(x.position, float), np.asarray(y.position, float))
        for x, y in zip(a, b))


class IntentPipeline:
    def __init__(self, model, objects, filter_factory, camera=None, camera_frame="", max_age=1.0,
                 reset_on_person_change=True, filter_params=None):
        """filter_factory(model, objects, camera, **filter_params) -> IntentFilter. `camera` (the
        intrinsics) belongs to `camera_frame`: the filter gets base_T_camera for its solvePnP
        head pose only for keypoints in that frame (others, e.g. REP-155 points already in the
        base frame, use its 3-D fit)."""
        self.model = model
        self.camera = camera
        self.camera_frame = camera_frame
        self.max_age = float(max_age)
        self.reset_on_person_change = reset_on_person_change
        self._factory = filter_factory
        self._filter_params = dict(filter_params or {})
        self.filter = None
        self.objects = []
        self.last_stamp = None
        self.person_id = None
        self.counts = Counter()
        self.set_objects(objects)

    def set_objects(self, objects):
        """Replace the candidate objects. The first non-empty set builds the filter; later sets
        go through IntentFilter.set_objects (kept objects keep their relative mass). An empty set
        keeps the filter (and its posterior) but stops publishing until objects come back."""
        objects = list(objects or [])
        if objects:
            if self.filter is None:
                self.filter = self._factory(self.model, objects, self.camera, **self._filter_params)
            elif not same_objects(objects, self.objects):
                self.filter.set_objects(objects)
        self.objects = objects
        return self.objects

    def reset(self):
        """Back to the prior; the stamp gate is kept (stamps must still increase)."""
        if self.filter is not None:
            self.filter.reset()
        self.counts["reset"] += 1

    def gate(self, stamp, now):
        """"" if a message stamped `stamp` (s) at ROS time `now` (s) may be processed, else the
        reason it is dropped (counted)."""
        if self.max_age > 0 and now - stamp > self.max_age:
            self.counts[TOO_OLD] += 1
            return TOO_OLD
        if self.last_stamp is not None and stamp <= self.last_stamp:
            self.counts[OUT_OF_ORDER] += 1
            return OUT_OF_ORDER
        return ""

    def step(self, stamp, now, points_camera, base_T_camera, person_id="", frame_id=""):
        """One keypoints message: stamp/now in seconds, points in frame_id ({name: xyz or None}),
        base_T_camera the 4x4 base <- frame_id, or None when it is not available yet."""
        self.counts["received"] += 1
        if not self.objects:
            self.counts[NO_OBJECTS] += 1
            return StepResult(None, NO_OBJECTS)
        reason = self.gate(stamp, now)
        if reason:
            return StepResult(None, reason)
        if base_T_camera is None:
            self.counts[NO_TRANSFORM] += 1
            return StepResult(None, NO_TRANSFORM)
        if self.reset_on_person_change and self.person_id is not None and person_id != self.person_id:
            self.reset()
        self.person_id = person_id
        self.last_stamp = stamp
        points_base = transform_points(points_camera, base_T_camera)
        try:
            pnp_T = base_T_camera if (self.camera is not None and frame_id == self.camera_frame) else None
            posterior = self.filter.update(stamp, points_base, pnp_T)
        except Exception as e:  # the node never dies on a message; the reason is reported
            self.counts[FILTER_ERROR] += 1
            return StepResult(None, f"{FILTER_ERROR}: {type(e).__name__}: {e}")
        self.counts["published"] += 1
        return StepResult(posterior)
