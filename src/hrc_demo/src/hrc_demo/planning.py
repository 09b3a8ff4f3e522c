"""The executive's planner port over chomp_lite, in-process or through the planner service.

plan(start, goal, spheres, ignore, boxes) -> executive.Plan; only a verified chomp_lite result
(PlanResult.success: dense FCL check passed) becomes a Plan with success True.
valid(path, t_from, spheres): the rest of a path (from t_from s) densely checked with
chomp_lite's FCL scene against the new obstacles; both ports use the library for this check
(the planner service has no check-only request).

Escape: when the robot already is inside the person's obstacle (the person reaches for the
place where the gripper is, typically the object it is holding), the planner refuses the start
("start in collision"). Holding still there would let the person's arm run into the robot, so
the port plans again without the spheres the start configuration is closer to than the
planner's required clearance, against all the others, still verified, and accepts the result
only if it never goes deeper into the left-out spheres than the start (`not_deeper`): the robot
leaves along a path checked against every sphere. The same rule makes a motion in progress
invalid when it would take the robot deeper into spheres it is already inside.

`ignore` names objects of the static world the planner must not avoid: the one the gripper is
about to grasp or holds (they are excluded from chomp_lite's tabletop boxes).
"""
import numpy as np

from chomp_lite.planner import Planner
from chomp_lite.timing import time_parameterize
from bi_robot.trajectory import JointPath, TrajectoryError

from chomp_lite.failures import PlanFailure
from chomp_lite.obstacle_budget import sphere_arrays
from hrc_demo.executive import Plan
from hrc_demo.retiming import retime_from_velocity


# Timing of a retreat (the robot backing off from the person: an abandoned reach, an escape, the
# wait at home). chomp_lite times every motion at half the URDF velocity limits and 2 rad/s^2,
# a pace for working beside a person; moving *away* from a hand that arrives within half a
# second, that pace left the gripper at the object the hand was reaching for (a 10 cm lift
# took 0.85 s). The URDF allows 3.15 rad/s per joint; 8 rad/s^2 is a choice: 6 left 4.6 cm and
# 10 6.3 cm in the closest bench episode (milk_08, seed 1; 8: 5.5 cm).
RETREAT_VELOCITY_SCALING = 0.8      # fraction of the URDF velocity limits
RETREAT_ACCELERATION = 8.0          # rad/s^2


def _path_of(result):
    return JointPath.from_arrays(result.times, result.trajectory, result.velocities)


def _failed(result):
    """A failed chomp_lite result (or the service's reply: the same integer codes)."""
    return Plan(False, reason=result.reason, planning_time=result.planning_time,
                code=PlanFailure(result.code))


def _deeper(planning_time):
    return Plan(False, reason="escape path goes deeper into the person's obstacle",
                planning_time=planning_time, code=PlanFailure.NO_VERIFIED_PATH)


START_BLOCKED = (PlanFailure.START_IN_COLLISION_PERSON, PlanFailure.START_IN_COLLISION_STATIC)


SCENES_KEPT = 4      # obstacle sets whose check scenes are kept (see _Checker.scene)


def _sphere_key(spheres):
    """A hashable key of a sphere list's values (its identity changes with every copy)."""
    return tuple((tuple(float(v) for v in c), float(r)) for c, r in spheres)


