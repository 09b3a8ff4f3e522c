"""The planner: input checks, CHOMP with restarts and warm starts, dense FCL verification, timing.

    planner = Planner()                        # UR5 of ur5_description, the paper's tabletop
    result = planner.plan(start, goal, spheres=[(center, radius), ...], boxes=[BoxObstacle, ...],
                          warm_start=previous_result.trajectory)

``plan`` never raises on bad input: it returns PlanResult(success=False, reason=...) naming the
cause. A result is a success only after the dense FCL check of the whole trajectory (every
sample such that no point of the arm moves more than ``verify_resolution`` m between samples) found every clearance met.
"""

import itertools
import time
from dataclasses import dataclass, field

import numpy as np

import bi_tabletop as tabletop
from .chomp import Metric, initial_trajectory, optimize, warm_interior
from .collision_world import RobotCollision, Scene
from .failures import PlanFailure, in_collision, out_of_limits
from .initializations import sampled_via_inits, via_inits
from .geometry import BoxObstacle, ObstacleSet
from .kinematics import Kinematics
from .obstacle_budget import box_obstacles, boxes_within_budget, within_budget
from .obstacle_cost import ObstacleCost
from .parameters import ChompParameters
from .shortening import path_length, shrink
from .timing import time_parameterize

VIA_IK_ITERATIONS = 20     # an unconverged via configuration is still a start
LIMIT_TOLERANCE = 1e-6     # rad, a start this far outside a limit is clipped, not rejected
RESUME = object()          # portfolio entry: continue the paused straight line


@dataclass
class PlanResult:
    success: bool
    reason: str
    trajectory: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))   # (K, dof) rad
    times: np.ndarray = field(default_factory=lambda: np.zeros(0))             # (K,) s from start
    velocities: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))   # (K, dof) rad/s
    min_clearance: float = float("nan")      # m, FCL min over person and static obstacles
    person_clearance: float = float("nan")   # m, FCL min to the person's spheres (inf: none)
    static_clearance: float = float("nan")   # m, FCL min to table/objects/boxes
    self_distance: float = float("nan")      # m, FCL min between arm links
    iterations: int = 0                      # CHOMP iterations over all attempts
    attempts: int = 0                        # initialisations tried (1 + restarts)
    planning_time: float = 0.0               # s
    warm_started: bool = False
    joint_names: tuple = ()
    code: PlanFailure = PlanFailure.NONE     # why it failed (NONE on success); see failures.py
    initialization: str = ""                 # the initial path of the result: warm, straight,
                                             # over/left/right/retract, sampled, restart

    @property
    def path_length(self):
        """Joint-space path length (rad, Euclidean over the joints)."""
        return path_length(self.trajectory)


def _vector(x, name, dof, joint_names):
    try:
        v = np.asarray(x, float).reshape(-1)
    except (TypeError, ValueError):
        return None, f"{name} is not a list of numbers: {x!r}"
    if v.shape != (dof,):
        return None, f"{name} has {v.size} values, expected {dof} ({', '.join(joint_names)})"
    bad = [joint_names[i] for i in np.nonzero(~np.isfinite(v))[0]]
    if bad:
        return None, f"{name} contains NaN or infinite values at {', '.join(bad)}"
    return v, None


