"""What the intent node does with one keypoints message, without ROS: the gate on stamps, the
object set, the camera->base move and the IntentFilter update. The node only looks up the
transform, calls `step` and publishes what it returns; everything it decides is tested here.

Semantics (documented in README_ROS.md):
- no objects: nothing is published (reason "no objects");
- no camera->base transform: nothing is published (reason "no transform"); the first message
  after the transform arrives is processed normally;
- the stamp window: a stamp older than `max_age` seconds against ROS now is dropped ("too
  old"), one more than `max_future` seconds ahead of it is dropped ("from the future") and never
  becomes the last stamp, so one bad stamp blinds the node for at most `max_future`; else one
  not newer than the last processed stamp is dropped ("out of order"). All are counted. When
  ROS time itself goes back (a sim clock restarted) so that the last stamp lies more than
  `max_future` ahead of now, the last stamp is forgotten ("clock jumped back"). "Ahead" is
  counted from now plus `source_ahead`, the source's clock offset when it runs ahead (the
  node's StampClock.typical_offset: the median over recent messages, so a camera host whose
  clock is 2 s ahead is processed while one stamp an hour ahead is still dropped);
- a new PersonKeypoints.person_id resets the filter first (reset_on_person_change) and starts
  a new stamp order (its stamps are not compared with the last person's), which is how a
  replay starts each trajectory from the prior exactly like `bi-intent evaluate`; `reset()`
  (the node's `~reset`) forgets the last stamp too;
- objects added or removed: IntentFilter.set_objects keeps the kept objects' relative mass.
"""
import math
from collections import Counter
from dataclasses import dataclass
from typing import Optional

import numpy as np



@dataclass
class StepResult:
    posterior: Optional[object]   # library Posterior, or None when nothing is to be published
    reason: str = ""              # why not ("" when published)


# reasons a message is not turned into a posterior; the counters use the same keys
NO_OBJECTS = "no objects"
NO_TRANSFORM = "no transform"
OUT_OF_ORDER = "out of order"
TOO_OLD = "too old"
FUTURE = "from the future"
CLOCK_BACK = "clock jumped back"
BAD_STAMP = "bad stamp"
FILTER_ERROR = "filter error"


def same_objects(a, b):
    """Same names, positions and affordances, in the same order."""
    return len(a) == len(b) and all(
        x.name == y.name and x.affordance == y.affordance
        and np.array_equal(np.asarray(x.position, float), np.asarray(y.position, float))
        for x, y in zip(a, b))


class IntentPipeline:
    def __init__(self, model, objects, filter_factory, camera=None, camera_frame="", max_age=1.0,
                 reset_on_person_change=True, filter_params=None, max_future=0.5):
        """filter_factory(model, objects, camera, **filter_params) -> IntentFilter. `camera` (the
        intrinsics) belongs to `camera_frame`: the filter gets base_T_camera for its solvePnP
        head pose only for keypoints in that frame (others, e.g. REP-155 points already in the
        base frame, use its 3-D fit)."""
        self.model = model
        self.camera = camera
        self.camera_frame = camera_frame
        self.max_age = float(max_age)
        self.max_future = float(max_future)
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
        """Back to the prior, and a new stamp order: the next stamp inside the window is taken
        whatever the last one was."""
        if self.filter is not None:
            self.filter.reset()
        self.last_stamp = None
        self.counts["reset"] += 1

    def gate(self, stamp, now, person_id=None, source_ahead=0.0):
        """"" if a message stamped `stamp` (s) at ROS time `now` (s) may be processed, else the
        reason it is dropped (counted). `person_id` (when given) of a new person skips the order
        check: the new person's stamps start their own order. `source_ahead` (s): how far the
        source's clock typically runs ahead of ours (only > 0 counts), added to `now` for the
        future window."""
        if not math.isfinite(stamp):
            self.counts[BAD_STAMP] += 1
            return BAD_STAMP
        if self.max_age > 0 and now - stamp > self.max_age:
            self.counts[TOO_OLD] += 1
            return TOO_OLD
        ahead_ref = now + max(0.0, float(source_ahead))
        if self.max_future > 0 and stamp - ahead_ref > self.max_future:
            self.counts[FUTURE] += 1
            return FUTURE
        if (self.max_future > 0 and self.last_stamp is not None
                and self.last_stamp - ahead_ref > self.max_future):
            self.counts[CLOCK_BACK] += 1
            self.last_stamp = None
        if self.new_person(person_id):
            return ""
        if self.last_stamp is not None and stamp <= self.last_stamp:
            self.counts[OUT_OF_ORDER] += 1
            return OUT_OF_ORDER
        return ""

    def count_dropped(self, reason):
        """A message dropped before the pipeline saw it (the node's transform queue)."""
        self.counts["received"] += 1
        self.counts[reason] += 1

    def new_person(self, person_id):
        """True when `person_id` starts a new track (reset_on_person_change)."""
        return (self.reset_on_person_change and person_id is not None
                and self.person_id is not None and person_id != self.person_id)

    def step(self, stamp, now, points_camera, base_T_camera, person_id="", frame_id="",
             source_ahead=0.0):
        """One keypoints message: stamp/now in seconds, points in frame_id ({name: xyz or None}),
        base_T_camera the 4x4 base <- frame_id, or None when it is not available yet;
        source_ahead as in `gate`."""
        self.counts["received"] += 1
        if not self.objects:
            self.counts[NO_OBJECTS] += 1
            return StepResult(None, NO_OBJECTS)
        reason = self.gate(stamp, now, person_id, source_ahead)
        if reason:
            return StepResult(None, reason)
        if base_T_camera is None:
            self.counts[NO_TRANSFORM] += 1
            return StepResult(None, NO_TRANSFORM)
        if self.new_person(person_id):
            self.reset()
        self.person_id = person_id
        self.last_stamp = stamp
        try:
            pnp_T = base_T_camera if (self.camera is not None and frame_id == self.camera_frame) else None
            # the filter moves the keypoints it reads to the base frame itself
            posterior = self.filter.update(stamp, points_camera, pnp_T, base_T_points=base_T_camera)
        except Exception as e:  # the node never dies on a message; the reason is reported
            self.counts[FILTER_ERROR] += 1
            return StepResult(None, f"{FILTER_ERROR}: {type(e).__name__}: {e}")
        self.counts["published"] += 1
        return StepResult(posterior)