class _Checker:
    def __init__(self, planner):
        self.planner = planner
        self._scenes = {}           # _sphere_key -> chomp_lite Scene (see scene)
        self._checks = []           # (scene, q bytes, Verification), newest last (check_config)

    def scene(self, spheres):
        """The check scene of this obstacle set (static world plus `spheres`), built once and
        shared by every check of the reaction to it (enclosing, valid, not_deeper, the line's
        waypoints): ~1 ms a build, 3-4 builds per obstacle before. The newest SCENES_KEPT sets
        are kept (the person's spheres and, while an object is carried, their raised copies).
        chomp_lite's Planner.plan still builds its own (its API takes no scene). Raises
        ValueError as Planner.build_scene."""
        key = _sphere_key(spheres)
        sc = self._scenes.pop(key, None)
        if sc is None:
            sc = self.planner.build_scene(list(spheres))
        self._scenes[key] = sc                      # newest last
        while len(self._scenes) > SCENES_KEPT:
            self._scenes.pop(next(iter(self._scenes)))
        return sc

    CHECKS_KEPT = 8          # configurations whose whole check is kept (see check_config)

    def check_config(self, scene, q):
        """scene.check of one configuration, every group to its minimum, kept for the newest
        CHECKS_KEPT (scene, q): a reaction asks about the robot's start three times (the
        goal check's, the escape's enclosing, the line's), ~1 ms a check."""
        q = np.asarray(q, float)
        key = q.tobytes()
        for sc, k, v in self._checks:
            if sc is scene and k == key:
                return v
        v = scene.check(q)
        self._checks.append((scene, key, v))
        del self._checks[:-self.CHECKS_KEPT]
        return v

    def enclosing(self, q, spheres):
        """Spheres the configuration q is closer to than the planner's required clearance (the
        robot is already inside them: see Escape). One check against all the spheres first; the
        search sphere by sphere only when the robot is that close to one of them (the escape's
        case), in the same scene (Scene.spheres_within) unless the planner merged spheres over
        its budget: every obstacle check starts here, and a scene per sphere cost ~20 ms."""
        if not spheres:
            return []
        need = self.planner.params.min_clearance
        q = np.asarray(q, float)
        scene = self.scene(spheres)
        if self.check_config(scene, q).person_distance > need:
            return []
        if len(scene.obstacles.spheres) == len(spheres):      # none merged: one pass over the scene
            return scene.spheres_within(q, need)
        return [i for i, s in enumerate(spheres)
                if self.planner.build_scene([s]).check(q).person_distance <= need]

    def not_deeper(self, Q, q_now, spheres, tolerance=0.01):
        """Along the waypoints Q, the robot gets no closer to `spheres` (those it is already
        inside) than it is at q_now, within `tolerance` m: it is on its way out."""
        if not spheres or len(Q) < 2:
            return True
        scene = self.scene(spheres)
        d_now = self.check_config(scene, q_now).person_distance
        v = scene.verify_path(np.asarray(Q, float), self.planner.params.verify_resolution,
                              (d_now - tolerance, -np.inf, -np.inf))
        return v.person_distance >= d_now - tolerance

    def escape(self, start, goal, spheres, time_limit=None):
        """When the robot is inside some of the person's spheres: a verified plan to `goal`
        against all the others (Plan), else None (not inside any: nothing to escape)."""
        inside = set(self.enclosing(start, spheres)) if spheres else set()
        if not inside:
            return None
        keep = [s for i, s in enumerate(spheres) if i not in inside]
        r = self.planner.plan(start, goal, spheres=keep, time_limit=time_limit or 0.5)
        if not r.success:
            return _failed(r)
        if not self.not_deeper(r.trajectory, start, [spheres[i] for i in inside]):
            return _deeper(r.planning_time)
        return Plan(True, _path_of(r), f"escape: {len(inside)} spheres around the start left out",
                    r.planning_time, r.min_clearance, escape=True)

    def _limits(self, retreat):
        p, kin = self.planner.params, self.planner.kin
        if retreat:
            return RETREAT_VELOCITY_SCALING * kin.max_velocity, RETREAT_ACCELERATION
        return p.velocity_scaling * kin.max_velocity, p.acceleration_limit

    def retreat(self, path):
        """The same verified waypoints timed from rest at the retreat limits (the geometry, and
        so the FCL verification, is unchanged; only the pace)."""
        vmax, amax = self._limits(True)
        times, vel = time_parameterize(path.positions, vmax, amax)
        return JointPath.from_arrays(times, path.positions, vel)

    def retime(self, path, dq_now, retreat=False):
        """The same verified waypoints timed to start at the joint velocity dq_now (a replan
        made while the arm moves keeps it going instead of braking to rest where the obstacle
        appeared; hrc_demo.retiming), within the retreat limits when `retreat`; the path
        unchanged when that does not apply."""
        vmax, amax = self._limits(retreat)
        r = retime_from_velocity(path.positions, dq_now, vmax, amax, path.duration)
        return path if r is None else JointPath.from_arrays(r[0], path.positions, r[1])

    preempt = None          # optional () -> bool: "stop this check" (see valid)
    preempted = False
    VALID_SEGMENT = 10      # waypoints per piece of a preemptible check (~5 ms each)
    # How far (m) the person's spheres may move before a rest of a path verified clear of them
    # is checked again (valid's certificate); a choice: about one camera frame of a reaching
    # hand, many of a hand held still
    CERT_SLACK = 0.02
    _cert = None            # (path, first waypoint, (centres, radii)): see valid
    certificate = True      # False: every check made (scripts/bench_obstacle_checks.py's peer)
    certified = 0           # checks the certificate answered

    def valid(self, path, t_from, spheres, q_now=None):
        """Is the rest of `path` (from t_from) clear of `spheres`, leaving out those the robot
        is already inside at q_now (an escape in progress stays valid while it gets out)?
        While `preempt` is set (the executive node during an obstacle's check: "is a task state
        waiting?") and the robot is inside none of the spheres, the rest is checked piece by
        piece (the same dense check: pieces share their end waypoints); once preempt() is true
        the check stops and says valid, with `preempted` set: the caller handles the waiting
        input and checks the obstacle again.

        Certificate: a rest the robot is near none of the spheres of is checked at the stricter
        threshold m = min_clearance + CERT_SLACK + 2 verify_resolution first (a check stops
        below its threshold only at a distance it found: a piece that does not pass at m is
        checked at 0, as without it, so the verdict is the same). When the whole rest passes at
        m, a later check of the same path, from the same waypoint on or later, needs no check at
        all when each of its spheres lies inside one of the verified spheres grown by CERT_SLACK
        and no point of the arm at q_now is more than verify_resolution from where the path puts
        it at t_from (chomp_lite's segment_motion bound). An arm at distance d from a sphere is
        at least d - CERT_SLACK from a sphere inside its grown copy: every dense sample of the
        rest is then clear of the new spheres by min_clearance + 2 verify_resolution, and the
        robot, within one resolution of a sample and one of the path, by min_clearance: near
        none of them, so the whole check would say valid. At 30 obstacles a second this check
        was 45 % of the executive node's interpreter time (py-spy, the milk demo)."""
        times, Q = path.times, path.positions
        k = max(int(np.searchsorted(times, t_from, side="right")) - 1, 0)
        if self._certified(path, k, t_from, spheres, q_now):
            self.certified += 1
            return True
        preempt = self.preempt
        inside = set()
        if q_now is not None and spheres:
            inside = set(self.enclosing(q_now, spheres))
            if inside:
                preempt = None                  # the escape's case: the whole check
                rest = np.vstack([np.asarray(q_now, float), Q[k + 1:]])
                if not self.not_deeper(rest, q_now, [spheres[i] for i in inside]):
                    return False
            spheres = [s for i, s in enumerate(spheres) if i not in inside]
        if not spheres:
            return True
        rest = Q[k:]
        if len(rest) < 2:
            return True
        try:
            scene = self.scene(spheres)
        except ValueError:
            return False
        res = self.planner.params.verify_resolution
        strict = self.planner.params.min_clearance + self.CERT_SLACK + 2.0 * res
        certifiable = self.certificate and not inside
        n = self.VALID_SEGMENT if preempt is not None else len(rest)
        for a in range(0, len(rest) - 1, n):
            if preempt is not None and preempt():
                self.preempted = True
                return True
            piece = rest[a:a + n + 1]
            if certifiable:
                v = scene.verify_path(piece, res, (strict, -np.inf, -np.inf))
                if v.person_distance > strict:
                    continue
                certifiable = False
                if v.person_distance <= 0.0:
                    return False
            v = scene.verify_path(piece, res, (0.0, -np.inf, -np.inf))
            if v.person_distance <= 0.0:
                return False
        if certifiable:
            self._cert = (path, k, sphere_arrays(spheres)[:2])
        return True

    def _certified(self, path, k, t_from, spheres, q_now):
        """valid's certificate: True when it answers this check (see there)."""
        c = self._cert
        if not self.certificate or c is None or c[0] is not path or k < c[1]:
            return False
        if not spheres:
            return True
        if q_now is not None:
            P = np.asarray(path.positions, float)
            q_path = np.array([np.interp(t_from, path.times, P[:, j]) for j in range(P.shape[1])])
            moved = self.planner.robot.segment_motion(np.vstack([q_path, np.asarray(q_now, float)]))
            if float(moved[0]) > self.planner.params.verify_resolution:
                return False
        try:
            centres, radii = sphere_arrays(spheres)[:2]
        except ValueError:
            return False
        ref_c, ref_r = c[2]
        gap = (np.linalg.norm(centres[:, None, :] - ref_c[None, :, :], axis=2)
               + radii[:, None] - ref_r[None, :])
        return bool(np.all(gap.min(axis=1) <= self.CERT_SLACK))


