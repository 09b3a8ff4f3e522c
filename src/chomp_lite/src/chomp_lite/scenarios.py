"""Benchmark scenario files (DESIGN.md, "Planner benchmark chomp-bench").

    scenarios:
      - name: cross_left
        start: [6 joint values, rad]
        goal:  [6 joint values, rad]
        obstacles:                              # base_link frame, metres
          - sphere: {center: [x, y, z], radius: r}
          - box: {center: [x, y, z], size: [sx, sy, sz]}
          - ellipsoid: {wrist: [x, y, z], target: [x, y, z]}   # the paper's virtual obstacle
        motion: {wrist_step: [dx, dy, dz], replans: N}          # optional (chomp_lite extension)

Ellipsoids are turned into their covering spheres by ur5_virtual_obstacle (the one home of
that construction, paper III-C). ``motion`` makes a moving-obstacle variant: before replan i
(1..N) every ellipsoid's wrist and every sphere's centre is moved by i * wrist_step.
Errors raise ScenarioError naming the file, the scenario and the field.
"""

from dataclasses import dataclass, field

import numpy as np
import yaml

from .geometry import BoxObstacle, SphereObstacle


class ScenarioError(ValueError):
    pass


@dataclass
class Scenario:
    name: str
    start: np.ndarray
    goal: np.ndarray
    obstacles: list                           # dicts as in the file (validated)
    wrist_step: np.ndarray = field(default_factory=lambda: np.zeros(3))
    replans: int = 0

    def spheres_and_boxes(self, replan=0):
        """(person SphereObstacles, BoxObstacles) with the obstacles moved for replan i."""
        shift = self.wrist_step * replan
        spheres, boxes = [], []
        for i, ob in enumerate(self.obstacles):
            if "sphere" in ob:
                s = ob["sphere"]
                spheres.append(SphereObstacle(np.asarray(s["center"], float) + shift, float(s["radius"]),
                                              f"obstacles[{i}].sphere", "person"))
            elif "box" in ob:
                b = ob["box"]
                boxes.append(BoxObstacle(np.asarray(b["center"], float), np.asarray(b["size"], float),
                                         name=f"obstacles[{i}].box", group="static"))
            else:
                e = ob["ellipsoid"]
                for k, (c, r) in enumerate(ellipsoid_spheres(np.asarray(e["wrist"], float) + shift,
                                                             e["target"])):
                    spheres.append(SphereObstacle(c, r, f"obstacles[{i}].ellipsoid.sphere[{k}]", "person"))
        return spheres, boxes


def ellipsoid_spheres(wrist, target):
    """[(centre, radius)] covering the paper's wrist-target ellipsoid (ur5_virtual_obstacle)."""
    try:
        from ur5_virtual_obstacle.ellipsoid import ellipsoid_from_reach
        from ur5_virtual_obstacle.spheres import decompose
    except ImportError as exc:
        raise ScenarioError(f"ellipsoid obstacles need the ur5_virtual_obstacle package: {exc}") from None
    S = decompose(ellipsoid_from_reach(np.asarray(wrist, float), np.asarray(target, float)))
    return list(zip(np.asarray(S.centers), np.asarray(S.radii)))


def _vec(v, n, where):
    try:
        a = np.asarray(v, float).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError(f"{where}: expected {n} numbers, got {v!r}") from None
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise ScenarioError(f"{where}: expected {n} finite numbers, got {v!r}")
    return a


def load_scenarios(path):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as exc:
        raise ScenarioError(f"{path}: cannot read scenario file: {exc}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("scenarios"), list) or not doc["scenarios"]:
        raise ScenarioError(f"{path}: expected a top-level 'scenarios:' list with at least one entry")
    out, names = [], set()
    for i, sc in enumerate(doc["scenarios"]):
        where = f"{path}: scenarios[{i}]"
        if not isinstance(sc, dict):
            raise ScenarioError(f"{where}: expected a mapping")
        name = str(sc.get("name", f"scenario_{i}"))
        where = f"{path}: scenario '{name}'"
        if name in names:
            raise ScenarioError(f"{where}: duplicate name")
        names.add(name)
        for key in ("start", "goal"):
            if key not in sc:
                raise ScenarioError(f"{where}: missing '{key}'")
        start, goal = _vec(sc["start"], 6, where + " start"), _vec(sc["goal"], 6, where + " goal")
        obstacles = sc.get("obstacles") or []
        if not isinstance(obstacles, list):
            raise ScenarioError(f"{where}: 'obstacles' must be a list")
        for k, ob in enumerate(obstacles):
            w = f"{where} obstacles[{k}]"
            if not isinstance(ob, dict) or len(ob) != 1 or next(iter(ob)) not in ("sphere", "box", "ellipsoid"):
                raise ScenarioError(f"{w}: expected one of sphere:, box:, ellipsoid:")
            kind, body = next(iter(ob.items()))
            if not isinstance(body, dict):
                raise ScenarioError(f"{w}.{kind}: expected a mapping")
            if kind == "sphere":
                _vec(body.get("center"), 3, w + ".sphere.center")
                r = body.get("radius")
                if not isinstance(r, (int, float)) or not np.isfinite(r) or r <= 0:
                    raise ScenarioError(f"{w}.sphere.radius: must be a number > 0, got {r!r}")
            elif kind == "box":
                _vec(body.get("center"), 3, w + ".box.center")
                if np.any(_vec(body.get("size"), 3, w + ".box.size") <= 0):
                    raise ScenarioError(f"{w}.box.size: must be > 0")
            else:
                wr = _vec(body.get("wrist"), 3, w + ".ellipsoid.wrist")
                tg = _vec(body.get("target"), 3, w + ".ellipsoid.target")
                if np.linalg.norm(wr - tg) < 1e-6:
                    raise ScenarioError(f"{w}.ellipsoid: wrist and target coincide")
        motion = sc.get("motion") or {}
        step = _vec(motion.get("wrist_step", [0, 0, 0]), 3, where + " motion.wrist_step")
        replans = motion.get("replans", 0)
        if not isinstance(replans, int) or replans < 0:
            raise ScenarioError(f"{where}: motion.replans must be an integer >= 0, got {replans!r}")
        out.append(Scenario(name, start, goal, obstacles, step, replans))
    return out
