"""The robot executive: pick each subtask's object and drop it in the bowl, safely.

A plain state machine, no ROS: the node (nodes/executive) and the in-process benchmark
(hrc_demo.bench) drive the same class through three small ports:

- planner: plan(start, goal, obstacles, ignore, boxes, warm_start) -> Plan, and valid(path, t_from,
  obstacles) -> bool (is the rest of a path still collision-free?). Only plans the planner verified
  (Plan.success) are ever sent to the robot: the executive never moves along an unchecked path.
- robot: joint_positions(), follow(path) -> token, hold(), motion_done(), elapsed(),
  grasp(name) -> name or "", release() -> name or "", optionally holding() -> name or "" (a
  restarted executive whose gripper holds the subtask's object carries it on to the bowl).
- the task sequence: tick() is given the subtask to work on (from task_node's TaskState or the
  benchmark's adapter) and reports progress through the `report(event, subtask)` callback:
  "started", "done", "abandoned" (the person took it), "failed" (it could not be grasped).

Each subtask is APPROACH (to the pre-grasp above the object) -> DESCEND -> GRASP -> LIFT (back to the
pre-grasp) -> TRANSPORT (above the bowl) -> RELEASE. While the object is held, the planner gets
boxes that keep it clear of the other objects (poses.carried_object_boxes). While a motion runs, every new obstacle set is checked
against the rest of the motion; when it cuts it, the executive replans from where the robot is to
the same goal, and the replan starts at the arm's current velocity (the planner port's `retime`
of the same verified waypoints; timed from rest, each replan braked the arm to a stop inside the
person's reach, see hrc_demo.retiming). When planning fails the robot holds its position and retries every
`retry_period` seconds (planner failures are logged as events, never followed); if it is then
inside the person's obstacle it backs off toward home instead of holding (a path verified
against every sphere it is not already inside, see hrc_demo.planning: escape). When the
subtask being approached is taken by the person, the executive abandons it at once and moves on
(paper, panels 1c and 2a); abandoned during the descent (the fingers at the object the person
is reaching for), it first backs straight up to that object's pre-grasp, since every plan to the
next object would start against the object's box and fail. When the plan for that next object
fails (its pre-grasp inside the person's obstacle: the objects are 30 cm apart), the robot goes
to home at once along a verified path instead of holding where it was heading (`_wait_clear`,
the planner port's optional `plan_now`: no service round trip) and retries the blocked goal.
Once the object is in the gripper the subtask is finished anyway. While the person's reach
may still be for the subtask's object (the task sequence's `contested`: intent not settled),
the robot waits at the pre-grasp rather than descend (a reach committed to on an unsettled
posterior is how a robot ends up doing what the person does), and a contested next subtask is
awaited at home (WAIT). A descent whose grasp a new obstacle encloses backs up to the pre-grasp
at once. Every retreat from the person (that back-up, the lift of an abandoned descent, an
escape, the wait at home) runs at the planner port's faster retreat limits.
"""
from dataclasses import dataclass, field

import numpy as np

APPROACH, DESCEND, GRASP, LIFT, TRANSPORT, LOWER, RELEASE, HOME, IDLE, WAIT = (
    "approach", "descend", "grasp", "lift", "transport", "lower", "release", "home", "idle",
    "wait")


@dataclass
class Plan:
    success: bool
    path: object = None          # hrc_sim.trajectory.JointPath when success
    reason: str = ""
    planning_time: float = 0.0   # s
    min_clearance: float = float("nan")


@dataclass
class Poses:
    """Joint configurations of the task: per object (pre-grasp, grasp) and the drop pose above
    the bowl (higher for a taller object), and home."""
    grasp: dict                  # name -> (q_pre, q_grasp)
    carry: dict                  # name -> boxes [(center, size)] to avoid while holding it
    drop: dict                   # name -> q above the bowl, the object's bottom over the rim
    home: np.ndarray
    held: dict = None            # name -> (hang below the tcp, half width) when held, m


@dataclass
class Event:
    t: float
    kind: str                    # plan, replan, plan_failed, hold, started, done, abandoned, ...
    subtask: str = ""
    detail: dict = field(default_factory=dict)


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


