"""The robot's task sequence S = (s_1 .. s_k) adapted to the person's intent (paper III-C).

A subtask is named by the object it brings to the drop location (default: milk, banana, cereal,
to the bowl). Each subtask is in exactly one place:

- ``current``: the one the robot executes now (the first of the rest, in sequence order);
- ``pending``: still to be done by the robot after current, in sequence order;
- ``done``: the robot reported it finished (it placed the object);
- ``taken_by_person``: the person is going for its object (*claimed*) or took it (*grasped*).

Transitions:

- claim: a pending or current subtask whose object has posterior probability >= ``threshold``
  for ``frames`` consecutive posterior messages leaves the robot's sequence. If it was current,
  the robot abandons it and current moves on to the next pending one (paper demo, 1c and 2a).
  A subtask whose object the robot already holds (``robot_holding``) cannot be claimed.
- release: a claimed but not grasped subtask whose probability stays below
  ``release_threshold`` for ``release_frames`` consecutive posteriors (intent moved away before
  the person grasped) goes back into pending at its sequence position; it becomes current only
  if the robot is idle (no preemption of the subtask in progress).
- grasp: "grasped" means the subtask is claimed and the wrist keypoint (base frame) is within
  ``grasp_distance`` (default 0.08 m) of the object's bounding box (SceneObject pose and size)
  for ``grasp_frames`` (default 3) consecutive keypoints frames: the hand is at the object it
  was predicted to go for. That is what the data can show: the keypoints have the wrist and two
  knuckles, no fingertips, so a closing hand is not observable; in the mrl-1 dataset the wrist
  stops 1-6 cm from the target's box at the grasp. A grasped subtask is taken for good (no
  release). A hand merely resting near an object it was not predicted to go for (some
  trajectories start next to the banana) takes nothing.
- contested: a subtask on the robot's side whose object had probability >= ``contest_threshold``
  in any of the last ``contest_frames`` posteriors: the person's reach may still be going for
  it. It stays in the sequence (no claim), but an executor should not commit to grasping it
  yet (hrc_demo's executive waits at the pre-grasp instead of descending). Only meaningful while
  a person is in view: with no posteriors the window does not move.
- robot done: the executor reports a subtask finished -> done; current moves on.
- reset: back to the configured sequence, all counters cleared.

Every method returns the list of human-readable events it caused (empty = no change), which the
node publishes in TaskState.event. No ROS imports.
"""

import numpy as np
from bi_geometry import quaternion_xyzw_to_matrix

DEFAULT_SEQUENCE = ("milk", "banana", "cereal")


def validate_sequence(sequence, name="sequence"):
    seq = list(sequence) if not isinstance(sequence, str) else None
    if not seq or not all(isinstance(s, str) and s.strip() for s in seq):
        raise ValueError(f"{name} must be a non-empty list of object names, got {sequence!r}")
    dup = sorted({s for s in seq if seq.count(s) > 1})
    if dup:
        raise ValueError(f"{name} names a subtask more than once: {dup}")
    return [s.strip() for s in seq]


def distance_to_box(point, center, size, quaternion_xyzw=(0.0, 0.0, 0.0, 1.0)):
    """Euclidean distance (m) from a point to an oriented box (0 inside)."""
    rot = quaternion_xyzw_to_matrix(quaternion_xyzw)
    local = (np.asarray(point, float) - np.asarray(center, float)) @ rot
    outside = np.maximum(np.abs(local) - np.asarray(size, float) / 2.0, 0.0)
    return float(np.linalg.norm(outside))


