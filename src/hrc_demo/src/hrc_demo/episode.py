"""One episode in-process: the same libraries the demo's nodes use, without ROS.

The simulator (hrc_sim) steps faster than real time; every camera frame (the dataset's fps) the
person's keypoints of that frame go through the intent filter (bi_intent), the obstacle policy
and the task sequence (ur5_virtual_obstacle) and the executive (hrc_demo.executive) with the
chomp_lite planner.

Latency (`latency`): None (the default) plans synchronously, simulated time standing still
while the robot side perceives and plans, so the arm reacts in the frame it sees the person.
"measured" charges the wall time of each stage to simulated time, as the demo pays it: the
perception stage (intent filter, obstacle policy, task sequence) of a frame ends its measured
time after the frame, the executive (obstacles, tick, planning) starts then or when it is free
of the frame before, whichever is later, and what it commands (a path, a hold) reaches the arm
its measured time after that; while it works, the person and the arm move on, and frames that
arrive meanwhile are superseded by the newest (a subscriber with queue size 1). A number
(seconds) is a stated latency instead: every command reaches the arm that long after its
frame, the executive taking every frame (a pipeline). The speed and separation monitor is not
charged (it runs on its own, every frame).

Policies:
- bi: intent posterior -> ellipsoid (or the hand-sphere fallback when not confident) and task
  adaptation (the predicted subtask leaves the robot's sequence);
- reactive: a sphere around the current hand only, the fixed sequence;
- oblivious: no obstacles, the fixed sequence;
- bi_hand (an extra, not the paper's): bi plus the reactive hand sphere at all times, so a
  confident but wrong prediction still leaves the current hand protected.
"""
import math
import time
from dataclasses import dataclass, field

import numpy as np

from bi_geometry import apply_transform as apply_T
import bi_tabletop as tt
from ur5_virtual_obstacle.policy import KIND_HAND_SPHERE as obst_policy_hand_kind
from ur5_virtual_obstacle.policy import KIND_NONE, ObstaclePolicy
from ur5_virtual_obstacle.tasks import DEFAULT_SEQUENCE, TaskSequence

from hrc_demo.executive import DESCEND, Executive, work_order
from hrc_demo.scenario import reach_start

POLICIES = ("bi", "reactive", "oblivious", "bi_hand")


@dataclass
class PersonPlan:
    trajectory: str                 # dataset trajectory id
    target: str                     # its object
    start: float                    # s of simulated time when the reach starts
    linger: float = 0.8             # s the person stays at the end pose before leaving
    leave_after: float = None       # s into the reach: the person walks away mid-reach (None: no)


@dataclass
class EpisodeResult:
    policy: str
    person: PersonPlan
    collisions: int = 0             # contact onsets
    contact_steps: int = 0
    min_clearance: float = float("inf")
    clearances: list = field(default_factory=list)
    redundant_actions: int = 0      # see redundant_and_interrupted
    interrupted_reaches: int = 0
    task_time: float = float("nan")
    task_completed: bool = False
    replans: int = 0
    plan_failures: int = 0
    planning_times: list = field(default_factory=list)
    moved_by_robot: list = field(default_factory=list)
    moved_by_person: list = field(default_factory=list)
    accuracy_frames: int = 0
    accuracy_hits: int = 0
    events: list = field(default_factory=list)
    predictions: list = field(default_factory=list)
    person_start: float = None      # s; None: the person never started (see person_may_start)
    ssm: dict = None                # the monitor's figures (bi_safety.record) when it ran
    collisions_arm_moving: int = 0  # contact onsets while some joint moved faster than 0.01 rad/s
    latencies: list = field(default_factory=list)   # s from a frame to its commands at the arm


class SimRobot:
    """The executive's robot port over an in-process Simulator."""

    def __init__(self, sim):
        self.sim = sim

    def joint_positions(self):
        return self.sim.joint_positions()

    def joint_velocities(self):
        return self.sim.joint_velocities()

    def follow(self, path):
        self.sim.follow(path)
        return self.sim.time

    def hold(self):
        self.sim.hold()

    def motion_done(self):
        return self.sim.trajectory_done() and \
            float(np.abs(self.sim.joint_velocities()).max()) < 0.05

    def elapsed(self):
        return self.sim.trajectory_elapsed()

    def grasp(self, name):
        return self.sim.grasp(name)

    def release(self):
        return self.sim.release()

    def holding(self):
        return self.sim.gripper_object


