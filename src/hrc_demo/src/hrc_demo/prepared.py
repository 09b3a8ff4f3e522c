"""Plans prepared ahead for the subtasks a claim could turn the robot to (no ROS).

The demo's reaction is a task adaptation: the person claims the object the robot is heading
for, task_node drops that subtask, and the executive starts the next one at once. Planned only
then, that approach was most of the reaction (one CHOMP plan, 20-40 ms of the executive's CPU
on the demo machine). While the robot approaches an object, the motions a claim of it would
start are planned ahead, in the background, from where the robot is and against the obstacle
that claim brings (below): the approach of the next subtask still on its side (the first of
TaskState.pending that it would start), and the wait at home in case that approach is blocked
(Executive.preparations says which; the executive node's preparing thread makes them through
the planner service, ServicePlanner.prepare). When the claim comes the executive finds the
waypoints here (`take`) and plans from them as a warm start: chomp_lite moves
them onto the robot's start and returns them with no iteration when they pass the dense check
against the obstacle of that moment (else it optimises from them). Nothing here is sent to the
robot unverified: a prepared plan is only ever a warm start.

A plan is kept for its subtask's goal and the start it was planned from; it is taken only while
the robot is within MAX_START_OFFSET of that start (a warm start moved further is a poor guess)
and no older than MAX_AGE (the person has moved on). `stale` tells the preparing thread when to
plan again, at tighter bounds (REFRESH_OFFSET, REFRESH_AGE) so that a usable plan is ready most
of the time, and when the wrist its obstacle was built from moved on (BASIS_OFFSET).

The obstacle a claim brings. task_node claims an object after 5 posteriors over 0.7, so by then
obstacle_node publishes the ellipsoid from the wrist to that object; planned against the obstacle
of the moment before (a hand sphere, or an ellipsoid from where the wrist was), the prepared
waypoints failed the dense check at the claim and CHOMP optimised from them (18 ms and more,
the tail of the reaction). So they are planned against the obstacle that claim would bring:
`claim_spheres`, the ellipsoid from the newest wrist (`wrist_of`, read back from the newest
obstacle) to the object the robot heads for (the one a claim turns it from), built with
ur5_virtual_obstacle's library as obstacle_node builds it, every sphere grown by CLAIM_MARGIN:
the wrist goes on toward the object meanwhile (from a wrist further along the line to it, the
ellipsoid is the same one shrunk toward the object, inside this one) and not on a straight line.
The keys WAIT and HOME hold the two motions home a claim may need instead (the wait at home when
the next approach is blocked, the homing when nothing is left); their goal moves with the
robot's wrist roll (Executive._retreat_home), so they match within GOAL_TOLERANCE.
"""
import threading
from dataclasses import dataclass

import numpy as np

from ur5_virtual_obstacle.ellipsoid import ellipsoid_from_reach
from ur5_virtual_obstacle.policy import KIND_ELLIPSOID, KIND_HAND_SPHERE, PolicyConfig
from ur5_virtual_obstacle.spheres import decompose

# choices, not measured optima: the approach moves its fastest joint ~1 rad/s at the working
# pace, so a plan is planned again after ~0.1 s of motion and unusable after ~0.3 s; the
# refresh costs the planner node one plan (~20-40 ms of CPU) per turn at most
MAX_START_OFFSET = 0.3    # rad, any joint: the robot this far from the plan's start: not taken
MAX_AGE = 1.0             # s
REFRESH_OFFSET = 0.1      # rad: planned again beyond this
REFRESH_AGE = 0.4         # s
# m added to every sphere of a claim's obstacle (claim_spheres): the planner keeps ~3.5 cm from
# the spheres it plans against and the check at the claim needs 3 cm from the real ones, so
# without it 5 mm of wrist motion off the line to the object failed the check; a choice
CLAIM_MARGIN = 0.03
BASIS_OFFSET = 0.03       # m: the wrist this far from the one planned for: planned again
GOAL_TOLERANCE = MAX_START_OFFSET   # rad: the motions home (their goal keeps the wrist roll)
WAIT = "<wait>"           # key of the wait at home (Executive._wait_clear)
HOME = "<home>"           # key of the homing when nothing is left


def claim_spheres(wrist, target, config=None, margin=CLAIM_MARGIN):
    """The spheres of the obstacle obstacle_node publishes once the person is confident of
    `target` (base-frame position) with the wrist at `wrist` (ObstaclePolicy.decide's
    ellipsoid, decomposed), each radius grown by `margin`. `config`: obstacle_node's
    PolicyConfig (its defaults when None). Raises ValueError as ellipsoid_from_reach."""
    cfg = config or PolicyConfig()
    ell = ellipsoid_from_reach(wrist, target, cfg.r_b, cfg.r_c, cfg.min_semi_major)
    s = decompose(ell, cfg.max_spheres)
    return [(np.array(c, float), float(r) + margin) for c, r in zip(s.centers, s.radii)]


GOAL_REACH = 0.15          # m: spheres within this of the goal's tcp (plus their radius)


