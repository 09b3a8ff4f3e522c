"""The robot executive: pick each subtask's object and drop it in the bowl, safely.

An explicit state machine, no ROS: the node (nodes/executive) and the in-process benchmark
(hrc_demo.bench) drive the same class through two typed ports (`PlannerPort`, `RobotPort`) and
the task sequence's inputs to `tick` (the subtask to do, whether the sequence is finished, the
contested subtasks) and `set_obstacles` (the person's spheres). Only plans the planner verified
(`Plan.success`) are ever sent to the robot: the executive never moves along an unchecked path.

What the machine is in: `state` (one of `State`, every situation the robot can be in) and `leg`
(one of `Leg`, the motion being pursued: its goal, the objects left out of the world, what is
carried); the three states that wait for a failed plan's retry (HOLD, ESCAPE, WAIT_CLEAR) keep
the leg they retry. Every change of state goes through `_enter`, which checks it against
`TRANSITIONS` (the table in the README) and records it in `transitions`. The other attributes
are data: the subtask, the goal, the path sent, the obstacles, the subtasks closed, and two
notes for the event log (which reaction the next motion answers).

The task sequence hears from the executive through `report(event, subtask)`: "started",
"done", "abandoned" (the person took it), "failed" (it could not be grasped).

Why the rules are what they are (measured in the bench, see the README): a replan keeps the
arm's velocity (the planner port's `retime`; timed from rest, replans braked the arm to a stop
inside the person's reach); every retreat from the person (the back-up of a descent, the lift
of an abandoned descent, an escape, the wait at home) runs at the port's faster retreat limits;
an abandoned descent backs straight up first (plans to the next object start against the
object's box and fail); a contested object is not grasped (a reach committed to on an unsettled
posterior is how a robot ends up doing what the person does).
"""
from collections import deque
from dataclasses import dataclass, field
from enum import Enum
from typing import Optional, Protocol

import numpy as np

from chomp_lite.failures import PlanFailure
from hrc_demo import prepared as ahead_keys     # its WAIT and HOME keys


class State(str, Enum):
    """Every situation the robot can be in (str values: they go into the event log)."""
    IDLE = "idle"              # no subtask (start, after a delivery or an abandoned back-off)
    APPROACH = "approach"      # to the pre-grasp above the subtask's object
    YIELD = "yield"            # at the pre-grasp, the person's reach may be for the object
    DESCEND = "descend"        # from the pre-grasp to the grasp
    BACK_UP = "back_up"        # the person's obstacle took the grasp mid-descent: up to the
                               # pre-grasp at the retreat pace, the subtask kept
    BACK_OFF = "back_off"      # no object in the gripper (abandoned descent, failed grasp): up
                               # to the pre-grasp, then IDLE
    LIFT = "lift"              # the object in the gripper, up to the pre-grasp
    TRANSPORT = "transport"    # to the drop pose above the bowl
    WAIT_HOME = "wait_home"    # a contested next subtask: to home, to wait there (then IDLE)
    HOMING = "homing"          # the sequence finished: to home
    DONE = "done"              # at home, the sequence finished
    HOLD = "hold"              # a plan failed: holding still, the leg retried every retry_period
    ESCAPE = "escape"          # a plan failed inside the person's obstacle: backing off along a
                               # path verified against the other spheres, the leg retried
    WAIT_CLEAR = "wait_clear"  # the task adaptation's next approach failed: to home along a
                               # verified path (the reaction), the approach retried


class Leg(str, Enum):
    """The motion being pursued (its goal); str values, as the events' `phase`."""
    IDLE = "idle"
    APPROACH = "approach"      # goal: the pre-grasp
    DESCEND = "descend"        # the grasp
    LIFT = "lift"              # the pre-grasp (the object held, or the last one's when none)
    TRANSPORT = "transport"    # the drop pose
    HOME = "home"              # home
    WAIT = "wait"              # home, the tool's roll kept (a retreat)


# the phases the tests and the events compare with (str enums equal their values)
IDLE, APPROACH, DESCEND, LIFT, TRANSPORT, HOME, WAIT = (
    Leg.IDLE, Leg.APPROACH, Leg.DESCEND, Leg.LIFT, Leg.TRANSPORT, Leg.HOME, Leg.WAIT)