class DelayedRobot(SimRobot):
    """The robot port with the executive's commands delivered late: follow and hold, issued
    while the executive works on a frame, are collected (`batch`), then `send(due)` queues them
    for simulated time `due`, and `deliver(now)` hands over those that are due. Until then the
    arm runs on (the old path, or held), motion_done is False and elapsed is 0 (the executive's
    path is the one on its way)."""

    def __init__(self, sim):
        super().__init__(sim)
        self.batch, self.pending = [], []

    def follow(self, path):
        self.batch.append((self.sim.follow, path))
        return self.sim.time

    def hold(self):
        self.batch.append((self.sim.hold, None))

    def waiting(self):
        return bool(self.batch or self.pending)

    def send(self, due):
        self.pending += [(due, fn, arg) for fn, arg in self.batch]
        self.batch = []

    def next_due(self):
        return self.pending[0][0] if self.pending else math.inf

    def deliver(self, now):
        while self.pending and self.pending[0][0] <= now + 1e-9:
            _, fn, arg = self.pending.pop(0)
            fn(arg) if arg is not None else fn()

    def motion_done(self):
        return not self.waiting() and super().motion_done()

    def elapsed(self):
        return 0.0 if self.waiting() else super().elapsed()


def parse_latency(text):
    """hrc-bench's --latency: "none" -> None, "measured", or milliseconds -> seconds."""
    if text in (None, "none"):
        return None
    if text == "measured":
        return text
    try:
        ms = float(text)
    except ValueError:
        raise ValueError(f"--latency must be none, measured or milliseconds, got {text!r}") from None
    if not (math.isfinite(ms) and ms >= 0):
        raise ValueError(f"--latency: milliseconds must be finite and >= 0, got {text!r}")
    return ms / 1000.0


def advance(sim, robot, n):
    """Step the simulator n steps, handing the delayed robot's commands over when due."""
    while n > 0:
        due = robot.next_due()
        k = n if due == math.inf else min(n, max(0, math.ceil((due - sim.time) / sim.dt - 1e-9)))
        if k:
            sim.step(k)
            n -= k
        robot.deliver(sim.time)


START_CLEARANCE = 0.30     # m from the person's first wrist position to the tcp and held object
OBJECT_MOVED = 0.05        # m from its place on the table: the object is no longer there


def person_may_start(sim, target, first_wrist):
    """The replayed person is blind, so the bench keeps their start plausible: a person does
    not reach for an object that is in the robot's gripper or no longer where it stood
    (OBJECT_MOVED: carried, falling into the bowl, at the drop location), and does not begin a
    reach with the hand where the robot is (START_CLEARANCE from the tcp and the object it
    holds to the trajectory's first wrist position: some test trajectories begin at another
    object, where the robot may be working).
    Until all hold, the person waits; the rule is the same for every policy."""
    if target == sim.gripper_object or target in sim.moved_by_robot:
        return False
    place = np.array(tt.OBJECT_POSITIONS[target], float)
    if float(np.linalg.norm(sim.object_position(target) - place)) > OBJECT_MOVED:
        return False                   # not where it stood: carried, falling into the bowl
    if first_wrist is None:
        return True
    points = [sim.tcp_pose()[0]]
    if sim.gripper_object:
        points.append(sim.object_position(sim.gripper_object))
    return min(float(np.linalg.norm(p - first_wrist)) for p in points) > START_CLEARANCE


def scene_boxes():
    return {n: (np.array(tt.OBJECT_POSITIONS[n], float), np.array(tt.OBJECT_SIZES[n], float),
                (0.0, 0.0, 0.0, 1.0)) for n in tt.OBJECT_NAMES}