def away_from(spheres, tcp, reach=GOAL_REACH):
    """`spheres` without those within `reach` of the point `tcp` (the goal's tool point): the
    second try of a preparation whose goal the claim's obstacle encloses (the demo's next
    pre-grasp is at its edge, and the wrist moves on toward the claimed object until the claim:
    by then the obstacle has often left the goal). Only a warm start: the check at the claim is
    against the whole obstacle of then."""
    t = np.asarray(tcp, float)
    return [(c, r) for c, r in spheres
            if np.linalg.norm(np.asarray(c, float) - t) > float(r) + reach]


def wrist_of(kind, target, center, semi_axes, rotation, targets):
    """The wrist an obstacle of obstacle_node was built from (base frame), or None: a hand
    sphere's centre; an ellipsoid's far end from its target, 2 c - T, when `targets` (name ->
    position) knows the target (exact: c = (w + T) / 2), else c - a x (exact unless the
    semi-major axis was floored: the hand within 2 min_semi_major of the object); None for no
    person."""
    c = np.asarray(center, float)
    if kind == KIND_HAND_SPHERE:
        return c.copy()
    if kind != KIND_ELLIPSOID:
        return None
    t = (targets or {}).get(target)
    if t is not None:
        return 2.0 * c - np.asarray(t, float)
    return c - float(semi_axes[0]) * np.asarray(rotation, float)[:, 0]


@dataclass(frozen=True)
class PreparedPlan:
    subtask: str
    goal: np.ndarray
    start: np.ndarray
    waypoints: np.ndarray     # (K, dof), from start to goal; None: the plan failed
    t: float                  # when it was planned (the caller's clock)
    goal_tolerance: float = 1e-6   # rad, any joint: the goal it is taken for
    basis: object = None      # what its obstacle was built from (see stale), None: the newest


class PreparedPlans:
    """The store between the preparing thread (`put`, `stale`) and the executive (`take`);
    thread-safe."""

    def __init__(self):
        self._lock = threading.Lock()
        self._plans = {}

    @staticmethod
    def _offset(a, b):
        return float(np.abs(np.asarray(a, float) - np.asarray(b, float)).max())

    def put(self, subtask, goal, start, waypoints, t, goal_tolerance=1e-6, basis=None):
        """Keep `waypoints` (None: planning failed from `start`, not tried again before it is
        stale) as `subtask`'s plan to `goal` (taken for a goal within `goal_tolerance`),
        planned against the obstacle built from `basis` (see stale)."""
        W = None
        if waypoints is not None:
            W = np.asarray(waypoints, float)
            if W.ndim != 2 or len(W) < 2 or W.shape[1] != len(goal) or not np.all(np.isfinite(W)):
                raise ValueError(f"prepared plan for {subtask!r}: waypoints must be a finite "
                                 f"(K >= 2, {len(goal)}) array, got shape {W.shape}")
        p = PreparedPlan(subtask, np.array(goal, float), np.array(start, float), W, float(t),
                         float(goal_tolerance), None if basis is None else np.array(basis, float))
        with self._lock:
            self._plans[subtask] = p

    def _matching(self, subtask, goal):
        p = self._plans.get(subtask)
        if p is None or len(p.goal) != len(goal) or self._offset(p.goal, goal) > p.goal_tolerance:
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

    def stale(self, subtask, goal, q_now, now, basis=None):
        """Should `subtask`'s plan to `goal` be made (again) from q_now, for the obstacle built
        from `basis` (the wrist and the object of claim_spheres, or None: the newest obstacle)?
        Also when the basis changed: from None to a wrist (the person came into view) or by
        more than BASIS_OFFSET (the wrist moved on)."""
        with self._lock:
            p = self._matching(subtask, np.asarray(goal, float))
        if p is None or now - p.t > REFRESH_AGE or now < p.t or \
                self._offset(p.start, q_now) > REFRESH_OFFSET:
            return True
        if (p.basis is None) != (basis is None):
            return True
        return basis is not None and (np.shape(p.basis) != np.shape(basis)
                                      or self._offset(p.basis, basis) > BASIS_OFFSET)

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


def prepare_one(store, wanted, q_now, spheres, now, plan, fallback=None, basis=None):
    """One turn of the preparing thread: forget what is no longer wanted, then make the first
    stale plan of `wanted` ((subtask, goal) pairs, Executive.preparations) with
    `plan(start, goal, spheres) -> waypoints or None`; when that fails and `fallback` is given
    (`fallback(goal, spheres)` -> other spheres, e.g. those away from the goal), with those when
    they differ. `basis`: what the
    spheres were built from (stale). One subtask per turn, so that the planner's load stays
    bounded (a failed one is kept as failed until stale: the next turn plans the next
    subtask). Returns the subtask planned, or "" when none was stale."""
    store.keep_only([s for s, _ in wanted])
    for subtask, goal in wanted:
        if not store.stale(subtask, goal, q_now, now, basis):
            continue
        q, g = np.asarray(q_now, float), np.asarray(goal, float)
        W = plan(q, g, list(spheres))
        if W is None and fallback is not None:
            other = list(fallback(g, list(spheres)))
            key = lambda sph: [(tuple(np.asarray(c, float)), float(r)) for c, r in sph]
            if key(other) != key(spheres):
                W = plan(q, g, other)
        store.put(subtask, goal, q_now, W, now,
                  GOAL_TOLERANCE if subtask in (WAIT, HOME) else 1e-6, basis)
        return subtask
    return ""