HISTORY = 10000    # events and changes of state kept in memory (the newest)
RETRYING = (State.HOLD, State.ESCAPE, State.WAIT_CLEAR)   # a failed leg, retried
# heading for an object the person may claim: the approaches of the subtasks still on the
# robot's side are prepared meanwhile (Executive.preparations; the retrying states when the
# leg they retry is the approach)
PREPARING = (State.APPROACH, State.YIELD, State.BACK_UP) + RETRYING
FREE = (State.IDLE, State.DONE, State.HOMING, State.WAIT_HOME)   # may start a subtask
LEG_OF = {State.APPROACH: Leg.APPROACH, State.YIELD: Leg.APPROACH, State.BACK_UP: Leg.APPROACH,
          State.DESCEND: Leg.DESCEND, State.BACK_OFF: Leg.LIFT, State.LIFT: Leg.LIFT,
          State.TRANSPORT: Leg.TRANSPORT, State.WAIT_HOME: Leg.WAIT, State.HOMING: Leg.HOME,
          State.IDLE: Leg.IDLE, State.DONE: Leg.IDLE}


@dataclass(frozen=True)
class Transition:
    source: State
    on: str                    # the input (see INPUTS)
    target: State
    why: str = ""


INPUTS = {
    "subtask": "the task sequence gives a subtask not done yet, not contested",
    "prepared": "the same right after a claim, with the subtask's approach prepared ahead "
                "(PreparedPort: planned while the robot was heading for the claimed object)",
    "resume": "the same, and the gripper already holds its object (a restarted executive)",
    "contested": "the subtask given is contested (the person's reach may be for it)",
    "finished": "the task sequence is finished",
    "dropped": "the task sequence took the subtask away (the person claimed it)",
    "arrived": "the motion in progress ended",
    "settled": "at the pre-grasp, the subtask no longer contested",
    "grasped": "arrived at the grasp, the gripper has the object",
    "grasp_failed": "arrived at the grasp, the object was not there",
    "released": "arrived above the bowl, the object let go",
    "cut": "a new obstacle set cuts the rest of the motion; the replan succeeded",
    "plan_failed": "no verified plan for the leg (on a start, a cut or a retry)",
    "retry_ok": "a retry of the failed leg planned",
}


TABLE = []       # the rows as written: (sources, input, targets, why), each a cross product


def _rows(sources, on, targets, why=""):
    targets = list(targets) if isinstance(targets, (list, tuple)) else [targets]
    TABLE.append((list(sources), on, targets, why))
    return [Transition(s, on, s if t is SAME else t, why) for s in sources for t in targets]


S = State
SAME = "same"                        # in a row: the source state itself
MOVING = [S.APPROACH, S.DESCEND, S.LIFT, S.BACK_OFF, S.TRANSPORT, S.WAIT_HOME, S.HOMING]
LEG_STATES = MOVING + [S.IDLE]       # where a retried leg that planned goes (_leg_state)
TRANSITIONS = tuple(
    # starting work
    _rows(FREE, "subtask", S.APPROACH, "plan to the pre-grasp")
    + _rows([S.IDLE], "prepared", S.APPROACH, "plan to the pre-grasp, the prepared waypoints "
            "offered first: taken when they pass the dense check from where the robot is against "
            "the obstacle of now, else planned as without them")
    + _rows(FREE, "resume", S.TRANSPORT, "carry the held object on to the bowl")
    + _rows([S.IDLE, S.DONE], "contested", S.WAIT_HOME, "away from home: go there, wait")
    + _rows([S.WAIT_HOME], "arrived", S.IDLE, "at home: wait for the intent to settle")
    + _rows([S.IDLE], "finished", S.HOMING, "plan to home")
    + _rows([S.HOMING], "arrived", S.DONE, "event `home` (the task time)")
    # the subtask's legs
    + _rows([S.APPROACH, S.BACK_UP], "arrived", S.DESCEND, "not contested")
    + _rows([S.APPROACH, S.BACK_UP], "contested", S.YIELD, "wait at the pre-grasp")
    + _rows([S.YIELD], "settled", S.DESCEND, "the object left the contested set")
    + _rows([S.DESCEND], "grasped", S.LIFT, "`/robot/holding` (node)")
    + _rows([S.DESCEND], "grasp_failed", S.BACK_OFF, "the subtask reported failed")
    + _rows([S.LIFT], "arrived", S.TRANSPORT, "the person's spheres raised by the hang")
    + _rows([S.TRANSPORT], "released", S.IDLE, "the subtask reported done")
    + _rows([S.BACK_OFF], "arrived", S.IDLE, "at the pre-grasp, empty-handed")
    # task adaptation
    + _rows([S.APPROACH, S.YIELD, S.BACK_UP, S.HOLD, S.ESCAPE, S.WAIT_CLEAR], "dropped", S.IDLE,
            "abandoned (not during the descent); a next subtask starts in the same tick, from its "
            "prepared plan when one is ready")
    + _rows([S.DESCEND, S.HOLD, S.ESCAPE], "dropped", S.BACK_OFF,
            "abandoned during the descent: straight up first")
    # a new obstacle set cutting the motion: replanned from where the robot is
    + _rows(MOVING + [S.IDLE], "cut", SAME, "warm-started from the rest of the motion, at the arm's velocity (IDLE: an abandoned "
            "motion still going on)")
    + _rows([S.BACK_UP], "cut", S.APPROACH, "replanned at the working pace")
    + _rows([S.ESCAPE], "cut", LEG_STATES, "the retried leg's state (HOLD is still: no cut)")
    + _rows([S.WAIT_CLEAR], "cut", S.APPROACH, "the retried approach")
    # a plan that failed (a start, a cut or a retry)
    + _rows(MOVING + [S.IDLE, S.BACK_UP] + list(RETRYING), "plan_failed", [S.HOLD, S.ESCAPE],
            "ESCAPE when inside some of the person's spheres (back off toward home), else HOLD "
            "(from HOLD/ESCAPE: a retry of an obstacle's reaction, or a cut of the escape; "
            "other failed retries change nothing)")
    + _rows([S.APPROACH, S.WAIT_CLEAR], "plan_failed", S.WAIT_CLEAR,
            "the adaptation's next approach (or a cut of that wait): home along a verified path")
    + _rows([S.DESCEND, S.HOLD, S.ESCAPE], "plan_failed", S.BACK_UP,
            "a cut of the descent: back up to the pre-grasp at the retreat pace")
    + _rows([S.HOLD, S.ESCAPE], "retry_ok", LEG_STATES, "the retried leg's state")
    + _rows([S.WAIT_CLEAR], "retry_ok", S.APPROACH, "the retried approach")
)
del S