def run_episode(policy, person, dataset, model, sim, planner, poses, max_time=60.0,
                intent_objects=None, ssm=None, latency=None):
    """Run one episode; returns an EpisodeResult. `sim` is reset here. `ssm`: a
    bi_safety.monitor.SsmMonitor run every camera frame on the frame's keypoints and the arm's
    joint state, its speed scale applied to the simulator (None: no monitor). `latency`: None,
    "measured" or seconds (see the module's docstring)."""
    from bi_intent.filter import IntentFilter
    if policy not in POLICIES:
        raise ValueError(f"policy must be one of {POLICIES}, got {policy!r}")
    if not (latency is None or latency == "measured"
            or (isinstance(latency, (int, float)) and latency >= 0)):
        raise ValueError(f"latency must be None, 'measured' or seconds >= 0, got {latency!r}")
    measured = latency == "measured"
    scene = dataset.scene
    traj = dataset.trajectories[person.trajectory]
    T = scene.base_T_camera
    k0 = reach_start(dataset, person.trajectory)
    pts = {n: apply_T(T, traj.points[n][k0:]) for n in traj.points}
    t_rel = traj.t[k0:] - traj.t[k0]
    targets_k = list(traj.target)[k0:]
    if person.leave_after is not None:          # the person leaves the scene mid-reach
        n = max(1, int(np.searchsorted(t_rel, person.leave_after, side="right")))
        pts = {m: p[:n] for m, p in pts.items()}
        t_rel, targets_k = t_rel[:n], targets_k[:n]
        person = PersonPlan(person.trajectory, person.target, person.start, 0.0, person.leave_after)
    fps = scene.fps
    sim.reset(np.asarray(poses.home, float))
    res = EpisodeResult(policy, person)
    filt = IntentFilter(model, intent_objects or scene.objects, scene.camera)
    obst_policy = ObstaclePolicy()
    tasks = TaskSequence(DEFAULT_SEQUENCE)
    targets = {o.name: np.asarray(o.position, float) for o in scene.objects}
    boxes = scene_boxes()
    robot = SimRobot(sim) if latency is None else DelayedRobot(sim)
    exe_free = -math.inf               # when the executive is done with its last frame (measured)

    def log(ev):
        if ev.kind == "replan" and ev.detail.get("trigger") == "obstacle":
            res.replans += 1
        if ev.kind in ("plan", "replan"):
            res.planning_times.append(ev.detail.get("planning_time", 0.0))
        if ev.kind == "plan_failed":
            res.plan_failures += 1
            res.planning_times.append(ev.detail.get("planning_time", 0.0))
        # a reach completed toward an object the person took (or a grasp that found nothing)
        if ev.kind == "plan" and ev.detail.get("phase") == DESCEND:
            reached.append((ev.subtask, ev.t))
        if ev.kind == "grasp_failed":
            failed_grasps.append(ev.subtask)

    def report(event, subtask):
        if event == "done":
            tasks.on_robot_done(subtask)
        elif event in ("failed",):
            # the object was not there: the fixed-sequence policies skip it
            tasks.on_robot_done(subtask) if subtask in tasks._robot_side() else None

    reached, failed_grasps = [], []
    exe = Executive(planner, robot, poses, report=report, log=log)
    frame_dt = 1.0 / fps
    steps_per_frame = max(1, int(round(frame_dt / sim.dt)))
    t = 0.0
    start = None                       # when the person actually starts (see person_may_start)
    person_done_at = float("inf")
    first_wrist = next((p for p in pts["wrist"] if np.all(np.isfinite(p))), None)
    in_contact = False
    last_person = 0.0
    if ssm is not None:
        from bi_safety.record import SsmRecord
        ssm.reset()
        record = SsmRecord()
    seen = None                        # the keypoints the camera sees now (the last frame)
    while t < max_time:
        if start is None and t >= person.start and person_may_start(sim, person.target, first_wrist):
            start = t
            person_done_at = start + t_rel[-1] + person.linger
            res.person_start = start
        # the person: the frame due now, or gone
        k = None
        if start is not None and start <= t <= start + t_rel[-1]:
            k = int(np.searchsorted(t_rel, t - start, side="right")) - 1
        if k is not None:
            frame = {n: (None if not np.all(np.isfinite(p[k])) else p[k]) for n, p in pts.items()}
            sim.set_person(frame, person.target)
        elif start is not None and start + t_rel[-1] < t <= person_done_at:
            pass                                   # stays at the last pose
        elif t > person_done_at and sim.person_present:
            sim.set_person(None)
        if sim.person_present:
            last_person = t
        seen = frame if k is not None else (seen if sim.person_present else None)
        if ssm is not None:            # the camera sees the person standing still as well
            if seen is not None:
                ssm.observe(t, seen)
            out = ssm.step(t, sim.joint_positions(), sim.joint_velocities())
            sim.speed.command(out.scale)
            record.add(out, frame_dt)
        wrist = None
        perceive_wall = time.perf_counter()
        if k is not None:
            wrist = frame.get("wrist")
            post = filt.update(float(t), frame, T)
            if targets_k[k]:
                res.accuracy_frames += 1
                res.accuracy_hits += int(post.predicted == targets_k[k])
            res.predictions.append((round(t, 3), post.predicted, round(post.predicted_probability, 2)))
        # obstacles and task adaptation by policy
        spheres = []
        if policy in ("bi", "bi_hand") and sim.person_present:
            top = post.predicted if k is not None else ""
            prob = post.predicted_probability if k is not None else 0.0
            ob = obst_policy.decide(t, wrist, top, prob, targets)
            if ob.kind != KIND_NONE:
                spheres = list(zip(ob.spheres.centers, ob.spheres.radii))
            if k is not None:
                tasks.on_posterior(dict(zip(post.names, post.probabilities)))
                tasks.on_wrist(wrist, boxes)
            w = wrist if wrist is not None else sim.person_model.wrist
            if policy == "bi_hand" and w is not None and ob.kind != obst_policy_hand_kind:
                hs = obst_policy.hand_sphere(np.asarray(w, float), "bi_hand")
                spheres += list(zip(hs.spheres.centers, hs.spheres.radii))
        elif policy == "reactive" and sim.person_present:
            w = wrist if wrist is not None else sim.person_model.wrist
            if w is not None:
                ob = obst_policy.hand_sphere(np.asarray(w, float), "reactive")
                spheres = list(zip(ob.spheres.centers, ob.spheres.radii))
        ready = t + (time.perf_counter() - perceive_wall if measured else 0.0)
        # the executive takes this frame unless it is still busy with an earlier one past the
        # next frame (measured latency only: then the next frame supersedes this one)
        if not measured or exe_free < t + frame_dt:
            now = max(ready, exe_free) if measured else t
            exe_wall = time.perf_counter()
            tasks.on_robot_holding(sim.gripper_object)
            exe.set_obstacles(spheres, cause=t, now=now)
            # the executive node's rules (hrc_demo.executive.work_order); only the intent
            # policies contest, and only once the person has started
            subtask, finished, contested = work_order(
                tasks.current, tasks.finished, tasks.taken_by_person,
                tasks.contested if policy in ("bi", "bi_hand") and start is not None else [],
                sim.moved_by_person, t - last_person)
            exe.tick(now, subtask, finished, contested)
            if latency is not None:
                due = now + time.perf_counter() - exe_wall if measured else t + latency
                exe_free = due
                if robot.batch:
                    res.latencies.append(due - t)
                robot.send(due)
        if latency is None:
            sim.step(steps_per_frame)
        else:
            advance(sim, robot, steps_per_frame)
        t = sim.time
        c = sim.clearance()
        if sim.person_present:
            res.min_clearance = min(res.min_clearance, c.min_distance)
            res.clearances.append(c.min_distance)
        if c.contacts:
            res.contact_steps += 1
            if not in_contact:
                res.collisions += 1
                res.collisions_arm_moving += int(np.abs(sim.joint_velocities()).max() > 0.01)
        in_contact = bool(c.contacts)
        if exe.finished and (t > person_done_at or start is None):
            break
    res.events = list(exe.events)
    if ssm is not None:
        res.ssm = record.summary()
    res.task_time = next((ev.t for ev in exe.events if ev.kind == "home"), float("nan"))
    res.moved_by_robot = list(sim.moved_by_robot)
    res.moved_by_person = list(sim.moved_by_person)
    handled = set(res.moved_by_robot) | set(res.moved_by_person)
    res.task_completed = set(DEFAULT_SEQUENCE) <= handled
    res.redundant_actions, res.interrupted_reaches = redundant_and_interrupted(
        reached, failed_grasps, res.person_start, res.moved_by_person, res.moved_by_robot)
    return res


def redundant_and_interrupted(reaches, failed_grasps, person_start, moved_by_person,
                              moved_by_robot):
    """Robot actions spent on objects the person took (and the robot did not end up moving).

    redundant: per object, a reach (the descent to the grasp, `reaches` = [(object, t)])
    begun once the person's reach was under way (t >= person_start), or a grasp attempt that
    found the object gone: the robot had the person's motion to go by and still went for it.
    interrupted: a reach begun before the person started, toward what they then took, and
    abandoned: no policy can see a reach that has not begun (the paper's case 2, the robot on
    its way when the person goes for the same object); counted apart."""
    def taken(n):
        return n in moved_by_person and n not in moved_by_robot
    late = {n for n, t in reaches if person_start is not None and t >= person_start}
    redundant = {n for n in late | set(failed_grasps) if taken(n)}
    early = {n for n, t in reaches if n not in redundant and taken(n)}
    return len(redundant), len(early)
