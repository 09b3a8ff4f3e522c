"""Plans prepared ahead for the subtasks a claim could turn the robot to (no ROS).

The demo's reaction is a task adaptation: the person claims the object the robot is heading
for, task_node drops that subtask, and the executive starts the next one at once. Planned only
then, that approach was most of the reaction (one CHOMP plan, 20-40 ms of the executive's CPU
on the demo machine). While the robot approaches an object, the subtasks still on its side
(TaskState.pending: the objects the posterior has not given to the person) are planned ahead,
in the background, from where the robot is and against the newest obstacle
(Executive.preparations says which; the executive node's preparing thread makes them through
the planner service, ServicePlanner.prepare). When the claim comes the executive finds the
next subtask's waypoints here (`take`) and plans from them as a warm start: chomp_lite moves
them onto the robot's start and returns them with no iteration when they pass the dense check
against the obstacle of that moment (else it optimises from them). Nothing here is sent to the
robot unverified: a prepared plan is only ever a warm start.

A plan is kept for its subtask's goal and the start it was planned from; it is taken only while
the robot is within MAX_START_OFFSET of that start (a warm start moved further is a poor guess)
and no older than MAX_AGE (the person has moved on). `stale` tells the preparing thread when to
plan again, at tighter bounds (REFRESH_OFFSET, REFRESH_AGE) so that a usable plan is ready most
of the time.
"""
import threading
from dataclasses import dataclass

import numpy as np

# choices, not measured optima: the approach moves its fastest joint ~1 rad/s at the working
# pace, so a plan is planned again after ~0.1 s of motion and unusable after ~0.3 s; the
# refresh costs the planner node one plan (~20-40 ms of CPU) per turn at most
MAX_START_OFFSET = 0.3    # rad, any joint: the robot this far from the plan's start: not taken
MAX_AGE = 1.0             # s
REFRESH_OFFSET = 0.1      # rad: planned again beyond this
REFRESH_AGE = 0.4         # s


@dataclass(frozen=True)
class PreparedPlan:
    subtask: str
    goal: np.ndarray
    start: np.ndarray
    waypoints: np.ndarray     # (K, dof), from start to goal; None: the plan failed
    t: float                  # when it was planned (the caller's clock)


class PreparedPlans:
    """The store between the preparing thread (`put`, `stale`) and the executive (`take`);
    thread-safe."""

    def __init__(self):
        self._lock = threading.Lock()
        self._plans = {}

    @staticmethod
    def _offset(a, b):
        return float(np.abs(np.asarray(a, float) - np.asarray(b, float)).max())

    def put(self, subtask, goal, start, waypoints, t):
        """Keep `waypoints` (None: planning failed from `start`, not tried again before it is
        stale) as `subtask`'s plan to `goal`."""
        W = None
        if waypoints is not None:
            W = np.asarray(waypoints, float)
            if W.ndim != 2 or len(W) < 2 or W.shape[1] != len(goal) or not np.all(np.isfinite(W)):
                raise ValueError(f"prepared plan for {subtask!r}: waypoints must be a finite "
                                 f"(K >= 2, {len(goal)}) array, got shape {W.shape}")
        p = PreparedPlan(subtask, np.array(goal, float), np.array(start, float), W, float(t))
        with self._lock:
            self._plans[subtask] = p

    def _matching(self, subtask, goal):
        p = self._plans.get(subtask)
        if p is None or len(p.goal) != len(goal) or self._offset(p.goal, goal) > 1e-6:
            return None
        return p

    def take(self, subtask, goal, q_now, now):
        """The waypoints prepared for `subtask` to `goal`, when planned from within
        MAX_START_OFFSET of q_now at most MAX_AGE s ago; else None."""
        with self._lock:
            p = self._matching(subtask, np.asarray(goal, float))
        if p is None or p.waypoints is None or now - p.t > MAX_AGE or now < p.t - 1e-9 or \
                self._offset(p.start, q_now) > MAX_START_OFFSET:
            return None
        return p.waypoints.copy()

    def stale(self, subtask, goal, q_now, now):
        """Should `subtask`'s plan to `goal` be made (again) from q_now?"""
        with self._lock:
            p = self._matching(subtask, np.asarray(goal, float))
        return p is None or now - p.t > REFRESH_AGE or now < p.t or \
            self._offset(p.start, q_now) > REFRESH_OFFSET

    def keep_only(self, subtasks):
        """Forget the plans of subtasks no longer wanted (taken, done)."""
        with self._lock:
            for s in [s for s in self._plans if s not in subtasks]:
                del self._plans[s]

    def clear(self):
        with self._lock:
            self._plans.clear()

    def __len__(self):
        with self._lock:
            return len(self._plans)


def prepare_one(store, wanted, q_now, spheres, now, plan):
    """One turn of the preparing thread: forget what is no longer wanted, then make the first
    stale plan of `wanted` ((subtask, goal) pairs, Executive.preparations) with
    `plan(start, goal, spheres) -> waypoints or None`. One plan per turn, so that the planner's
    load stays bounded (a failed one is kept as failed until stale: the next turn plans the
    next subtask). Returns the subtask planned, or "" when none was stale."""
    store.keep_only([s for s, _ in wanted])
    for subtask, goal in wanted:
        if not store.stale(subtask, goal, q_now, now):
            continue
        W = plan(np.asarray(q_now, float), np.asarray(goal, float), list(spheres))
        store.put(subtask, goal, q_now, W, now)
        return subtask
    return ""