_ALLOWED = {(t.source, t.on, t.target) for t in TRANSITIONS}


def allowed(source, on, target):
    """Is `source --on--> target` a row of TRANSITIONS?"""
    return (source, on, target) in _ALLOWED


def transition_table():
    """TRANSITIONS as a markdown table, one line per group of rows as written (every source
    with every target); the README shows this text, a test compares them."""
    lines = ["| from | input | to | note |", "| --- | --- | --- | --- |"]
    for sources, on, targets, why in TABLE:
        to = ", ".join("(the same)" if t is SAME else t.value for t in targets)
        lines.append(f"| {', '.join(x.value for x in sources)} | {on} | {to} | {why} |")
    return "\n".join(lines)


@dataclass
class Plan:
    success: bool
    path: object = None          # bi_robot.trajectory.JointPath when success
    reason: str = ""             # for people (the log); decisions use `code` and `escape`
    planning_time: float = 0.0   # s
    min_clearance: float = float("nan")
    code: PlanFailure = PlanFailure.NONE   # the planner's failure code (chomp_lite.failures)
    escape: bool = False         # planned without the spheres around the start (an escape)


class PlannerPort(Protocol):
    """The executive's planner (hrc_demo.planning: LibraryPlanner, ServicePlanner)."""

    def plan(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None,
             prepared=None) -> Plan:
        """A verified plan; `ignore`: objects left out of the world, `boxes`: extra boxes;
        `prepared`: waypoints planned ahead from near `start` (a candidate, verified as any)."""

    def plan_now(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None,
                 prepared=None) -> Plan:
        """The same, in this process (no service round trip): the reactions' plans."""

    def valid(self, path, t_from, spheres, q_now=None) -> bool:
        """Is the rest of `path` (from t_from s) clear of `spheres`?"""

    def escape(self, start, goal, spheres) -> Optional[Plan]:
        """None when the start is inside none of the spheres, else a plan against the others."""

    def retreat(self, path):
        """The same waypoints timed from rest at the retreat limits."""

    def retime(self, path, dq_now, retreat=False):
        """The same waypoints timed to start at the joint velocity dq_now."""


class PreparedPort(Protocol):
    """Plans made ahead (hrc_demo.prepared.PreparedPlans, filled by the node's preparing
    thread from Executive.preparations)."""

    def take(self, subtask, goal, q_now, now) -> Optional[np.ndarray]:
        """Waypoints prepared for `subtask`'s leg to `goal` from near q_now, or None."""