class TaskSequence:
    def __init__(self, sequence=DEFAULT_SEQUENCE, threshold=0.7, frames=5,
                 release_threshold=0.4, release_frames=5, grasp_distance=0.08, grasp_frames=3,
                 contest_threshold=0.15, contest_frames=10):
        self.sequence = validate_sequence(sequence)
        if not 0.0 < threshold <= 1.0:
            raise ValueError(f"threshold must be in (0, 1], got {threshold}")
        if not 0.0 <= release_threshold < threshold:
            raise ValueError(f"release_threshold must be in [0, threshold={threshold}), "
                             f"got {release_threshold}")
        for key, val in (("frames", frames), ("release_frames", release_frames),
                         ("grasp_frames", grasp_frames)):
            if int(val) != val or val < 1:
                raise ValueError(f"{key} must be an integer >= 1, got {val}")
        if not 0.0 < contest_threshold <= threshold:
            raise ValueError(f"contest_threshold must be in (0, threshold={threshold}], "
                             f"got {contest_threshold}")
        if int(contest_frames) != contest_frames or contest_frames < 0:
            raise ValueError(f"contest_frames must be an integer >= 0, got {contest_frames}")
        if not grasp_distance >= 0.0:
            raise ValueError(f"grasp_distance must be >= 0, got {grasp_distance}")
        self.threshold, self.frames = float(threshold), int(frames)
        self.release_threshold, self.release_frames = float(release_threshold), int(release_frames)
        self.grasp_distance, self.grasp_frames = float(grasp_distance), int(grasp_frames)
        self.contest_threshold, self.contest_frames = float(contest_threshold), int(contest_frames)
        self.reset()

    # -- state ----------------------------------------------------------------------------
    def reset(self):
        self.current = self.sequence[0]
        self.pending = list(self.sequence[1:])
        self.done = []
        self.claimed = {}            # name -> grasped (bool), in claim order
        self.robot_holding = ""
        self._confident = dict.fromkeys(self.sequence, 0)
        self._away = dict.fromkeys(self.sequence, 0)
        self._at_object = dict.fromkeys(self.sequence, 0)
        self._contest = dict.fromkeys(self.sequence, 0)   # posteriors left in the window
        return [f"reset: sequence {self.sequence}"]

    @property
    def taken_by_person(self):
        return list(self.claimed)

    @property
    def grasped_by_person(self):
        return [s for s, g in self.claimed.items() if g]

    @property
    def contested(self):
        """Subtasks on the robot's side the person's reach may still be going for."""
        return [s for s in self._robot_side() if self._contest[s] > 0]

    @property
    def finished(self):
        return not self.current and not self.pending

    def snapshot(self):
        return {"sequence": list(self.sequence), "pending": list(self.pending),
                "done": list(self.done), "taken_by_person": self.taken_by_person,
                "grasped_by_person": self.grasped_by_person, "current": self.current,
                "finished": self.finished, "contested": self.contested}

    def robot_side(self):
        """Subtasks still on the robot's side: current first, then pending."""
        return ([self.current] if self.current else []) + self.pending

    _robot_side = robot_side      # older name, used by hrc_demo

    def _remove_from_robot(self, name):
        """Take a subtask out of current/pending; returns the abandon note if it was current."""
        if name == self.current:
            self.current = self.pending.pop(0) if self.pending else ""
            return f": robot abandons {name}, " + (
                f"moves on to {self.current}" if self.current else "nothing left for the robot")
        self.pending.remove(name)
        return ""

    def _reinsert(self, name):
        rank = self.sequence.index
        self.pending = sorted(self.pending + [name], key=rank)
        if not self.current:
            self.current = self.pending.pop(0)

    def unknown_names(self, scene_names):
        """Subtasks whose object is not among the scene's object names."""
        known = set(scene_names)
        return [s for s in self.sequence if s not in known]

    # -- inputs ---------------------------------------------------------------------------
    def on_posterior(self, probabilities):
        """probabilities: {object name: P}. Objects not in the sequence are ignored."""
        events = []
        for name in self.sequence:
            p = probabilities.get(name)
            if p is None or not np.isfinite(p):
                continue                       # no evidence either way for this object
            self._contest[name] = (self.contest_frames if p >= self.contest_threshold
                                   else max(self._contest[name] - 1, 0))
            if name in self.claimed:
                if self.claimed[name]:
                    continue
                self._away[name] = self._away[name] + 1 if p < self.release_threshold else 0
                if self._away[name] >= self.release_frames:
                    del self.claimed[name]
                    self._away[name] = self._confident[name] = 0
                    self._reinsert(name)
                    events.append(f"intent moved away from {name} before the person grasped it "
                                  f"(P={p:.2f} < {self.release_threshold:g} for "
                                  f"{self.release_frames} frames): {name} back in the sequence")
                continue
            if name not in self._robot_side() or name == self.robot_holding:
                self._confident[name] = 0
                continue
            self._confident[name] = self._confident[name] + 1 if p >= self.threshold else 0
            if self._confident[name] >= self.frames:
                self._confident[name] = self._away[name] = 0
                note = self._remove_from_robot(name)
                self.claimed[name] = False
                events.append(f"person predicted on {name} (P={p:.2f} >= {self.threshold:g} for "
                              f"{self.frames} frames){note}")
        return events

    def on_wrist(self, wrist, objects):
        """wrist: base-frame point (or None); objects: {name: (center, size, quaternion_xyzw)}."""
        w = None if wrist is None else np.asarray(wrist, float)
        if w is None or w.shape != (3,) or not np.all(np.isfinite(w)):
            return []                          # unobserved: counters keep their value
        events = []
        for name in self.sequence:
            geom = objects.get(name)
            if name not in self.claimed or self.claimed[name] or geom is None:
                self._at_object[name] = 0
                continue
            near = distance_to_box(w, *geom) <= self.grasp_distance
            self._at_object[name] = self._at_object[name] + 1 if near else 0
            if self._at_object[name] >= self.grasp_frames:
                self.claimed[name] = True
                events.append(f"person grasped {name} (wrist within {self.grasp_distance:g} m of "
                              f"it for {self.grasp_frames} frames): taken for good")
        return events

    def on_robot_holding(self, name):
        """The executor grasped ``name`` ("" = released): the person can no longer claim it."""
        name = (name or "").strip()
        if name and name not in self.sequence:
            raise ValueError(f"robot holding unknown subtask '{name}' (sequence {self.sequence})")
        if name == self.robot_holding:
            return []
        self.robot_holding = name
        return [f"robot holding {name}" if name else "robot released its object"]

    def on_robot_done(self, name):
        name = (name or "").strip()
        if name not in self.sequence:
            raise ValueError(f"robot reported unknown subtask '{name}' done "
                             f"(sequence {self.sequence})")
        if name in self.done:
            return []
        if self.robot_holding == name:
            self.robot_holding = ""
        note = ""
        if name in self.claimed:
            note = " (it was marked taken by the person; the robot's report wins)"
            del self.claimed[name]
        elif name != self.current:
            note = f" (out of order: current was {self.current or 'none'})"
        if name in self._robot_side():
            if name == self.current:
                self.current = self.pending.pop(0) if self.pending else ""
            else:
                self.pending.remove(name)
        self.done.append(name)
        tail = f", next {self.current}" if self.current else ", sequence finished"
        return [f"robot done {name}{note}{tail}"]
