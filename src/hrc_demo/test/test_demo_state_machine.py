"""The executive's state machine driven with fake ports (no simulator, no planner): every row
of TRANSITIONS is driven by the inputs it names, and what the robot is told in each is
checked (nothing unverified followed, hold on a failure, retreats at the retreat pace)."""
from dataclasses import dataclass, field

import numpy as np
import pytest

from chomp_lite.failures import PlanFailure
from hrc_demo import prepared as prep
from hrc_demo.executive import (TRANSITIONS, Executive, IllegalTransition, Leg, Plan, Poses,
                                State, transition_table)

S = State
HOME = np.zeros(6)
AWAY = np.full(6, 0.5)                  # far from home
POSES = Poses(grasp={"milk": (np.full(6, 1.0), np.full(6, 1.1)),
                     "banana": (np.full(6, 2.0), np.full(6, 2.1))},
              carry={"milk": [], "banana": []},
              drop={"milk": np.full(6, 3.0), "banana": np.full(6, 3.1)},
              home=HOME, held={"milk": (0.1, 0.05), "banana": (0.05, 0.03)})
PRE, GRASP = POSES.grasp["milk"]
SPHERES = [((0.5, 0.0, 0.3), 0.1)]


@dataclass
class FakePath:
    positions: np.ndarray
    times: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0]))
    duration: float = 1.0
    retreat: bool = False


def goal_is(q):
    return lambda goal: np.allclose(goal[:5], np.asarray(q)[:5])