class Executive:
    def __init__(self, planner, robot, poses: Poses, report=None, retry_period=0.25,
                 log=None):
        self.planner, self.robot, self.poses = planner, robot, poses
        self.report = report or (lambda event, subtask: None)
        self.log = log or (lambda event: None)
        self.retry_period = float(retry_period)
        self.subtask = ""
        self.phase = IDLE
        self.goal = None
        self.path = None
        self.obstacles = []
        self.obstacle_cause = None      # opaque tag of the obstacle set (e.g. its stamp)
        self.next_retry = -1.0
        self.holding_for_failure = False
        self._waiting = False           # on the way to the waiting pose, the goal blocked
        self._yielding = False          # at a pre-grasp, the person's reach maybe for it
        self.events = []
        self.finished = False
        self._last_subtask = ""
        self._next_trigger = "phase"
        self._failed = None             # (trigger, cause) of a reaction whose plan failed
        self.closed = set()             # subtasks done or failed: never started again

    # ------------------------------------------------------------------ inputs
    def set_obstacles(self, obstacles, cause=None, now=0.0):
        """New obstacle set (list of spheres (center(3), radius)). Replans when it cuts the
        motion in progress."""
        self.obstacles = list(obstacles)
        self.obstacle_cause = cause
        if self.path is not None and not self.robot.motion_done():
            if not self.planner.valid(self.path, self.robot.elapsed(), self._spheres(),
                                      self.robot.joint_positions()):
                self._plan_and_go(now, replan=True, trigger="obstacle")

    def tick(self, now, subtask, sequence_finished=False, contested=()):
        """Advance the state machine. `subtask`: what the task sequence wants done now ("" when
        nothing); `sequence_finished`: nothing is pending any more; `contested`: subtasks the
        person's reach may still be for (the task sequence's `contested`, to pass only while a
        person is in view): the robot does not set off for one (it waits at home, WAIT) nor
        start grasping one (it waits at the pre-grasp) until the intent settles (the person
        claims it, or it leaves the set)."""
        holding_object = self.phase in (LIFT, TRANSPORT, LOWER, RELEASE)
        if self.subtask and subtask != self.subtask and not holding_object \
                and self.phase not in (IDLE, HOME):
            # also while holding after a planner failure: the subtask is gone, so is the retry
            self._emit(now, "abandoned", self.subtask)
            self.report("abandoned", self.subtask)
            was = self.phase
            self.subtask, self.phase = "", IDLE
            self.holding_for_failure = self._waiting = self._yielding = False
            self._next_trigger = "abandon"        # the next motion is the task adaptation's
            if was == DESCEND:
                # the fingers are at the object the person is reaching for: every plan to the
                # next object would start against its box (and fail, the robot holding there
                # while the hand arrives), so back straight up to its pre-grasp first
                self._start_phase(now, LIFT)
                return
        if self.holding_for_failure:
            if now >= self.next_retry:
                self._plan_and_go(now, replan=self.phase not in (IDLE,), trigger="retry")
            return
        if self.phase in (IDLE, HOME, WAIT) and subtask and subtask in self.poses.grasp \
                and subtask not in self.closed:
            holding = getattr(self.robot, "holding", lambda: "")()
            if subtask in contested and holding != subtask:
                self._wait_for_intent(now, subtask, contested)
                return
            self.subtask = subtask
            self.report("started", subtask)
            if holding == subtask:
                # a restarted executive whose gripper already holds the object: carry it on
                self._emit(now, "resumed", subtask)
                self._last_subtask = subtask
                self._start_phase(now, TRANSPORT)
                return
            self._emit(now, "started", subtask)
            self._start_phase(now, APPROACH)
            return
        if self.phase == IDLE and sequence_finished and not self.finished:
            self._start_phase(now, HOME)
            return
        if self.phase == IDLE or not self.robot.motion_done():
            return
        # the current motion has ended
        if self.phase == APPROACH:
            if self.subtask in contested:
                if not self._yielding:
                    self._yielding = True
                    self._emit(now, "yield", self.subtask, contested=list(contested))
                return
            self._yielding = False
            self._start_phase(now, DESCEND)
        elif self.phase == DESCEND:
            got = self.robot.grasp(self.subtask)
            if got:
                self._emit(now, "grasped", self.subtask)
                self._start_phase(now, LIFT)
            else:
                self._emit(now, "grasp_failed", self.subtask)
                self.report("failed", self.subtask)
                self.closed.add(self.subtask)
                self.subtask = ""
                self._start_phase(now, LIFT)      # back up to the pre-grasp, then idle
        elif self.phase == LIFT:
            if self.subtask:
                self._start_phase(now, TRANSPORT)
            else:
                self.phase, self.path = IDLE, None
        elif self.phase == TRANSPORT:
            released = self.robot.release()
            self._emit(now, "released", self.subtask, object=released)
            self.report("done", self.subtask)
            self.closed.add(self.subtask)
            self.subtask, self.phase, self.path = "", IDLE, None
        elif self.phase == WAIT:
            self.phase, self.path = IDLE, None
        elif self.phase == HOME:
            self.finished = True
            self.phase, self.path = IDLE, None
            self._emit(now, "home")

    # ------------------------------------------------------------------ internals
    def _ignore(self):
        """Objects the planner must not treat as obstacles: the one being grasped/carried."""
        return [self.subtask] if self.subtask else []

    def _spheres(self):
        """The person's spheres as the planner must see them: while an object hangs below the
        tcp (LIFT, TRANSPORT), copies raised by half and all of its hang, grown by its half
        width plus a quarter of the hang (the gaps between copies), so that the gripper
        staying clear of them keeps the held object clear of the person."""
        if self.phase not in (LIFT, TRANSPORT) or not self.subtask or not self.obstacles:
            return self.obstacles
        hang, half_width = self.poses.held[self.subtask]
        out = list(self.obstacles)
        for c, r in self.obstacles:
            for f in (0.5, 1.0):
                out.append((np.asarray(c, float) + [0.0, 0.0, f * hang],
                            float(r) + half_width + hang / 4))
        return out

    def _goal_of(self, phase):
        if phase == APPROACH:
            return self.poses.grasp[self.subtask][0]
        if phase == DESCEND:
            return self.poses.grasp[self.subtask][1]
        if phase == LIFT:
            if not self.subtask:                   # failed grasp: back to the pre-grasp
                return self.poses.grasp[self._last_subtask][0]
            return self.poses.grasp[self.subtask][0]
        if phase == TRANSPORT:
            return self.poses.drop[self.subtask]
        return self.poses.home

    def _start_phase(self, now, phase):
        if self.subtask:
            self._last_subtask = self.subtask
        self.phase = phase
        self.goal = np.asarray(self._goal_of(phase), dtype=float)
        self._plan_and_go(now, replan=False)

    def _plan_and_go(self, now, replan, trigger="phase"):
        if trigger == "phase" and self._next_trigger != "phase":
            trigger, replan = self._next_trigger, True
        self._next_trigger = "phase"
        cause = self.obstacle_cause if trigger == "obstacle" else None
        if trigger == "retry" and self._failed is not None:
            # a retry that succeeds completes the reaction the failed attempt started
            trigger, cause = self._failed
        elif trigger in ("obstacle", "abandon"):
            self._failed = None
        start = self.robot.joint_positions()
        # a replan warm-starts from the rest of the motion it repairs
        warm = None
        if trigger == "obstacle" and self.path is not None:
            k = int(np.searchsorted(self.path.times, self.robot.elapsed(), side="right"))
            rest = self.path.positions[max(k - 1, 0):]
            warm = np.vstack([start, rest[1:]]) if len(rest) > 1 else None
        ignore = self._ignore() or ([self._last_subtask] if self.phase == LIFT else [])
        boxes = self.poses.carry.get(self.subtask, []) if self.phase in (LIFT, TRANSPORT) else []
        plan = self.planner.plan(start, self.goal, self._spheres(), ignore, boxes, warm)
        if not plan.success:
            if trigger in ("obstacle", "abandon"):
                self._failed = (trigger, cause)
            first = not self.holding_for_failure
            self.holding_for_failure = True
            self.next_retry = now + self.retry_period
            self._emit(now, "plan_failed", self.subtask, phase=self.phase, reason=plan.reason,
                       planning_time=plan.planning_time)
            # a new obstacle that cuts a wait (or escape) in progress must not leave the arm on
            # the cut path: wait, escape or hold again
            if self.phase == DESCEND and trigger == "obstacle" and \
                    self._back_up(now, start, cause, plan.reason):
                return False
            if first or trigger == "obstacle":
                wait = self.phase == APPROACH and (trigger == "abandon" or self._waiting)
                if not self._escape(now, start) and not (
                        wait and self._wait_clear(now, start, trigger, cause, plan.reason)):
                    self.robot.hold()
            return False
        self.holding_for_failure = False
        self._waiting = False
        self._failed = None
        # retreats from the person: the lift that backs off an abandoned reach, and a plan that
        # starts inside the person's obstacle (the port's escape, Plan.reason "escape: ...")
        retreat = (trigger == "abandon" and self.phase in (LIFT, WAIT)) or \
            plan.reason.startswith("escape")
        path = self._keep_speed(plan.path, retreat) if replan else plan.path
        self.path = path
        token = self.robot.follow(path)
        self._emit(now, "replan" if replan else "plan", self.subtask, phase=self.phase,
                   planning_time=plan.planning_time, min_clearance=plan.min_clearance,
                   trigger=trigger, note=plan.reason,
                   cause=cause, token=token)

        return True

    def _wait_for_intent(self, now, subtask, contested):
        """The next subtask's object is contested (the person's reach may be for it, typically
        a claim just given back while the posterior swings between two objects): rather than
        set off toward the person's hand, the robot goes home (at the retreat pace, the motion
        in progress kept at its speed) and waits there until the intent settles."""
        if self.phase == WAIT and self.robot.motion_done():
            self.phase, self.path = IDLE, None     # arrived: wait here
        home = self._retreat_home()
        if self.phase in (WAIT, HOME) or \
                np.abs(np.asarray(self.robot.joint_positions(), float) - home).max() < 0.05:
            return                                 # on the way home already, or there
        self._emit(now, "yield", subtask, contested=list(contested), at="home")
        self.phase, self.goal = WAIT, home
        self._plan_and_go(now, replan=True)

    def _back_up(self, now, start, cause, why):
        """The person's obstacle now encloses the grasp the robot is descending to (the hand is
        heading for that object): holding still there, the fingers at the object, would wait
        for the hand. Back straight up to the pre-grasp at the retreat pace (the object left out
        of the world: the fingers may be around it); from there the normal flow goes on (the
        descent again once the intent allows it and its plan succeeds, or the next subtask)."""
        self.phase = APPROACH
        self.goal = np.asarray(self.poses.grasp[self.subtask][0], float)
        plan = self.planner.plan(start, self.goal, self._spheres(), [self.subtask], [], None)
        if not plan.success:
            self.phase, self.goal = DESCEND, np.asarray(self.poses.grasp[self.subtask][1], float)
            return False
        self.holding_for_failure = False
        self._follow_retreat(now, plan, "obstacle", cause, f"backing up to the pre-grasp: {why}")
        return True

    def _follow_retreat(self, now, plan, trigger, cause, note):
        """Send a verified retreat (at the retreat pace, the arm's speed kept) and log it as the
        replan that reacts to `cause`."""
        self._failed = None
        self.path = self._keep_speed(plan.path, retreat=True)
        token = self.robot.follow(self.path)
        self._emit(now, "replan", self.subtask, phase=self.phase,
                   planning_time=plan.planning_time, min_clearance=plan.min_clearance,
                   trigger=trigger, note=note, cause=cause, token=token)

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
        heading for the object the person took, it goes at once to the waiting pose (home)
        along a verified path; retries for the blocked goal go on and a successful one replaces
        the wait. The wait is the reaction: it is logged as the replan with the adaptation's
        cause, the later retry is not."""
        plan_now = getattr(self.planner, "plan_now", self.planner.plan)   # optional port
        plan = plan_now(start, self._retreat_home(), self._spheres(), [], [], None)
        if not plan.success:
            return False
        self._waiting = True
        self._follow_retreat(now, plan, trigger, cause, f"waiting at home: {why}")
        return True

    def _escape(self, now, start):
        """After a failed plan, holding still inside the person's obstacle would let the
        person's arm run into the robot: when the robot is inside some of its spheres, it backs
        off toward home along a path verified against all the other spheres (retries go on; a
        successful one replaces the escape)."""
        esc = getattr(self.planner, "escape", None)
        plan = esc(start, self._retreat_home(), self._spheres()) if esc else None
        if plan is None or not plan.success:
            return False
        self.path = self._keep_speed(plan.path, retreat=True)
        token = self.robot.follow(self.path)
        self._emit(now, "escape", self.subtask, phase=self.phase, note=plan.reason,
                   planning_time=plan.planning_time, token=token)
        return True

    def _keep_speed(self, path, retreat=False):
        """A motion that replaces another while the arm moves starts at the arm's current
        velocity (the planner port re-times the same verified waypoints): timed from rest it
        would brake the arm to a stop where the person's obstacle appeared. A retreat (backing
        off from the person) is timed at the port's faster retreat limits (optional port
        methods `retreat`, `retime(..., retreat=True)`)."""
        hurry = getattr(self.planner, "retreat", None) if retreat else None
        if hurry is not None:
            path = hurry(path)
        retime = getattr(self.planner, "retime", None)
        velocities = getattr(self.robot, "joint_velocities", None)
        if retime is None or velocities is None:
            return path
        dq = velocities()
        if dq is None:
            return path
        dq = np.asarray(dq, float)
        return retime(path, dq, retreat=True) if hurry is not None else retime(path, dq)

    def _emit(self, now, kind, subtask="", **detail):
        ev = Event(now, kind, subtask, detail)
        self.events.append(ev)
        self.log(ev)