class RobotPort(Protocol):
    """The executive's robot (hrc_demo.episode.SimRobot, the node's RosRobot)."""

    def joint_positions(self) -> np.ndarray: ...

    def joint_velocities(self) -> Optional[np.ndarray]: ...

    def follow(self, path) -> object:
        """Start following a verified path; returns a token for the event log."""

    def hold(self) -> None: ...

    def motion_done(self) -> bool: ...

    def elapsed(self) -> float:
        """Seconds since the path being followed started."""

    def grasp(self, name) -> str:
        """The object now in the gripper, or ""."""

    def release(self) -> str: ...

    def holding(self) -> str:
        """The object in the gripper, or ""."""


@dataclass
class Poses:
    """Joint configurations of the task: per object (pre-grasp, grasp) and the drop pose above
    the bowl (higher for a taller object), and home."""
    grasp: dict                  # name -> (q_pre, q_grasp)
    carry: dict                  # name -> boxes [(center, size)] to avoid while holding it
    drop: dict                   # name -> q above the bowl, the object's bottom over the rim
    home: np.ndarray
    held: dict = None            # name -> (hang below the tcp, half width) when held, m
    targets: dict = None         # name -> the object's position (the intent model's target)


@dataclass
class Event:
    t: float
    kind: str                    # plan, replan, plan_failed, hold, started, done, abandoned, ...
    subtask: str = ""
    detail: dict = field(default_factory=dict)


class IllegalTransition(RuntimeError):
    pass


ORPHAN_TIMEOUT = 3.0     # s without a person before their untouched claims come back


def orphaned_subtasks(taken_by_person, moved_by_person, person_absent_for,
                      timeout=ORPHAN_TIMEOUT):
    """Subtasks the task sequence gave to the person that the person never picked up, once no
    person has been seen for `timeout` s (the person left mid-reach: task_node gets no more
    posteriors, so its claim would never be released). The executive does them itself, in
    the order given."""
    if person_absent_for < timeout:
        return []
    return [s for s in taken_by_person if s not in moved_by_person]


CONTESTED_TIMEOUT = 1.0  # s without a person before the contested set no longer counts


def contested_in_view(contested, person_absent_for, timeout=CONTESTED_TIMEOUT):
    """The task sequence's contested subtasks while a person was seen within `timeout` s
    (the set only moves with posteriors: once the person is gone it would stay frozen; a frame
    or two without keypoints must not lift it)."""
    return list(contested) if person_absent_for <= timeout else []


def work_order(current, finished, taken_by_person, contested, moved_by_person, person_absent_for):
    """What the executive ticks with, from the task sequence's state (TaskState, or the bench's
    TaskSequence) and what the robot side knows: (subtask, finished, contested). The one home of
    the orphan and contested rules for the executive node and hrc-bench."""
    subtask, finished = current, finished
    if finished:
        orphans = orphaned_subtasks(taken_by_person, moved_by_person, person_absent_for)
        if orphans:
            subtask, finished = orphans[0], False
    return subtask, finished, contested_in_view(contested, person_absent_for)