class FakePlanner:
    """Plans a two-point path unless `fails(goal)`; `valid` answers `valid_answer`; `escape`
    returns `escape_plan` (None: the start is inside no sphere)."""

    def __init__(self):
        self.fails = lambda goal: False
        self.now_fails = None               # plan_now's rule (default: as plan)
        self.valid_answer = True
        self.escape_plan = None
        self.calls = []
        self.warm = []                      # plan's `prepared` per call
        self.now_warm = []                  # plan_now's

    def _plan(self, start, goal, fails):
        self.calls.append(np.asarray(goal, float))
        if fails(np.asarray(goal, float)):
            return Plan(False, reason="goal in collision", code=PlanFailure.GOAL_IN_COLLISION_PERSON)
        return Plan(True, FakePath(np.vstack([start, goal])), "ok")

    def plan(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        self.warm.append(prepared)
        return self._plan(start, goal, self.fails)

    def plan_now(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        self.now_warm.append(prepared)
        return self._plan(start, goal, self.now_fails or self.fails)

    def valid(self, path, t_from, spheres, q_now=None):
        return self.valid_answer

    def escape(self, start, goal, spheres):
        return self.escape_plan

    def retreat(self, path):
        return FakePath(path.positions, retreat=True)

    def retime(self, path, dq_now, retreat=False):
        return path


class FakeRobot:
    """Moves when told to `arrive`; `grasp_ok` decides the grasp; `held` the gripper."""

    def __init__(self):
        self.q = HOME.copy()
        self.moving = False
        self.followed, self.holds = [], 0
        self.grasp_ok, self.held = True, ""

    def arrive(self):
        if self.followed:
            self.q = np.array(self.followed[-1].positions[-1], float)
        self.moving = False

    def joint_positions(self):
        return self.q.copy()

    def joint_velocities(self):
        return np.zeros(6)

    def follow(self, path):
        self.followed.append(path)
        self.moving = True
        return len(self.followed)

    def hold(self):
        self.holds += 1
        self.moving = False

    def motion_done(self):
        return not self.moving

    def elapsed(self):
        return 0.0

    def grasp(self, name):
        self.held = name if self.grasp_ok else ""
        return self.held

    def release(self):
        got, self.held = self.held, ""
        return got

    def holding(self):
        return self.held


class Rig:
    """An executive on fake ports with a clock; `tick`/`cut` feed it inputs."""

    def __init__(self):
        self.planner, self.robot = FakePlanner(), FakeRobot()
        self.reports = []
        self.exe = Executive(self.planner, self.robot, POSES, retry_period=0.25,
                             report=lambda ev, s: self.reports.append((ev, s)))
        self.t = 0.0

    @property
    def state(self):
        return self.exe.state

    def tick(self, subtask="milk", finished=False, contested=(), dt=0.02):
        self.t += dt
        self.exe.tick(self.t, subtask, finished, list(contested))

    def arrive(self, subtask="milk", **kw):
        self.robot.arrive()
        self.tick(subtask, **kw)

    def cut(self, spheres=SPHERES):
        self.planner.valid_answer = False
        self.exe.set_obstacles(spheres, cause=self.t, now=self.t)
        self.planner.valid_answer = True

    def retry(self, subtask="milk", **kw):
        self.tick(subtask, dt=0.3, **kw)

    def did(self, source, on, target):
        return (source, on, target) in {(s, o, t) for _, s, o, t in self.exe.transitions}

    def kinds(self):
        return [e.kind for e in self.exe.events]


# ---------------------------------------------------------------- getting into each state
def in_state(state, leg_state=None):
    """A rig whose executive is in `state`, reached by inputs only. For HOLD and ESCAPE,
    `leg_state` is the motion state whose leg failed (default APPROACH)."""
    r = Rig()
    if state is S.IDLE:
        return r
    if state is S.APPROACH:
        r.tick()
    elif state is S.DESCEND:
        r.tick(); r.arrive()
    elif state is S.LIFT:
        r.tick(); r.arrive(); r.arrive()
    elif state is S.TRANSPORT:
        r.tick(); r.arrive(); r.arrive(); r.arrive()
    elif state is S.YIELD:
        r.tick(); r.arrive(contested=["milk"])
    elif state is S.BACK_OFF:                    # the grasp found nothing
        r.robot.grasp_ok = False
        r.tick(); r.arrive(); r.arrive("")
    elif state is S.BACK_UP:                     # a cut of the descent, the grasp blocked
        r.tick(); r.arrive()
        r.planner.fails = goal_is(GRASP)
        r.cut()
        r.planner.fails = lambda g: False
    elif state is S.HOMING:
        r.robot.q = AWAY.copy()
        r.tick("", finished=True)
    elif state is S.DONE:
        r.tick("", finished=True); r.arrive("", finished=True)
    elif state is S.WAIT_HOME:
        r.robot.q = AWAY.copy()
        r.tick("milk", contested=["milk"])
    elif state is S.WAIT_CLEAR:                  # the adaptation's next approach blocked
        r.tick()
        r.planner.fails = goal_is(POSES.grasp["banana"][0])
        r.planner.now_fails = lambda g: False
        r.tick("banana")
    elif state in (S.HOLD, S.ESCAPE):
        r = in_state(leg_state or S.APPROACH)
        if leg_state is S.IDLE:                  # an abandoned motion still going on
            r.tick(); r.tick("")
        r.planner.fails = lambda g: True
        if state is S.ESCAPE:
            r.planner.escape_plan = Plan(True, FakePath(np.vstack([r.robot.q, HOME])),
                                         "escape: 1 sphere", escape=True)
        r.robot.moving = True
        r.cut()
        r.planner.escape_plan = None
    assert r.state is state, (r.state, state)
    return r


SUBTASK_OF = {S.IDLE: "", S.HOMING: "", S.WAIT_HOME: "", S.BACK_OFF: ""}


def subtask_for(leg_state):
    return SUBTASK_OF.get(leg_state, "milk")


# ---------------------------------------------------------------- the rows, by input
@pytest.mark.parametrize("source", [S.IDLE, S.DONE, S.HOMING, S.WAIT_HOME])
def test_a_free_robot_starts_the_subtask(source):
    r = in_state(source)
    r.tick("banana")
    assert r.did(source, "subtask", S.APPROACH) and r.state is S.APPROACH
    assert np.allclose(r.robot.followed[-1].positions[-1], POSES.grasp["banana"][0])
    assert ("started", "banana") in r.reports


@pytest.mark.parametrize("source", [S.IDLE, S.DONE, S.HOMING, S.WAIT_HOME])
def test_a_free_robot_holding_the_object_carries_it_on(source):
    r = in_state(source)
    r.robot.held = "banana"
    r.tick("banana")
    assert r.did(source, "resume", S.TRANSPORT) and "resumed" in r.kinds()
    assert np.allclose(r.robot.followed[-1].positions[-1], POSES.drop["banana"])


@pytest.mark.parametrize("source", [S.IDLE, S.DONE])
def test_a_contested_subtask_is_awaited_at_home(source):
    r = in_state(source)
    r.robot.q = AWAY.copy()
    r.tick("milk", contested=["milk"])
    assert r.did(source, "contested", S.WAIT_HOME) and r.exe.subtask == ""
    assert np.allclose(r.robot.followed[-1].positions[-1][:5], HOME[:5])
    r.arrive("milk", contested=["milk"])
    assert r.did(S.WAIT_HOME, "arrived", S.IDLE) and r.state is S.IDLE
    n = len(r.robot.followed)
    r.tick("milk", contested=["milk"])             # at home: it stays, nothing sent
    assert r.state is S.IDLE and len(r.robot.followed) == n
    r.tick("milk")                                 # settled: the milk goes on
    assert r.state is S.APPROACH


def test_at_home_a_contested_subtask_sends_nothing():
    r = in_state(S.IDLE)
    r.tick("milk", contested=["milk"])
    assert r.state is S.IDLE and r.robot.followed == [] and not r.exe.events


def test_the_finished_sequence_goes_home_then_done():
    r = in_state(S.IDLE)
    r.robot.q = AWAY.copy()
    r.tick("", finished=True)
    assert r.did(S.IDLE, "finished", S.HOMING) and not r.exe.finished
    r.arrive("", finished=True)
    assert r.did(S.HOMING, "arrived", S.DONE) and r.exe.finished and "home" in r.kinds()
    r.tick("", finished=True)
    assert r.state is S.DONE


def test_a_subtask_from_approach_to_delivery():
    r = in_state(S.APPROACH)
    r.arrive()
    assert r.did(S.APPROACH, "arrived", S.DESCEND)
    assert np.allclose(r.robot.followed[-1].positions[-1], GRASP)
    r.arrive()
    assert r.did(S.DESCEND, "grasped", S.LIFT) and r.robot.held == "milk"
    r.arrive()
    assert r.did(S.LIFT, "arrived", S.TRANSPORT)
    r.arrive()
    assert r.did(S.TRANSPORT, "released", S.IDLE) and ("done", "milk") in r.reports
    r.tick("milk")                                 # closed: never started again
    assert r.state is S.IDLE and "milk" in r.exe.closed


def test_a_contested_object_is_not_grasped_until_it_settles():
    r = in_state(S.APPROACH)
    r.arrive(contested=["milk", "banana"])
    assert r.did(S.APPROACH, "contested", S.YIELD)
    n = len(r.robot.followed)
    for _ in range(5):
        r.tick(contested=["milk", "banana"])
    assert r.state is S.YIELD and len(r.robot.followed) == n and r.kinds().count("yield") == 1
    r.tick(contested=["banana"])
    assert r.did(S.YIELD, "settled", S.DESCEND)


def test_a_failed_grasp_backs_off_and_reports_failed():
    r = in_state(S.DESCEND)
    r.robot.grasp_ok = False
    r.arrive()
    assert r.did(S.DESCEND, "grasp_failed", S.BACK_OFF) and ("failed", "milk") in r.reports
    assert np.allclose(r.robot.followed[-1].positions[-1], PRE)
    r.arrive("")
    assert r.did(S.BACK_OFF, "arrived", S.IDLE)


def test_a_back_up_ends_as_an_approach():
    r = in_state(S.BACK_UP)
    assert r.robot.followed[-1].retreat              # at the retreat pace
    assert np.allclose(r.robot.followed[-1].positions[-1], PRE)
    r.arrive(contested=["milk"])
    assert r.did(S.BACK_UP, "contested", S.YIELD)
    r2 = in_state(S.BACK_UP)
    r2.arrive()
    assert r2.did(S.BACK_UP, "arrived", S.DESCEND)


@pytest.mark.parametrize("source", [S.APPROACH, S.YIELD, S.BACK_UP, S.WAIT_CLEAR])
def test_a_dropped_subtask_is_abandoned(source):
    r = in_state(source)
    was = r.exe.subtask
    r.tick("")
    assert r.did(source, "dropped", S.IDLE) and ("abandoned", was) in r.reports
    assert r.exe.subtask == ""


@pytest.mark.parametrize("source", [S.HOLD, S.ESCAPE])
def test_a_dropped_subtask_ends_the_retries(source):
    r = in_state(source, S.APPROACH)
    r.planner.fails = lambda g: False
    r.tick("banana")                               # abandoned, the banana at once
    assert r.did(source, "dropped", S.IDLE) and r.state is S.APPROACH
    last = [e for e in r.exe.events if e.kind in ("plan", "replan")][-1]
    assert last.subtask == "banana" and last.detail["trigger"] == "abandon"


@pytest.mark.parametrize("source", [S.DESCEND, S.HOLD, S.ESCAPE])
def test_a_subtask_dropped_during_the_descent_backs_off_first(source):
    r = in_state(source, S.DESCEND)
    r.planner.fails = lambda g: False
    r.tick("banana")
    assert r.did(source, "dropped", S.BACK_OFF) and r.state is S.BACK_OFF
    assert np.allclose(r.robot.followed[-1].positions[-1], PRE) and r.robot.followed[-1].retreat
    r.arrive("banana")                             # up: the banana next
    assert r.did(S.BACK_OFF, "arrived", S.IDLE)
    r.tick("banana")
    assert r.state is S.APPROACH


# ---------------------------------------------------------------- plans prepared ahead
class FakePrepared:
    """PreparedPort holding `waypoints` for one (subtask, goal); records what was asked."""

    def __init__(self, subtask, goal, waypoints):
        self.subtask, self.goal, self.waypoints = subtask, np.asarray(goal, float), waypoints
        self.asked = []

    def take(self, subtask, goal, q_now, now):
        self.asked.append(subtask)
        if subtask == self.subtask and np.allclose(goal, self.goal):
            return self.waypoints
        return None


BANANA_PRE = POSES.grasp["banana"][0]
PREPARED = np.linspace(HOME, BANANA_PRE, 5)


def prepared_rig(subtask="banana", goal=BANANA_PRE):
    r = Rig()
    r.exe.prepared = FakePrepared(subtask, goal, PREPARED)
    return r


def test_the_approaches_after_a_claim_are_prepared_while_approaching():
    r = prepared_rig()
    assert r.exe.preparations(["banana"]) == []            # idle: no claim to react to
    r.tick()                                               # approaching the milk
    got = r.exe.preparations(["banana", "unknown", "milk"])
    # the approach a claim turns to, then the wait at home (that approach may be blocked)
    assert [s for s, _ in got] == ["banana", prep.WAIT] and np.allclose(got[0][1], BANANA_PRE)
    assert np.allclose(got[1][1][:5], HOME[:5])
    # nothing else left: the homing
    only = r.exe.preparations(["milk"])
    assert [s for s, _ in only] == [prep.HOME] and np.allclose(only[0][1], HOME)
    r.arrive()                                             # descending: a claim backs off first
    assert r.state is S.DESCEND and r.exe.preparations(["banana"]) == []
    r2 = in_state(S.YIELD)
    assert [s for s, _ in r2.exe.preparations(["banana"])] == ["banana", prep.WAIT]


def test_a_claim_starts_from_the_prepared_plan():
    r = prepared_rig()
    r.tick()                                               # the milk, planned from nothing
    assert r.did(S.IDLE, "subtask", S.APPROACH) and r.planner.warm[-1] is None
    r.tick("banana")                                       # the person claims the milk
    assert r.did(S.APPROACH, "dropped", S.IDLE) and r.did(S.IDLE, "prepared", S.APPROACH)
    assert r.planner.warm[-1] is PREPARED                  # a warm start, for the planner to verify
    last = [e for e in r.exe.events if e.kind in ("plan", "replan")][-1]
    assert last.subtask == "banana" and last.detail["prepared"] and \
        last.detail["trigger"] == "abandon"
    # what the robot follows is the planner's result, never the prepared waypoints themselves
    assert r.robot.followed[-1].positions is not PREPARED


def test_a_prepared_plan_waits_for_a_claim_and_its_goal():
    r = prepared_rig()
    r.tick("banana")                                       # the first subtask: no claim before it
    assert r.did(S.IDLE, "subtask", S.APPROACH) and r.planner.warm[-1] is None
    assert r.exe.prepared.asked == []
    r2 = prepared_rig(goal=POSES.grasp["banana"][1])       # prepared for another goal
    r2.tick(); r2.tick("banana")
    assert r2.exe.prepared.asked == ["banana"] and r2.planner.warm[-1] is None
    assert r2.did(S.IDLE, "subtask", S.APPROACH) and not r2.did(S.IDLE, "prepared", S.APPROACH)


def test_a_prepared_plan_that_fails_its_check_is_a_failed_plan():
    r = prepared_rig()
    r.tick()
    r.planner.fails = goal_is(BANANA_PRE)                  # the check from the start fails
    r.planner.now_fails = lambda g: False
    r.tick("banana")
    assert r.did(S.IDLE, "prepared", S.APPROACH) and r.did(S.APPROACH, "plan_failed", S.WAIT_CLEAR)
    assert np.allclose(r.robot.followed[-1].positions[-1][:5], HOME[:5])   # home, not the banana


def store_rig(**plans):
    """A rig whose PreparedPort is the real store, holding `plans` (key -> waypoints, their
    goal the waypoints' last), planned from home at t = 0."""
    r = Rig()
    r.exe.prepared = prep.PreparedPlans()
    for key, W in plans.items():
        tol = prep.GOAL_TOLERANCE if key in (prep.WAIT, prep.HOME) else 1e-6
        r.exe.prepared.put(key, W[-1], HOME, W, 0.0, tol)
    return r


def test_a_claim_whose_next_approach_is_blocked_waits_at_home_from_the_prepared_wait():
    wait = np.linspace(HOME, HOME, 4) + [0, 0.1, 0, 0, 0, 0]   # any waypoints: a warm start
    wait[-1] = HOME
    r = store_rig(**{prep.WAIT: wait})
    r.tick()
    r.planner.fails = goal_is(BANANA_PRE)
    r.planner.now_fails = lambda g: False
    r.tick("banana")
    assert r.did(S.APPROACH, "plan_failed", S.WAIT_CLEAR)
    assert r.planner.now_warm[-1] is not None and np.allclose(r.planner.now_warm[-1], wait)
    assert np.allclose(r.robot.followed[-1].positions[-1][:5], HOME[:5])


def test_a_claim_with_nothing_left_homes_from_the_prepared_homing():
    home = np.linspace(PRE, HOME, 4)
    r = store_rig(**{prep.HOME: home})
    r.tick()
    r.tick("", finished=True)                              # the milk claimed, nothing left
    assert r.did(S.APPROACH, "dropped", S.IDLE) and r.did(S.IDLE, "finished", S.HOMING)
    assert np.allclose(r.planner.warm[-1], home)


def test_a_claim_whose_next_subtask_is_contested_waits_at_home_from_the_prepared_wait():
    home = np.r_[HOME[:5], AWAY[5]]                         # home, the wrist roll kept
    wait = np.linspace(AWAY, home, 4)
    r = store_rig()
    r.exe.prepared.put(prep.WAIT, home, AWAY, wait, 0.0, prep.GOAL_TOLERANCE)
    r.tick()
    r.robot.q = AWAY.copy()                                 # on the way to the milk
    r.tick("banana", contested=["banana"])                  # the milk claimed, banana contested
    assert r.did(S.APPROACH, "dropped", S.IDLE) and r.did(S.IDLE, "contested", S.WAIT_HOME)
    assert np.allclose(r.planner.warm[-1], wait)


def test_the_motions_home_are_prepared_only_for_a_claim():
    """Without a claim (the sequence finished by the robot, a blocked first approach) nothing
    prepared is offered: those plans were made for a claim's obstacle."""
    r = store_rig(**{prep.HOME: np.linspace(PRE, HOME, 4), prep.WAIT: np.linspace(PRE, HOME, 4)})
    r.tick("", finished=True)
    assert r.state is S.HOMING and r.planner.warm[-1] is None
    r2 = store_rig(**{prep.WAIT: np.linspace(PRE, HOME, 4)})
    r2.planner.fails = goal_is(PRE)
    r2.tick()
    assert r2.state is S.HOLD and r2.planner.now_warm == []


MOVING = [S.APPROACH, S.DESCEND, S.LIFT, S.BACK_OFF, S.TRANSPORT, S.WAIT_HOME, S.HOMING]


def idle_and_moving():
    r = in_state(S.APPROACH)
    r.tick("")                                     # abandoned, the approach still going on
    assert r.state is S.IDLE and not r.robot.motion_done()
    return r


def rig(state):
    return idle_and_moving() if state is S.IDLE else in_state(state)


@pytest.mark.parametrize("source", MOVING + [S.IDLE])
def test_a_cut_motion_is_replanned_in_the_same_state(source):
    r = rig(source)
    n = len(r.robot.followed)
    r.cut()
    assert r.did(source, "cut", source) and r.state is source
    assert len(r.robot.followed) == n + 1
    assert r.exe.events[-1].kind == "replan" and r.exe.events[-1].detail["trigger"] == "obstacle"


def test_a_cut_back_up_is_replanned_as_an_approach():
    r = in_state(S.BACK_UP)
    r.cut()
    assert r.did(S.BACK_UP, "cut", S.APPROACH) and r.exe.leg is Leg.APPROACH


@pytest.mark.parametrize("source", MOVING + [S.IDLE, S.BACK_UP])
def test_a_failed_plan_holds(source):
    r = rig(source)
    r.planner.fails = lambda g: True
    r.robot.moving = True
    n = len(r.robot.followed)
    r.cut()
    assert r.did(source, "plan_failed", S.HOLD) and r.robot.holds == 1
    assert len(r.robot.followed) == n              # nothing unverified sent
    fail = [e for e in r.exe.events if e.kind == "plan_failed"][-1]
    assert fail.detail["code"] == "GOAL_IN_COLLISION_PERSON"


@pytest.mark.parametrize("source", MOVING + [S.IDLE, S.BACK_UP])
def test_a_failed_plan_inside_the_person_escapes(source):
    r = rig(source)
    r.planner.fails = lambda g: True
    r.planner.escape_plan = Plan(True, FakePath(np.vstack([r.robot.q, HOME])), "escape",
                                 escape=True)
    r.cut()
    assert r.did(source, "plan_failed", S.ESCAPE) and r.robot.holds == 0
    assert r.robot.followed[-1].retreat and r.exe.events[-1].kind == "escape"


def test_a_failed_start_holds_and_retries_then_goes_on():
    r = Rig()
    r.planner.fails = goal_is(PRE)
    r.tick()
    assert r.did(S.APPROACH, "plan_failed", S.HOLD) and r.robot.followed == []
    r.tick()                                       # before the retry period: nothing
    assert r.kinds().count("plan_failed") == 1
    r.retry()                                      # a retry that fails: held, no new motion
    assert r.kinds().count("plan_failed") == 2 and r.robot.holds == 1 and r.state is S.HOLD
    r.planner.fails = lambda g: False
    r.retry()
    assert r.did(S.HOLD, "retry_ok", S.APPROACH) and len(r.robot.followed) == 1


LEG_STATES = MOVING + [S.IDLE]


@pytest.mark.parametrize("retrying", [S.HOLD, S.ESCAPE])
@pytest.mark.parametrize("leg_state", LEG_STATES)
def test_a_retry_that_plans_goes_back_to_the_leg(retrying, leg_state):
    r = in_state(retrying, leg_state)
    r.planner.fails = lambda g: False
    r.retry(subtask_for(leg_state), finished=leg_state is S.HOMING,
            contested=["milk"] if leg_state is S.WAIT_HOME else ())
    assert r.did(retrying, "retry_ok", leg_state) and r.state is leg_state


@pytest.mark.parametrize("leg_state", LEG_STATES)
def test_a_cut_escape_replans_its_leg(leg_state):
    r = in_state(S.ESCAPE, leg_state)
    r.planner.fails = lambda g: False
    r.cut()
    assert r.did(S.ESCAPE, "cut", leg_state) and r.state is leg_state


def test_a_failed_retry_of_an_obstacle_s_reaction_holds_or_escapes_again():
    r = in_state(S.HOLD, S.APPROACH)
    r.retry()                                      # the reaction still unanswered: hold again
    assert r.did(S.HOLD, "plan_failed", S.HOLD) and r.robot.holds == 2
    r.planner.escape_plan = Plan(True, FakePath(np.vstack([r.robot.q, HOME])), "escape",
                                 escape=True)
    r.retry()
    assert r.did(S.HOLD, "plan_failed", S.ESCAPE)
    r.planner.escape_plan = None
    r.cut()
    assert r.did(S.ESCAPE, "plan_failed", S.HOLD)
    r2 = in_state(S.ESCAPE, S.APPROACH)
    r2.planner.escape_plan = Plan(True, FakePath(np.vstack([r2.robot.q, HOME])), "escape",
                                  escape=True)
    r2.cut()
    assert r2.did(S.ESCAPE, "plan_failed", S.ESCAPE)


def test_the_adaptation_s_blocked_approach_waits_at_home():
    r = in_state(S.WAIT_CLEAR)
    assert r.did(S.APPROACH, "plan_failed", S.WAIT_CLEAR) and r.robot.holds == 0
    wait = r.robot.followed[-1]
    assert wait.retreat and np.allclose(wait.positions[-1][:5], HOME[:5])
    react = r.exe.events[-1]
    assert react.kind == "replan" and react.detail["trigger"] == "abandon"
    r.cut()                                        # a cut of the wait: wait again
    assert r.did(S.WAIT_CLEAR, "plan_failed", S.WAIT_CLEAR)
    r.planner.now_fails = lambda g: True           # nor home: hold
    r.cut()
    assert r.did(S.WAIT_CLEAR, "plan_failed", S.HOLD) and r.robot.holds == 1
    r2 = in_state(S.WAIT_CLEAR)                    # inside the person's obstacle: escape
    r2.planner.escape_plan = Plan(True, FakePath(np.vstack([r2.robot.q, HOME])), "escape",
                                  escape=True)
    r2.cut()
    assert r2.did(S.WAIT_CLEAR, "plan_failed", S.ESCAPE) and r2.robot.holds == 0


def test_a_cut_wait_whose_approach_is_free_again_approaches():
    r = in_state(S.WAIT_CLEAR)
    r.planner.fails = lambda g: False
    r.cut()
    assert r.did(S.WAIT_CLEAR, "cut", S.APPROACH)
    r2 = in_state(S.WAIT_CLEAR)
    r2.planner.fails = lambda g: False
    r2.retry("banana")
    assert r2.did(S.WAIT_CLEAR, "retry_ok", S.APPROACH)
    retry = r2.exe.events[-1]
    assert retry.detail["trigger"] == "retry"      # the reaction was the wait, not this


def test_a_blocked_descent_backs_up_from_hold_and_escape():
    r = in_state(S.HOLD, S.DESCEND)
    r.planner.fails = goal_is(GRASP)
    r.retry()
    assert r.did(S.HOLD, "plan_failed", S.BACK_UP)
    r2 = in_state(S.ESCAPE, S.DESCEND)
    r2.planner.fails = goal_is(GRASP)
    r2.cut()
    assert r2.did(S.ESCAPE, "plan_failed", S.BACK_UP)
    r3 = in_state(S.DESCEND)
    r3.planner.fails = goal_is(GRASP)
    r3.cut()
    assert r3.did(S.DESCEND, "plan_failed", S.BACK_UP)


def test_an_unlisted_transition_raises_when_strict_and_is_logged_when_not():
    r = Rig()
    with pytest.raises(IllegalTransition):
        r.exe._enter(S.TRANSPORT, "arrived")       # idle --arrived--> transport: no such row
    lax = Executive(FakePlanner(), FakeRobot(), POSES, strict=False)
    lax._enter(S.TRANSPORT, "arrived")
    assert lax.state is S.TRANSPORT and lax.events[-1].kind == "illegal_transition"


# ---------------------------------------------------------------- the table itself
def every_test_here():
    return [f for n, f in sorted(globals().items()) if n.startswith("test_") and callable(f)
            and n not in ("test_every_row_of_the_table_is_driven",
                          "test_the_readme_shows_the_table")]


def test_every_row_of_the_table_is_driven(monkeypatch):
    """Run every test of this module again, recording each transition taken: together they
    take every row of TRANSITIONS, and no transition outside it."""
    seen = set()
    enter = Executive._enter

    def recording(self, target, on):
        seen.add((self.state, on, target))
        return enter(self, target, on)

    monkeypatch.setattr(Executive, "_enter", recording)
    for f in every_test_here():
        marks = getattr(f, "pytestmark", [])
        params = [m for m in marks if m.name == "parametrize"]
        if not params:
            f()
            continue
        combos = [{}]
        for m in params:
            names = [n.strip() for n in m.args[0].split(",")]
            combos = [dict(c, **dict(zip(names, v if len(names) > 1 else (v,))))
                      for c in combos for v in m.args[1]]
        for c in combos:
            f(**c)
    rows = {(t.source, t.on, t.target) for t in TRANSITIONS}
    seen.discard((S.IDLE, "arrived", S.TRANSPORT))         # the unlisted one, on purpose
    assert rows - seen == set(), sorted((a.value, o, b.value) for a, o, b in rows - seen)
    assert seen - rows == set()


def test_the_readme_shows_the_table():
    from pathlib import Path
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert transition_table() in readme


def test_every_state_has_a_row():
    assert {t.source for t in TRANSITIONS} | {t.target for t in TRANSITIONS} == set(State)


# ---------------------------------------------------------------- the library port's patience
class SlowPlanner:
    """A chomp_lite.Planner stand-in: times out below `needs` s of time limit."""

    def __init__(self, needs):
        self.needs, self.limits = needs, []

    def plan(self, start, goal, spheres=(), boxes=(), warm_start=None, exclude_static=(),
             time_limit=None):
        from types import SimpleNamespace
        self.limits.append(time_limit)
        ok = time_limit >= self.needs
        return SimpleNamespace(
            success=ok, reason="ok" if ok else "no verified trajectory within the time limit",
            code=PlanFailure.NONE if ok else PlanFailure.TIMEOUT, planning_time=time_limit,
            times=np.array([0.0, 1.0]), trajectory=np.vstack([start, goal]),
            velocities=np.zeros((2, 6)), min_clearance=0.1)


def test_a_timed_out_plan_with_nobody_around_gets_more_time_on_retry():
    from hrc_demo.planning import PATIENCE_MAX, LibraryPlanner
    slow = SlowPlanner(needs=5.0)
    port = LibraryPlanner(slow, time_limit=1.5)
    results = [port.plan(HOME, PRE, []).success for _ in range(5)]
    # doubled after each timeout up to the cap, back to the set limit after a success
    assert results == [False, False, True, False, False]
    assert slow.limits == [1.5, 3.0, 1.5 * PATIENCE_MAX, 1.5, 3.0]
    slow2 = SlowPlanner(needs=5.0)
    port2 = LibraryPlanner(slow2, time_limit=1.5)
    for _ in range(3):                                   # a person in the workspace: no patience
        assert not port2.plan(HOME, PRE, SPHERES).success
    assert slow2.limits[:1] == [1.5] and set(slow2.limits) == {1.5}


def test_the_event_log_is_bounded():
    """A node that runs for days keeps the newest HISTORY events and changes of state only."""
    from hrc_demo.executive import HISTORY
    r = Rig()
    for k in range(HISTORY + 5):
        r.exe._emit(float(k), "note", "")
    assert len(r.exe.events) == HISTORY
    assert (r.exe.events[0].t, r.exe.events[-1].t) == (5.0, HISTORY + 4.0)
    assert r.exe.transitions.maxlen == HISTORY