# A plan that timed out with nobody in the workspace (no spheres) is retried with twice the
# time limit, up to PATIENCE_MAX times it: the robot holds still meanwhile and there is nothing
# to react to, while on a loaded machine a 1.5 s wall-clock limit left the banana's transport
# 0.4 s of CPU and it failed on every retry (it needs ~1.5 s of CPU). With a person present the
# limit stays as set: the executive must stay free to react.
PATIENCE_MAX = 4.0


class LibraryPlanner(_Checker):
    """chomp_lite.Planner in this process (the benchmark, or a node without the service)."""

    def __init__(self, planner=None, time_limit=None, escape=True):
        super().__init__(planner or Planner())
        self.time_limit = time_limit
        self.escape_start = escape
        self._patience = {}         # goal -> factor on time_limit (see PATIENCE_MAX)

    def _limit(self, goal, spheres):
        """(time limit for this plan, the goal's key when patience applies)."""
        if spheres or not self.time_limit:
            return self.time_limit, None
        key = tuple(np.round(np.asarray(goal, float), 3))
        return self.time_limit * self._patience.get(key, 1.0), key

    def _learn(self, key, r):
        if key is None:
            return
        if r.success:
            self._patience.pop(key, None)
        elif r.code is PlanFailure.TIMEOUT:
            self._patience[key] = min(PATIENCE_MAX, 2.0 * self._patience.get(key, 1.0))

    def plan(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        """`prepared`: waypoints planned ahead (hrc_demo.prepared), a warm start here."""
        if warm_start is None:
            warm_start = prepared
        limit, key = self._limit(goal, spheres)
        r = self.planner.plan(start, goal, spheres=spheres, boxes=boxes, exclude_static=tuple(ignore),
                              warm_start=warm_start, time_limit=limit)
        self._learn(key, r)
        reason, escape = "ok", False
        if not r.success and self.escape_start and spheres and \
                r.code is PlanFailure.START_IN_COLLISION_PERSON:
            inside = set(self.enclosing(start, spheres))
            keep = [s for i, s in enumerate(spheres) if i not in inside]
            if len(keep) < len(spheres):
                t_first = r.planning_time
                r = self.planner.plan(start, goal, spheres=keep, boxes=boxes,
                                      exclude_static=tuple(ignore), time_limit=self.time_limit)
                r.planning_time += t_first
                reason = f"escape: {len(spheres) - len(keep)} spheres around the start left out"
                escape = True
                if r.success and not self.not_deeper(r.trajectory, start,
                                                     [spheres[i] for i in sorted(inside)]):
                    return _deeper(r.planning_time)
        if not r.success:
            return _failed(r)
        return Plan(True, _path_of(r), reason, r.planning_time, r.min_clearance, escape=escape)

    def plan_now(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        """Everything is in this process already."""
        return self.plan(start, goal, spheres, ignore, boxes, warm_start, prepared)


class ServicePlanner(_Checker):
    """The planner_node's PlanTrajectory service for plans, the library for checks.

    The service request has no field for objects to leave out nor for a warm start, so a motion
    whose goal touches an object (the descent to a grasp, the lift) and a replan warm-started
    from the motion it repairs go to the library planner in this process (same code, same
    checks); the rest to the service. Without the service, everything is planned in-process.
    Inside `with planner.in_process():` (the node's handling of a reaction) every plan is made in
    this process too: the same library, no service round trip (master lookup, connection,
    request and reply) on the reaction's path."""

    def __init__(self, service="/plan_trajectory", time_limit=0.2):
        import rospy
        from bi_msgs.srv import PlanTrajectory
        super().__init__(Planner())
        self.rospy = rospy
        self.time_limit = time_limit
        self.proxy = rospy.ServiceProxy(service, PlanTrajectory, persistent=False)
        self.service = service
        self.local = LibraryPlanner(self.planner, time_limit)
        self._in_process = 0
        self._prepare_proxy = None  # the preparing thread's (see prepare)
        self.preempt = None         # see valid()
        self.preempted = False

    class _InProcess:
        def __init__(self, owner):
            self.owner = owner

        def __enter__(self):
            self.owner._in_process += 1
            return self.owner

        def __exit__(self, *exc):
            self.owner._in_process -= 1

    def in_process(self):
        """Plans made inside this `with` block skip the service (blocks may nest)."""
        return self._InProcess(self)

    def plan_now(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        """In this process, no service round trip (master lookup, connection): for the
        executive's reaction that replaces a blocked plan (Executive._wait_clear)."""
        if warm_start is None:
            return self._line_first(start, goal, spheres, ignore, boxes, prepared)
        return self.local.plan(start, goal, spheres, ignore, boxes, warm_start)

    def _goal_blocked(self, scene, start, goal):
        """A failed Plan when the goal, and not the start, is inside the person's obstacle, from
        the reaction's shared scene (the person's distance does not depend on the static
        objects left out): the demo's claim often finds the next pre-grasp inside the reaching
        arm's obstacle, and chomp_lite would build a scene of its own to say so. None
        otherwise (the start's case is the planner's: the escape)."""
        v = self.check_config(scene, goal)       # the goal alone first: one check
        if v.person_distance > 0.0:
            return None
        if self.check_config(scene, start).person_distance <= 0.0:
            return None
        return Plan(False, reason=f"goal in collision: {v.link} is inside the person's obstacle "
                    f"'{v.obstacle}' (signed distance {v.person_distance:.3f} m)",
                    code=PlanFailure.GOAL_IN_COLLISION_PERSON)

    def _line_first(self, start, goal, spheres, ignore, boxes, prepared=None):
        """A reaction's plan with no warm start. A goal inside the person's obstacle fails at
        once (_goal_blocked). Waypoints prepared ahead (`prepared`, from another start: they are
        moved onto this one) come first, offered to chomp_lite as a warm start when their
        waypoints clear the person as its check requires (min_clearance, lowered to just
        under an end that is closer; ~1 ms to find out): it returns them
        with no iteration when they pass the dense check against the obstacle of now, else
        optimises from them. Without them, or when they are too close to the person or fail:
        the straight joint-space line is offered to
        chomp_lite as one (it returns it with no iteration when it passes the dense check);
        taken only when it also clears the person by collision_clearance (the distance within
        which CHOMP's obstacle cost pushes: no less margin from the person than CHOMP aims for;
        the static world by the planner's verified clearance, as every result), else the
        optimised result, or the normal plan (self.local, with its escape) when the line was
        accepted closer to the person than that or the start is in collision."""
        line = np.vstack([np.asarray(start, float), np.asarray(goal, float)])
        margin = self.planner.params.collision_clearance
        t_first = 0.0
        if spheres:
            try:
                blocked = self._goal_blocked(self.scene(spheres), start, goal)
            except ValueError:
                blocked = None                  # the planner names the bad sphere
            if blocked is not None:
                return blocked
        line_clear = None
        if prepared is not None and spheres:
            # the line first when it clears the margin (the wait at home, usually): taken with
            # no iteration, as fast as the prepared path and ~2 ms of gating cheaper
            try:
                line_clear = self.scene(spheres).check(
                    np.linspace(line[0], line[1], 8), (margin, np.inf, np.inf)).person_distance >= margin
            except ValueError:
                line_clear = False
            if line_clear:
                prepared = None
        if prepared is not None:
            # planned by CHOMP around the obstacle the claim brings (prepared.claim_spheres), so
            # gated at the check's own clearance, not the line's margin (CHOMP's results keep
            # ~3.5 cm: the margin turned every prepared plan away)
            W = np.vstack([line[0], np.asarray(prepared, float)[1:-1], line[1]])
            try:
                d, need = np.inf, 0.0
                if spheres:
                    # the planner's requirement: min_clearance, lowered to just under an end
                    # already closer (Planner.requirements; the demo's next pre-grasp is often
                    # at the edge of the claim's obstacle)
                    sc = self.scene(spheres)
                    d_ends = sc.check(line).person_distance
                    need = min(self.planner.params.min_clearance, 0.999 * d_ends)
                    d = sc.check(W[1:-1], (need, np.inf, np.inf)).person_distance
            except ValueError:
                d = -np.inf
            if d > need:
                r = self.planner.plan(start, goal, spheres=spheres, boxes=boxes,
                                      exclude_static=tuple(ignore), warm_start=W,
                                      time_limit=self.time_limit)
                if r.success:
                    return Plan(True, _path_of(r), "prepared" if r.iterations == 0 else
                                "optimised from the prepared", r.planning_time, r.min_clearance)
                t_first = r.planning_time
        if spheres:
            # the line's waypoints first (~1 ms): one closer to the person than the margin
            # and the line cannot be taken, so the planner need not check it densely (~6 ms)
            if line_clear is None:
                try:
                    line_clear = self.scene(spheres).check(
                        np.linspace(line[0], line[1], 8),
                        (margin, np.inf, np.inf)).person_distance >= margin
                except ValueError:
                    line_clear = False
            if not line_clear:
                out = self.local.plan(start, goal, spheres, ignore, boxes, None)
                out.planning_time += t_first
                return out
        r = self.planner.plan(start, goal, spheres=spheres, boxes=boxes,
                              exclude_static=tuple(ignore), warm_start=line,
                              time_limit=self.time_limit)
        r.planning_time += t_first
        straight = r.success and r.iterations == 0
        if r.success and (not straight
                          or r.person_clearance >= margin):
            return Plan(True, _path_of(r), "straight line" if straight else "ok",
                        r.planning_time, r.min_clearance)
        if not r.success and r.code not in START_BLOCKED:
            return _failed(r)
        out = self.local.plan(start, goal, spheres, ignore, boxes, None)
        out.planning_time += r.planning_time
        return out

    def plan(self, start, goal, spheres, ignore=(), boxes=(), warm_start=None, prepared=None):
        if self._in_process and warm_start is None:
            return self._line_first(start, goal, spheres, ignore, boxes, prepared)
        if warm_start is None:
            warm_start = prepared
        if ignore or warm_start is not None or self._in_process:
            # the request has no field for left-out objects nor for a warm start (and a
            # reaction skips the round trip): in-process
            return self.local.plan(start, goal, spheres, ignore, boxes, warm_start)
        try:
            resp = self._request(self.proxy, start, goal, spheres, boxes)
        except LookupError:
            # no planner node: the same library in this process (checked plans only either way)
            if not getattr(self, "_warned", False):
                self.rospy.logwarn(f"executive: planner service {self.service} not available: "
                                   "planning in-process with chomp_lite")
                self._warned = True
            return self.local.plan(start, goal, spheres, ignore, boxes, warm_start)
        except (self.rospy.ServiceException, self.rospy.ROSException) as exc:
            # the service broke mid-call: the same library here (checked plans either way)
            self.rospy.logwarn(f"executive: planner service {self.service}: {exc}: planning "
                               "in-process")
            return self.local.plan(start, goal, spheres, ignore, boxes, warm_start)
        if not resp.success:
            if PlanFailure(resp.code) in START_BLOCKED and spheres:
                return self.local.plan(start, goal, spheres, ignore, boxes)   # escape
            return _failed(resp)
        import bi_conversions as conv
        try:
            path = conv.path_from_joint_trajectory(resp.trajectory, self.planner.joint_names,
                                                   f"{self.service} trajectory")
        except TrajectoryError as exc:
            self.rospy.logwarn(f"executive: {exc}: planning in-process")
            return self.local.plan(start, goal, spheres, ignore, boxes, warm_start)
        return Plan(True, path, "ok", resp.planning_time, resp.min_clearance)

    def _request(self, proxy, start, goal, spheres, boxes):
        """One PlanTrajectory call; LookupError when the service is not there (0.5 s wait)."""
        import bi_conversions as conv
        from bi_msgs.msg import VirtualObstacle
        ob = VirtualObstacle(kind=VirtualObstacle.KIND_ELLIPSOID if spheres else VirtualObstacle.KIND_NONE)
        ob.header.frame_id = "base_link"
        ob.spheres = conv.sphere_msgs(spheres)
        try:
            proxy.wait_for_service(timeout=0.5)
        except self.rospy.ROSException as exc:
            raise LookupError(str(exc)) from None
        return proxy(joint_names=list(self.planner.joint_names),
                     start=list(map(float, start)), goal=list(map(float, goal)),
                     obstacles=[ob] if spheres else [], boxes=_boxes(boxes),
                     max_planning_time=float(self.time_limit or 0.0))

    def prepare(self, start, goal, spheres):
        """A plan made ahead (hrc_demo.prepared), through the planner service only: its CPU is
        the planner node's, not this interpreter's, so a reaction running meanwhile in this
        process does not share it. The world is the whole tabletop (the request cannot leave
        the goal's object out), a superset of what the approach's plan leaves in, so the
        waypoints are a fair start for it; they are only a warm start: the plan that uses them
        verifies them again (Planner.plan). Returns the waypoints (K, 6), or None (no service,
        a failed plan, a bad reply). Called from the preparing thread: its own proxy."""
        if self._prepare_proxy is None:
            from bi_msgs.srv import PlanTrajectory
            self._prepare_proxy = self.rospy.ServiceProxy(self.service, PlanTrajectory,
                                                          persistent=False)
        try:
            resp = self._request(self._prepare_proxy, start, goal, spheres, ())
        except (LookupError, self.rospy.ServiceException, self.rospy.ROSException):
            return None
        if not resp.success:
            return None
        import bi_conversions as conv
        try:
            path = conv.path_from_joint_trajectory(resp.trajectory, self.planner.joint_names,
                                                   f"{self.service} trajectory")
        except TrajectoryError:
            return None
        return np.asarray(path.positions, float)


def _boxes(boxes):
    from bi_msgs.msg import CollisionBox
    out = []
    for i, (c, size) in enumerate(boxes):
        b = CollisionBox(name=f"carried_clearance[{i}]")
        b.pose.position.x, b.pose.position.y, b.pose.position.z = (float(v) for v in c)
        b.pose.orientation.w = 1.0
        b.size.x, b.size.y, b.size.z = (float(v) for v in size)
        out.append(b)
    return out
