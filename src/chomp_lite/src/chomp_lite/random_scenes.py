"""Random planning scenes nobody picked: the generator behind ``chomp-bench --random``.

    from chomp_lite.random_scenes import random_scenes, scene_planner
    planner = scene_planner(tabletop=False)           # the table only, or the paper's tabletop
    for sc in random_scenes(planner, 10, seed=3):     # RandomScene (a scenarios.Scenario)
        spheres, boxes = sc.spheres_and_boxes(0)
        r = planner.plan(sc.start, sc.goal, spheres, boxes)

A scene is drawn as a tabletop task would use the arm: start and goal are tcp poses over the
table (radius 0.3-0.75 m from the base, -80..80 deg about it, 6-45 cm above the top, gripper
pointing down with a random yaw), solved by IK from the home configuration turned toward them,
elbow up (the elbow above the shoulder); kept when collision-free with margin (static >= 2 cm,
self >= 4 mm) and at least 25 cm apart. The person's wrist-to-target ellipsoid (the paper's
virtual obstacle, through ur5_virtual_obstacle) is then placed across the arm's straight
joint-space path: a point of the arm (tcp, wrist or forearm) at a random fraction of that path
is put on the reach line, whose direction comes from the person's side of the table (+x) and
down toward the table; the hand (the wrist end) sits 30-70 % of the reach before that point,
or, for a "hand close" scene, within the first 15 % (the hand itself at the arm). A scene is
kept when the ellipsoid cuts the straight path (FCL distance < 0 along it) and start and goal
keep at least 5 cm from every obstacle (4 cm for hand-close scenes). A third of the scenes get
a second ellipsoid (the other hand) placed the same way at another fraction. Each scene moves:
before replan i every wrist advances i x 2 cm toward its target (the bench's warm replans).

Whether a scene is solvable is not decided here: the benchmark runs CHOMP and OMPL on it and
counts a scene that neither solves as dropped.
"""

from dataclasses import dataclass, field

import numpy as np

import bi_tabletop as tt
from .geometry import BoxObstacle
from .planner import Planner
from .scenarios import Scenario, ellipsoid_spheres

END_CLEARANCE = 0.05             # m, endpoints to the person's obstacles (shipped scenarios' rule)
END_CLEARANCE_HAND_CLOSE = 0.04
STATIC_MARGIN = 0.02             # m, endpoints to the table/objects
SELF_MARGIN = 0.004            # m (some link pairs sit 6.5 mm apart by design)
MIN_TCP_DISTANCE = 0.25          # m between start and goal tcp
ARM_POINTS = ("tcp", "wrist_2_link", "forearm_link")   # where on the arm the reach line passes
WRIST_STEP = 0.02                # m per replan, toward the target


@dataclass
class RandomScene(Scenario):
    tabletop: bool = True
    hand_close: bool = False
    seed: int = 0                # the scene's own generator seed (re-draw one scene alone)
    wrist_steps: list = field(default_factory=list)   # per ellipsoid, m per replan

    def spheres_and_boxes(self, replan=0):
        """As Scenario's, each ellipsoid's wrist moved by replan x its own step."""
        moved = []
        for o, step in zip(self.obstacles, self.wrist_steps or [np.zeros(3)] * len(self.obstacles)):
            e = o["ellipsoid"]
            moved.append({"ellipsoid": {"wrist": np.asarray(e["wrist"], float) + replan * np.asarray(step),
                                        "target": e["target"]}})
        return Scenario(self.name, self.start, self.goal, moved).spheres_and_boxes(0)

    @property
    def n_obstacles(self):
        return len(self.obstacles)

    @property
    def category(self):
        """Keys of the failure breakdown."""
        return {"tabletop": self.tabletop, "obstacles": self.n_obstacles, "hand_close": self.hand_close}


def scene_planner(tabletop=True, params=None, kinematics=None):
    """A Planner whose static world is the paper's tabletop, or the table alone."""
    boxes = None
    if not tabletop:
        boxes = [BoxObstacle(c, s, name=n, group="static") for n, c, s in tt.static_boxes(include=("table",))]
    return Planner(params, kinematics, static_boxes=boxes)


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def draw_configuration(planner, rng, scene=None, tries=200):
    """A collision-free, elbow-up, gripper-down configuration over the table (None if none found)."""
    kin = planner.kin
    scene = scene or planner.build_scene()
    down = tt.pregrasp_pose(tt.BOWL_NAME)[:3, :3]
    for _ in range(tries):
        r, phi = rng.uniform(0.3, 0.75), rng.uniform(-1.4, 1.4)
        T = np.eye(4)
        T[:3, :3] = _rot_z(rng.uniform(-np.pi / 2, np.pi / 2)) @ down
        T[:3, 3] = (r * np.cos(phi), r * np.sin(phi), tt.TABLE_TOP_Z + rng.uniform(0.06, 0.45))
        seed = np.array(tt.HOME_Q)
        seed[0] = phi
        q, ok = kin.ik(T, seed)
        if not ok:
            continue
        q[3:] = (q[3:] + np.pi) % (2 * np.pi) - np.pi          # wrists in [-pi, pi)
        if kin.link_pose(q, "forearm_link")[2, 3] < kin.link_pose(q, "upper_arm_link")[2, 3] + 0.1:
            continue                                            # elbow down
        v = scene.check(q, (0.0, STATIC_MARGIN, SELF_MARGIN))
        if v.static_distance > STATIC_MARGIN and v.self_distance > SELF_MARGIN:
            return q
    return None


