"""Replanning mode, without ROS: keep the robot's current trajectory valid as the person moves.

``Replanner.update(now)`` takes the trajectory being executed (positions, times, start stamp)
and the latest person spheres. It checks the remainder of the trajectory from ``now`` with the
same dense FCL verification as the planner (same clearances); if the remainder is invalid it
plans from where the robot will be ``lookahead`` seconds later to the same goal, warm-started
from the remainder, and returns the repaired trajectory (which becomes the current one). If
the repair fails it returns a hold trajectory at that configuration when ``hold_on_failure``
(the robot stops rather than follow an unchecked path), else nothing.
"""

from dataclasses import dataclass

import numpy as np

from .planner import PlanResult


@dataclass
class Timed:
    positions: np.ndarray     # (K, dof)
    times: np.ndarray         # (K,) seconds from stamp
    stamp: float              # seconds (ROS time) of times[0] == 0

    def at(self, t):
        """Configuration at absolute time t (held at the ends)."""
        s = np.clip(t - self.stamp, self.times[0], self.times[-1])
        return np.array([np.interp(s, self.times, self.positions[:, j]) for j in range(self.positions.shape[1])])

    def remainder(self, t):
        s = t - self.stamp
        keep = self.times > s
        return np.vstack([self.at(t), self.positions[keep]])

    def finished(self, t):
        return t - self.stamp >= self.times[-1]


@dataclass
class Repair:
    kind: str                 # "repaired" | "hold"
    result: PlanResult
    stamp: float              # when the new trajectory starts
    reason: str


class Replanner:
    def __init__(self, planner, lookahead=0.1, hold_on_failure=True):
        self.planner = planner
        self.lookahead = float(lookahead)
        self.hold_on_failure = hold_on_failure
        self.current = None
        self.spheres = []
        self.boxes = []
        self.last_check = None

    def set_trajectory(self, positions, times, stamp):
        self.current = Timed(np.asarray(positions, float), np.asarray(times, float), float(stamp))

    def set_obstacles(self, spheres, boxes=()):
        self.spheres = list(spheres)
        self.boxes = list(boxes)

    def update(self, now):
        """Check the current trajectory's remainder at time ``now``; a Repair or None."""
        if self.current is None or self.current.finished(now):
            return None
        pl = self.planner
        rem = self.current.remainder(now)
        goal = rem[-1]
        scene = pl.build_scene(self.spheres, self.boxes)
        p = pl.params
        thresholds = (p.min_clearance, p.static_clearance, p.self_clearance)
        check = scene.verify_path(rem, p.verify_resolution, thresholds)
        self.last_check = check
        if (check.person_distance > thresholds[0] and check.static_distance > thresholds[1]
                and check.self_distance > thresholds[2]):
            return None
        t_new = now + self.lookahead
        start = self.current.at(t_new)
        warm = self.current.remainder(t_new)
        result = pl.plan(start, goal, self.spheres, self.boxes, warm_start=warm)
        why = (f"remainder invalid ({check.link} vs '{check.obstacle}' at {check.min_distance:.3f} m, "
               f"self {check.self_distance:.3f} m)")
        if result.success:
            self.set_trajectory(result.trajectory, result.times, t_new)
            return Repair("repaired", result, t_new, why + f"; repaired in {1e3 * result.planning_time:.1f} ms")
        if not self.hold_on_failure:
            return Repair("failed", result, t_new, why + f"; repair failed: {result.reason}")
        hold = PlanResult(True, "hold: " + result.reason, start[None, :], np.zeros(1),
                          np.zeros((1, len(start))), joint_names=pl.joint_names,
                          planning_time=result.planning_time)
        self.set_trajectory(start[None, :], np.zeros(1), t_new)
        return Repair("hold", hold, t_new, why + f"; repair failed ({result.reason}), holding")