class Executive:
    def __init__(self, planner: PlannerPort, robot: RobotPort, poses: Poses, report=None,
                 retry_period=0.25, log=None, strict=True,
                 prepared: Optional[PreparedPort] = None):
        """`strict`: a transition missing from TRANSITIONS raises IllegalTransition (tests,
        bench); else it is logged as an "illegal_transition" event and taken (the node).
        `prepared`: plans made ahead for the approach after a claim (None: planned then)."""
        self.planner, self.robot, self.poses = planner, robot, poses
        self.prepared = prepared
        self.report = report or (lambda event, subtask: None)
        self.log = log or (lambda event: None)
        self.retry_period = float(retry_period)
        self.strict = strict
        self.state = State.IDLE
        self.leg = Leg.IDLE
        self.subtask = ""
        self.goal = None
        self.path = None
        self.obstacles = []
        self.obstacle_cause = None      # opaque tag of the obstacle set (e.g. its stamp)
        self.next_retry = -1.0
        # the newest HISTORY events and changes of state (t, source, input, target): a node
        # that runs for days keeps a bounded log (every event is published as it happens)
        self.events = deque(maxlen=HISTORY)
        self.transitions = deque(maxlen=HISTORY)
        self.closed = set()             # subtasks done or failed: never started again
        self._last_subtask = ""         # the object of the last leg (a failed grasp's back-off)
        self._now = 0.0
        # the event log's notes (not the robot's state): the trigger the next motion answers
        # ("abandon" after a task adaptation), and a reaction whose plan failed (its retry
        # completes it)
        self._pending_trigger = None
        self._unanswered = None         # (trigger, cause)

    @property
    def phase(self):
        """The leg, as the events' `phase` (and the old phase names)."""
        return self.leg

    @property
    def finished(self):
        return self.state is State.DONE

    def preparations(self, pending):
        """The plans worth making ahead, as (key, goal): while the robot heads for an object
        the person may claim (PREPARING, the approach leg), the approach of the subtask a claim
        turns the robot to (the first of `pending`, the task sequence's, in order, that it would
        start) and the wait at home (prepared.WAIT: that approach may be blocked or contested),
        or the homing (prepared.HOME) when no subtask is left; none otherwise. (The later
        subtasks are not: a claim starts the next one only, and each plan ahead costs the
        planner node one plan per turn.)"""
        if self.state not in PREPARING or self.leg is not Leg.APPROACH or not self.subtask:
            return []
        out = [(s, np.asarray(self.poses.grasp[s][0], float)) for s in pending
               if s != self.subtask and s in self.poses.grasp and s not in self.closed]
        if out:
            return out[:1] + [(ahead_keys.WAIT, self._retreat_home())]
        return [(ahead_keys.HOME, np.asarray(self.poses.home, float))]

    def claim_target(self):
        """Where the object the robot heads for is (the one a claim would be for: its obstacle
        is the ellipsoid from the wrist to it, prepared.claim_spheres), or None (no subtask, or
        the poses know no targets)."""
        t = (self.poses.targets or {}).get(self.subtask) if self.subtask else None
        return None if t is None else np.asarray(t, float)

    def _take_prepared(self, key, goal, now, claim):
        """Waypoints prepared for `key`'s motion to `goal` when the motion answers a claim
        (`claim`: the task adaptation; they were planned for its obstacle), else None."""
        if not claim or self.prepared is None:
            return None
        return self.prepared.take(key, goal, np.asarray(self.robot.joint_positions(), float), now)

    # ------------------------------------------------------------------ inputs
    def set_obstacles(self, obstacles, cause=None, now=0.0):
        """New obstacle set (list of spheres (center(3), radius)). Replans when it cuts the
        motion in progress."""
        self._now = now
        self.obstacles = list(obstacles)
        self.obstacle_cause = cause
        if self.path is not None and not self.robot.motion_done():
            if not self.planner.valid(self.path, self.robot.elapsed(), self._spheres(),
                                      self.robot.joint_positions()):
                self._plan_and_go(now, replan=True, trigger="obstacle")

    def tick(self, now, subtask, sequence_finished=False, contested=()):
        """Advance the state machine. `subtask`: what the task sequence wants done now ("" when
        nothing); `sequence_finished`: nothing is pending any more; `contested`: subtasks the
        person's reach may still be for (pass them only while a person is in view)."""
        self._now = now
        if self.subtask and subtask != self.subtask and self.leg in (Leg.APPROACH, Leg.DESCEND):
            self._abandon(now)
            if self.state is State.BACK_OFF:
                return
        if self.state in RETRYING:
            if now >= self.next_retry:
                self._plan_and_go(now, replan=self.leg is not Leg.IDLE, trigger="retry")
            return
        if self.state in FREE and subtask and subtask in self.poses.grasp \
                and subtask not in self.closed:
            holding = self.robot.holding()
            if subtask in contested and holding != subtask:
                self._wait_for_intent(now, subtask, contested)
                return
            self.subtask = subtask
            self.report("started", subtask)
            if holding == subtask:
                self._emit(now, "resumed", subtask)
                self._start(now, State.TRANSPORT, "resume")
                return
            self._emit(now, "started", subtask)
            ahead = self._take_prepared(subtask, self.poses.grasp[subtask][0], now,
                                        self._pending_trigger == "abandon")
            self._start(now, State.APPROACH, "subtask" if ahead is None else "prepared", ahead)
            return
        if self.state is State.IDLE and sequence_finished:
            self._start(now, State.HOMING, "finished", self._take_prepared(
                ahead_keys.HOME, self.poses.home, now, self._pending_trigger == "abandon"))
            return
        if self.state in (State.IDLE, State.DONE) or not self.robot.motion_done():
            return
        self._arrived(now, contested)

    # ------------------------------------------------------------------ transitions
    def _enter(self, target, on):
        source = self.state
        if not allowed(source, on, target):
            if self.strict:
                raise IllegalTransition(f"{source.value} --{on}--> {target.value} is not in "
                                        "TRANSITIONS")
            self._emit(self._now, "illegal_transition", self.subtask, source=source.value,
                       input=on, target=target.value)
        self.state = target
        self.transitions.append((self._now, source, on, target))

    def _arrived(self, now, contested):
        """The motion of the current state ended."""
        s = self.state
        if s in (State.APPROACH, State.BACK_UP, State.YIELD):
            if self.subtask in contested:
                if s is not State.YIELD:
                    self._enter(State.YIELD, "contested")
                    self._emit(now, "yield", self.subtask, contested=list(contested))
                return
            self._start(now, State.DESCEND, "settled" if s is State.YIELD else "arrived")
        elif s is State.DESCEND:
            got = self.robot.grasp(self.subtask)
            if got:
                self._emit(now, "grasped", self.subtask)
                self._start(now, State.LIFT, "grasped")
            else:
                self._emit(now, "grasp_failed", self.subtask)
                self.report("failed", self.subtask)
                self.closed.add(self.subtask)
                self.subtask = ""
                self._start(now, State.BACK_OFF, "grasp_failed")
        elif s is State.LIFT:
            self._start(now, State.TRANSPORT, "arrived")
        elif s is State.BACK_OFF:
            self._stop(State.IDLE, "arrived")
        elif s is State.TRANSPORT:
            released = self.robot.release()
            self._emit(now, "released", self.subtask, object=released)
            self.report("done", self.subtask)
            self.closed.add(self.subtask)
            self.subtask = ""
            self._stop(State.IDLE, "released")
        elif s is State.WAIT_HOME:
            self._stop(State.IDLE, "arrived")
        elif s is State.HOMING:
            self._stop(State.DONE, "arrived")
            self._emit(now, "home")

    def _stop(self, target, on):
        self._enter(target, on)
        self.leg, self.path = Leg.IDLE, None

    def _abandon(self, now):
        """The task sequence took the subtask away (the person claimed it): at once, the next
        motion logged as the task adaptation's reaction. During the descent (the fingers at
        the object the person is reaching for) the robot backs straight up first: every plan
        to the next object would start against this one's box."""
        self._emit(now, "abandoned", self.subtask)
        self.report("abandoned", self.subtask)
        was = self.leg
        self.subtask = ""
        self._pending_trigger = "abandon"
        if was is Leg.DESCEND:
            self._start(now, State.BACK_OFF, "dropped")
        else:
            self._enter(State.IDLE, "dropped")
            self.leg = Leg.IDLE          # the motion in progress, if any, goes on

    def _start(self, now, state, on, prepared=None):
        """Enter a motion state and plan its leg (a failed plan then moves on to HOLD, ESCAPE
        or WAIT_CLEAR); `prepared`: waypoints planned ahead for it."""
        if self.subtask:
            self._last_subtask = self.subtask
        self._enter(state, on)
        self.leg = LEG_OF[state]
        self.goal = np.asarray(self._goal_of(self.leg), dtype=float)
        self._plan_and_go(now, replan=False, prepared=prepared)

    # ------------------------------------------------------------------ internals
    def _ignore(self):
        """Objects the planner must not treat as obstacles: the one being grasped/carried."""
        return [self.subtask] if self.subtask else []

    def _spheres(self):
        """The person's spheres as the planner must see them: while an object hangs below the
        tcp (LIFT, TRANSPORT), copies raised by half and all of its hang, grown by its half
        width plus a quarter of the hang (the gaps between copies), so that the gripper
        staying clear of them keeps the held object clear of the person."""
        if self.leg not in (Leg.LIFT, Leg.TRANSPORT) or not self.subtask or not self.obstacles:
            return self.obstacles
        hang, half_width = self.poses.held[self.subtask]
        out = list(self.obstacles)
        for c, r in self.obstacles:
            for f in (0.5, 1.0):
                out.append((np.asarray(c, float) + [0.0, 0.0, f * hang],
                            float(r) + half_width + hang / 4))
        return out

    def _leg_state(self):
        """The motion state of the current leg (a retried leg that planned goes on there)."""
        if self.leg is Leg.LIFT and not self.subtask:
            return State.BACK_OFF
        return {Leg.APPROACH: State.APPROACH, Leg.DESCEND: State.DESCEND, Leg.LIFT: State.LIFT,
                Leg.TRANSPORT: State.TRANSPORT, Leg.HOME: State.HOMING,
                Leg.WAIT: State.WAIT_HOME, Leg.IDLE: State.IDLE}[self.leg]

    def _goal_of(self, leg):
        if leg is Leg.APPROACH:
            return self.poses.grasp[self.subtask][0]
        if leg is Leg.DESCEND:
            return self.poses.grasp[self.subtask][1]
        if leg is Leg.LIFT:                        # without a subtask: the last one's pre-grasp
            return self.poses.grasp[self.subtask or self._last_subtask][0]
        if leg is Leg.TRANSPORT:
            return self.poses.drop[self.subtask]
        if leg is Leg.WAIT:
            return self._retreat_home()
        return self.poses.home

    def _plan_and_go(self, now, replan, trigger="phase", prepared=None):
        """Plan the leg from where the robot is and follow the plan; on failure see
        _plan_failed. `trigger`: phase (a new leg), obstacle (a cut), retry; `prepared`:
        waypoints planned ahead, offered to the planner (which verifies them from the start:
        only a plan it verified is followed)."""
        on = "cut" if trigger == "obstacle" else "retry_ok"   # the input, when the state changes
        if trigger == "phase" and self._pending_trigger is not None:
            trigger, replan = self._pending_trigger, True
        self._pending_trigger = None
        cause = self.obstacle_cause if trigger == "obstacle" else None
        if trigger == "retry" and self._unanswered is not None:
            trigger, cause = self._unanswered      # a retry that succeeds completes that reaction
        elif trigger in ("obstacle", "abandon"):
            self._unanswered = None
        start = self.robot.joint_positions()
        warm = None                                # a replan warm-starts from the rest of its motion
        if trigger == "obstacle" and self.path is not None:
            k = int(np.searchsorted(self.path.times, self.robot.elapsed(), side="right"))
            rest = self.path.positions[max(k - 1, 0):]
            warm = np.vstack([start, rest[1:]]) if len(rest) > 1 else None
        ignore = self._ignore() or ([self._last_subtask] if self.leg is Leg.LIFT else [])
        boxes = self.poses.carry.get(self.subtask, []) \
            if self.leg in (Leg.LIFT, Leg.TRANSPORT) else []
        plan = self.planner.plan(start, self.goal, self._spheres(), ignore, boxes, warm,
                                 prepared=prepared)
        if not plan.success:
            self._plan_failed(now, plan, trigger, cause, start)
            return False
        self._unanswered = None
        if self.state in RETRYING:
            self._enter(self._leg_state(), on)
        elif self.state is State.BACK_UP and on == "cut":
            self._enter(State.APPROACH, on)
        elif on == "cut":
            self._enter(self.state, on)
        # retreats from the person: the back-off of an abandoned reach, the wait at home after
        # an adaptation, and an escape plan
        retreat = (trigger == "abandon" and self.leg in (Leg.LIFT, Leg.WAIT)) or plan.escape
        self.path = self._keep_speed(plan.path, retreat) if replan else plan.path
        token = self.robot.follow(self.path)
        self._emit(now, "replan" if replan else "plan", self.subtask, phase=self.leg.value,
                   planning_time=plan.planning_time, min_clearance=plan.min_clearance,
                   trigger=trigger, note=plan.reason, cause=cause, token=token,
                   prepared=prepared is not None)
        return True

    def _plan_failed(self, now, plan, trigger, cause, start):
        """No verified plan for the leg. First failure of the leg, or one caused by a new
        obstacle: back up (a cut descent), else escape (inside the person's obstacle), else go
        home to wait (the adaptation's next approach), else hold; the leg is retried every
        retry_period. A later retry that fails changes nothing."""
        if trigger in ("obstacle", "abandon"):
            self._unanswered = (trigger, cause)
        first = self.state not in RETRYING
        self.next_retry = now + self.retry_period
        self._emit(now, "plan_failed", self.subtask, phase=self.leg.value, reason=plan.reason,
                   code=plan.code.name, planning_time=plan.planning_time)
        if self.leg is Leg.DESCEND and trigger == "obstacle" and \
                self._back_up(now, start, cause, plan.reason):
            return
        if not (first or trigger == "obstacle"):
            return
        wait = self.leg is Leg.APPROACH and (trigger == "abandon" or self.state is State.WAIT_CLEAR)
        if self._escape(now, start):
            return
        if wait and self._wait_clear(now, start, trigger, cause, plan.reason):
            return
        self._enter(State.HOLD, "plan_failed")
        self.robot.hold()

    def _wait_for_intent(self, now, subtask, contested):
        """The next subtask's object is contested (the person's reach may be for it, typically
        a claim just given back while the posterior swings between two objects): rather than
        set off toward the person's hand, the robot goes home (at the retreat pace after an
        adaptation, the motion in progress kept at its speed) and waits there until the intent
        settles."""
        if self.state is State.WAIT_HOME and self.robot.motion_done():
            self._stop(State.IDLE, "arrived")      # arrived: wait here
        if self.state in (State.WAIT_HOME, State.HOMING) or np.abs(
                np.asarray(self.robot.joint_positions(), float) - self._retreat_home()).max() < 0.05:
            return                                 # on the way home already, or there
        self._emit(now, "yield", subtask, contested=list(contested), at="home")
        self._enter(State.WAIT_HOME, "contested")
        self.leg = Leg.WAIT
        self.goal = self._retreat_home()
        self._plan_and_go(now, replan=True, prepared=self._take_prepared(
            ahead_keys.WAIT, self.goal, now, self._pending_trigger == "abandon"))

    def _back_up(self, now, start, cause, why):
        """The person's obstacle now encloses the grasp the robot is descending to (the hand is
        heading for that object): holding still there, the fingers at the object, would wait
        for the hand. Back straight up to the pre-grasp at the retreat pace (the object left out
        of the world: the fingers may be around it); from there as after an approach."""
        goal = np.asarray(self.poses.grasp[self.subtask][0], float)
        plan = self.planner.plan(start, goal, self.obstacles, [self.subtask], [], None)
        if not plan.success:
            return False
        self._enter(State.BACK_UP, "plan_failed")
        self.leg, self.goal = Leg.APPROACH, goal
        self._follow_retreat(now, plan, "obstacle", cause, f"backing up to the pre-grasp: {why}")
        return True

    def _follow_retreat(self, now, plan, trigger, cause, note, prepared=False):
        """Send a verified retreat (at the retreat pace, the arm's speed kept) and log it as the
        replan that reacts to `cause` (`prepared`: waypoints prepared ahead were offered)."""
        self._unanswered = None
        self.path = self._keep_speed(plan.path, retreat=True)
        token = self.robot.follow(self.path)
        self._emit(now, "replan", self.subtask, phase=self.leg.value,
                   planning_time=plan.planning_time, min_clearance=plan.min_clearance,
                   trigger=trigger, note=note, cause=cause, token=token, prepared=prepared)

    def _retreat_home(self):
        """Home as the goal of a retreat: the tool's roll (wrist_3) left where it is. Home's own
        roll is up to 2.3 rad from a grasp's, and that one joint set the pace of the whole
        motion (timed by its slowest joint): the gripper barely left the object in the first
        0.3 s. A top-down gripper's roll does not matter for clearance."""
        home = np.array(self.poses.home, float)
        home[5] = float(np.asarray(self.robot.joint_positions(), float)[5])
        return home

    def _wait_clear(self, now, start, trigger, cause, why):
        """The task adaptation's next subtask is blocked (typically its pre-grasp inside the
        person's obstacle, the objects 30 cm apart): rather than hold where the robot was
        heading for the object the person took, it goes at once to home along a verified path;
        retries for the blocked goal go on and a successful one replaces the wait. The wait is
        the reaction: it is logged as the replan with the adaptation's cause, the later retry
        is not."""
        goal = self._retreat_home()
        ahead = self._take_prepared(ahead_keys.WAIT, goal, now, trigger == "abandon")
        plan = self.planner.plan_now(start, goal, self._spheres(), [], [], None, prepared=ahead)
        if not plan.success:
            return False
        self._enter(State.WAIT_CLEAR, "plan_failed")
        how = f" ({plan.reason})" if plan.reason in ("prepared", "straight line") else ""
        self._follow_retreat(now, plan, trigger, cause, f"waiting at home{how}: {why}",
                             prepared=ahead is not None)
        return True

    def _escape(self, now, start):
        """After a failed plan, holding still inside the person's obstacle would let the
        person's arm run into the robot: when the robot is inside some of its spheres, it backs
        off toward home along a path verified against all the other spheres (retries go on; a
        successful one replaces the escape)."""
        plan = self.planner.escape(start, self._retreat_home(), self._spheres())
        if plan is None or not plan.success:
            return False
        self._enter(State.ESCAPE, "plan_failed")
        self.path = self._keep_speed(plan.path, retreat=True)
        token = self.robot.follow(self.path)
        self._emit(now, "escape", self.subtask, phase=self.leg.value, note=plan.reason,
                   planning_time=plan.planning_time, token=token)
        return True

    def _keep_speed(self, path, retreat=False):
        """A motion that replaces another while the arm moves starts at the arm's current
        velocity (the planner port re-times the same verified waypoints): timed from rest it
        would brake the arm to a stop where the person's obstacle appeared. A retreat (backing
        off from the person) is timed at the port's faster retreat limits."""
        if retreat:
            path = self.planner.retreat(path)
        dq = self.robot.joint_velocities()
        if dq is None:
            return path
        return self.planner.retime(path, np.asarray(dq, float), retreat=retreat)

    def _emit(self, now, kind, subtask="", **detail):
        detail.setdefault("state", self.state.value)
        ev = Event(now, kind, subtask, detail)
        self.events.append(ev)
        self.log(ev)