class Planner:
    """CHOMP planner for the UR5 on the tabletop (or any static boxes given)."""

    def __init__(self, params=None, kinematics=None, static_boxes=None):
        self.params = (params or ChompParameters()).validate()
        self.kin = kinematics or Kinematics()
        self.robot = RobotCollision(self.kin, self.params.sphere_spacing)
        if static_boxes is None:
            static_boxes = [BoxObstacle(c, s, name=n, group="static") for n, c, s in tabletop.static_boxes()]
        self.static_boxes = list(static_boxes)
        self._metrics = {}
        self._rng = np.random.default_rng(self.params.seed)

    def reseed(self, seed):
        """Restart the generator of the restarts' perturbations (a benchmark episode that must
        not depend on how many plans the episodes before it made)."""
        self._rng = np.random.default_rng(seed)

    @property
    def joint_names(self):
        return self.kin.joint_names

    def metric(self, n):
        if n not in self._metrics:
            self._metrics[n] = Metric(n, self.params.ridge_factor)
        return self._metrics[n]

    # ------------------------------------------------------------------ scene
    def build_scene(self, spheres=(), boxes=(), exclude_static=()):
        """Scene of the static world (minus excluded names) plus person spheres and extra boxes.

        spheres: SphereObstacle or (center, radius); boxes: BoxObstacle or (center, size[, R]).
        More than `max_obstacle_spheres` spheres or `max_extra_boxes` boxes are merged into
        enclosing ones (obstacle_budget.py).
        Raises ValueError naming the bad item."""
        # validated in bulk, merged conservatively above the budget (obstacle_budget.py): the
        # planner's time grows with the number of obstacles, its limit does not
        sph = within_budget(spheres, self.params.max_obstacle_spheres)
        bx = []
        known = {b.name for b in self.static_boxes}
        for n in exclude_static:
            if n not in known:
                raise ValueError(f"exclude_static: unknown static object '{n}' (known: {sorted(known)})")
        for b in self.static_boxes:
            if b.name not in exclude_static:
                bx.append(b)
        # the static world as it is; the boxes given, validated in bulk and merged above
        # their budget
        bx += boxes_within_budget(box_obstacles(boxes), self.params.max_extra_boxes)
        return Scene(self.robot, ObstacleSet(sph, bx))

    def requirements(self, *ends):
        """(person, static, self) clearances a path must keep, given the endpoints' checks: the
        parameters, lowered to just under an endpoint that is already closer than them."""
        p = self.params
        return (min([p.min_clearance] + [0.999 * e.person_distance for e in ends]),
                min([p.static_clearance] + [0.999 * e.static_distance for e in ends]),
                min([p.self_clearance] + [0.999 * e.self_distance for e in ends]))

    # ------------------------------------------------------------------ initialisations
    def _portfolio(self, q0, q1, base, warm_xi, scene, cost, metric):
        """The initial paths in the order they are optimised, as (label, interior waypoints,
        chomp.optimize's keyword arguments), lazily (later ones are only built when the
        earlier ones failed): the warm start, the straight line, the via paths over / around /
        retracted from the person's obstacle (lowest sphere-model cost first), the sampled via
        paths (fallback), then smooth random perturbations of the line.

        The line first gets ``straight_budget`` iterations, less when its pace says it will not
        clear within ``straight_horizon`` more: a line not clear by then mostly ends in a local
        minimum (the via paths clear in a few), so the vias come next and the line is resumed
        (``RESUME``) where it stopped if they all fail."""
        p = self.params
        n, dof = base.shape
        if warm_xi is not None:
            yield "warm", warm_xi, {}
        if not p.homotopy_inits:
            yield "straight", base, {}
        else:
            # the straight line and the via paths, the least deep in the obstacles first (the
            # straight line first on a tie)
            # (portfolio_order "straight-first": the line alone first, the vias only if it fails)
            first = p.portfolio_order == "straight-first"
            person = [s for s in scene.obstacles.spheres if s.group != "static"]
            handover = {}
            if first and person:
                if 0 < p.straight_budget < p.max_iterations:
                    handover["iterations"] = p.straight_budget
                if p.straight_horizon > 0:
                    handover["horizon"] = p.straight_horizon
            if first:
                yield "straight", base, handover
            scored = []
            for i, (label, xi) in enumerate(([] if first else [("straight", base)]) + via_inits(
                    self.kin, q0, q1, scene.obstacles.spheres, n, ik_iterations=VIA_IK_ITERATIONS)):
                c, slack = cost.value(np.vstack([q0, xi, q1]))     # no gradient needed
                scored.append((-min(slack, 0.0), c, i, label, xi))
            for _, _, _, label, xi in sorted(scored, key=lambda t: t[:3]):
                yield label, xi, {}
            if handover:
                yield "straight", RESUME, {}
        if p.sampled_fallback:
            for label, xi in sampled_via_inits(q0, q1, n, cost, self._rng, self.kin.lower, self.kin.upper,
                                               count=p.sampled_fallback):
                yield label, xi, {}
        if p.enable_failure_recovery:
            for _ in range(p.max_recovery_attempts):
                z = self._rng.standard_normal((n, dof))
                xi = base + p.restart_noise * (metric.noise_factor @ z)
                yield "restart", np.clip(xi, self.kin.lower, self.kin.upper), {}

    def _shortened(self, xi, q0, q1, line, cost, scene, thresholds, passes):
        """(trajectory, verification) of the clear result xi shrunk toward the straight line
        (shortening.shrink) when the shrunk path passes the dense check; (None, None) when
        shortening is off, finds nothing shorter in the sphere model, or fails that check (the
        caller then verifies xi itself)."""
        if not self.params.shorten_steps:
            return None, None
        xs, a = shrink(xi, line, cost.config_slack, self.params.shorten_steps)
        if a >= 1.0:
            return None, None
        traj = np.vstack([q0, xs, q1])
        v = scene.verify_path(traj, self.params.verify_resolution, thresholds, adaptive=True)
        return (traj, v) if passes(v) else (None, None)

    # ------------------------------------------------------------------ plan
    def plan(self, start, goal, spheres=(), boxes=(), warm_start=None, exclude_static=(),
             time_limit=None):
        t0 = time.perf_counter()
        p = self.params
        dof = self.kin.dof
        names = self.kin.joint_names

        def fail(code, reason, **kw):
            return PlanResult(False, reason, planning_time=time.perf_counter() - t0,
                              joint_names=names, code=code, **kw)

        q0, err = _vector(start, "start", dof, names)
        if err:
            return fail(PlanFailure.BAD_INPUT, err)
        q1, err = _vector(goal, "goal", dof, names)
        if err:
            return fail(PlanFailure.BAD_INPUT, err)
        for label, q in (("start", q0), ("goal", q1)):
            lo = q < self.kin.lower - LIMIT_TOLERANCE
            hi = q > self.kin.upper + LIMIT_TOLERANCE
            if np.any(lo | hi):
                j = int(np.nonzero(lo | hi)[0][0])
                return fail(out_of_limits(label), f"{label} outside joint limits: {names[j]} = {q[j]:.4f} rad not in "
                            f"[{self.kin.lower[j]:.4f}, {self.kin.upper[j]:.4f}]"
                            + (" (goal unreachable)" if label == "goal" else ""))
        q0 = np.clip(q0, self.kin.lower, self.kin.upper)
        q1 = np.clip(q1, self.kin.lower, self.kin.upper)
        try:
            scene = self.build_scene(spheres, boxes, exclude_static)
        except ValueError as exc:
            return fail(PlanFailure.BAD_OBSTACLE, f"bad obstacle: {exc}")
        if warm_start is not None:
            W = np.asarray(warm_start, float)
            if W.ndim != 2 or W.shape[1] != dof or len(W) < 2 or not np.all(np.isfinite(W)):
                return fail(PlanFailure.BAD_INPUT, f"warm_start must be a finite (M >= 2, {dof}) array, got shape {W.shape}")

        # endpoints must be collision-free; a start closer than required relaxes the requirement
        # (both in one check; one by one only to name the one in collision)
        checks = [scene.check(np.vstack([q0, q1]), (0.0, 0.0, 0.0))]
        v = checks[0]
        for label, q in (("start", q0), ("goal", q1)) if min(v.min_distance, v.self_distance) <= 0 else ():
            v = scene.check(q, (0.0, 0.0, 0.0))
            if v.person_distance <= 0:
                return fail(in_collision(label, "person"), f"{label} in collision: {v.link} is inside the person's obstacle "
                            f"'{v.obstacle}' (signed distance {v.person_distance:.3f} m); the obstacle "
                            f"encloses the {label} configuration" , min_clearance=v.min_distance)
            if v.static_distance <= 0:
                return fail(in_collision(label, "static"), f"{label} in collision: {v.link} penetrates '{v.obstacle}' "
                            f"(signed distance {v.static_distance:.3f} m)" +
                            (" (goal unreachable)" if label == "goal" else ""),
                            min_clearance=v.min_distance)
            if v.self_distance <= 0:
                return fail(in_collision(label, "self"), f"{label} in self-collision (link distance {v.self_distance:.3f} m)")
        need_person, need_static, need_self = self.requirements(*checks)
        thresholds = (need_person, need_static, need_self)
        n = p.num_waypoints

        def success(traj, v, iterations, attempts, warm, label):
            times, vel = time_parameterize(traj, p.velocity_scaling * self.kin.max_velocity,
                                           p.acceleration_limit)
            return PlanResult(True, "ok", traj, times, vel, v.min_distance, v.person_distance,
                              v.static_distance, v.self_distance, iterations, attempts,
                              time.perf_counter() - t0, warm, names, initialization=label)

        def passes(v):
            return (v.person_distance > need_person and v.static_distance > need_static
                    and v.self_distance > need_self)

        warm_xi = None
        if warm_start is not None:
            # the previous trajectory moved onto the new start: if it still passes the dense
            # check against the moved obstacle it is the answer, with no iteration at all
            warm_xi = warm_interior(warm_start, q0, q1, n)
            traj = np.vstack([q0, warm_xi, q1])
            v = scene.verify_path(traj, p.verify_resolution, thresholds, adaptive=True)
            if passes(v):
                return success(traj, v, 0, 1, True, "warm")

        person = np.array([o.group != "static" for o in scene.obstacles.items], bool)
        offsets = np.where(person, need_person, need_static) + p.optimizer_margin
        cost = ObstacleCost(scene, offsets, need_self,
                            p.collision_clearance, p.self_collision_weight)
        cost.set_endpoint_floor(q0, q1)
        metric = self.metric(n)
        limit = p.planning_time_limit if not time_limit else float(time_limit)
        deadline = t0 + limit
        base = initial_trajectory(q0, q1, n, p.trajectory_initialization_method)
        line = base if p.trajectory_initialization_method == "linear" else initial_trajectory(q0, q1, n)
        iterations, best, tried = 0, None, 0
        found = []       # verified results (path length, k, trajectory, verification, label)

        def shortest():
            length, k, traj, v, label = min(found, key=lambda f: (f[0], f[1]))
            return success(traj, v, iterations, tried, label == "warm", label)

        portfolio = self._portfolio(q0, q1, base, warm_xi, scene, cost, metric)
        paused = None       # the line where its budget stopped it (resumed after the vias)
        for k in itertools.count():
            if k > 0 and time.perf_counter() > deadline:
                break
            label, xi, opts = next(portfolio, (None, None, None))
            if label is None:
                break
            if xi is RESUME:
                if paused is None:
                    continue
                (xi, used), paused = paused, None
                opts = {"iterations": max(p.max_iterations - used, 1)}
            xi, its, clear, slack = optimize(xi, q0, q1, cost, metric, p, self.kin.lower,
                                             self.kin.upper, deadline, **opts)
            iterations += its
            tried = k + 1
            if not clear and label == "straight" and opts:
                paused = (xi, its)      # handed over: resumed after the vias
            if not clear:
                if best is None or slack > best[0]:
                    best = (slack, f"attempt {k + 1} ({label}) ended {-slack * 100:.1f} cm short of the clearances")
                continue
            traj, v = self._shortened(xi, q0, q1, line, cost, scene, thresholds, passes)
            if v is None:
                traj = np.vstack([q0, xi, q1])
                v = scene.verify_path(traj, p.verify_resolution, thresholds, adaptive=True)
            if passes(v):
                found.append((path_length(traj), k, traj, v, label))
                if len(found) >= p.portfolio_best_of or label == "warm":
                    return shortest()
                continue
            best = (-1.0, f"attempt {k + 1} ({label}) failed the dense FCL check: {v.link} vs "
                          f"'{v.obstacle}' at {v.min_distance:.3f} m, self {v.self_distance:.3f} m")
        if found:
            return shortest()
        timed_out = time.perf_counter() > deadline
        return fail(PlanFailure.TIMEOUT if timed_out else PlanFailure.NO_VERIFIED_PATH,
                    "no verified trajectory" + (f" within the planning time limit {limit:.3f} s"
                                                if timed_out else f" after {tried} attempts")
                    + (f"; best: {best[1]}" if best else ""), iterations=iterations, attempts=tried)