def _reach(kin, rng, q0, q1, hand_close, avoid_s=None):
    """(wrist, target, s) of a reach line through an arm point on the straight path."""
    while True:
        s = rng.uniform(0.2, 0.8)
        if avoid_s is None or abs(s - avoid_s) > 0.2:
            break
    q = q0 + s * (q1 - q0)
    p = kin.link_pose(q, ARM_POINTS[rng.integers(len(ARM_POINTS))])[:3, 3]
    d = np.array([-1.0, rng.uniform(-0.8, 0.8), -rng.uniform(0.2, 1.2)])
    d /= np.linalg.norm(d)
    length = rng.uniform(0.25, 0.6)
    before = rng.uniform(0.0, 0.15) if hand_close else rng.uniform(0.3, 0.7)
    wrist = p - before * length * d + rng.normal(0.0, 0.02, 3)
    target = wrist + length * d
    low = tt.TABLE_TOP_Z + 0.02
    if target[2] < low:                      # stop the reach at the table top
        k = (wrist[2] - low) / max(wrist[2] - target[2], 1e-9)
        target = wrist + max(k, 0.3) * (target - wrist)
        target[2] = max(target[2], low)
    return wrist, target, s


def _ellipsoid(wrist, target):
    return {"ellipsoid": {"wrist": [round(float(v), 4) for v in wrist],
                          "target": [round(float(v), 4) for v in target]}}


def draw_scene(planner, seed, tabletop=True, two_obstacle_rate=1 / 3, hand_close_rate=0.3,
               replans=3, tries=60):
    """One RandomScene from its own seed, or None when no scene was found in ``tries`` draws."""
    rng = np.random.default_rng(seed)
    kin = planner.kin
    res = planner.params.verify_resolution
    static_scene = planner.build_scene()
    two = rng.random() < two_obstacle_rate
    close = rng.random() < hand_close_rate
    need = END_CLEARANCE_HAND_CLOSE if close else END_CLEARANCE
    for _ in range(tries):
        q0 = draw_configuration(planner, rng, static_scene)
        q1 = draw_configuration(planner, rng, static_scene)
        if q0 is None or q1 is None:
            continue
        if np.linalg.norm(kin.link_pose(q0, "tcp")[:3, 3] - kin.link_pose(q1, "tcp")[:3, 3]) < MIN_TCP_DISTANCE:
            continue
        obstacles, s_first = [], None
        for k in range(2 if two else 1):
            for _ in range(10):
                wrist, target, s = _reach(kin, rng, q0, q1, close and k == 0, s_first)
                spheres = ellipsoid_spheres(wrist, target)
                scene = planner.build_scene(spheres)
                ends = scene.check(np.vstack([q0, q1]), (need, -np.inf, -np.inf))
                if ends.person_distance < need:
                    continue
                if k == 0:
                    cut = scene.verify_path(np.vstack([q0, q1]), res, (0.0, -np.inf, -np.inf)).person_distance
                    if cut >= 0:
                        continue
                obstacles.append(_ellipsoid(wrist, target))
                s_first = s
                break
            if len(obstacles) != k + 1:
                break
        if len(obstacles) != (2 if two else 1):
            continue
        # every wrist advances toward its own target (Scenario.wrist_step is one shift for all)
        steps = [WRIST_STEP * _unit(np.subtract(o["ellipsoid"]["target"], o["ellipsoid"]["wrist"]))
                 for o in obstacles]
        return RandomScene(name="", start=q0, goal=q1, obstacles=obstacles, replans=replans,
                           tabletop=tabletop, hand_close=close, seed=int(seed), wrist_steps=steps)
    return None


def _unit(v):
    v = np.asarray(v, float)
    return v / max(np.linalg.norm(v), 1e-12)


def random_scenes(planner, n, seed=0, tabletop=True, **kw):
    """n RandomScenes (scene i drawn from seed (seed, i)); named random_<seed>_<i>, with
    '_table' or '_tabletop' and the category in the name."""
    out = []
    i = 0
    while len(out) < n:
        if i >= 20 * n + 20:
            raise RuntimeError(f"random_scenes: only {len(out)} of {n} scenes found in {i} draws")
        sc = draw_scene(planner, np.random.SeedSequence([int(seed), i]).generate_state(1)[0],
                        tabletop=tabletop, **kw)
        if sc is not None:
            sc.name = (f"random_{seed}_{i:03d}_{'tabletop' if tabletop else 'table'}_{sc.n_obstacles}obs"
                       + ("_handclose" if sc.hand_close else ""))
            out.append(sc)
        i += 1
    return out
