"""Writes the shipped benchmark scenarios (config/scenarios.yaml) from the tabletop layout.

    python -m chomp_lite.make_scenarios OUT.yaml

Robot moves: the paper's pick-and-place legs between pre-grasp poses above the objects and the
bowl (IK of tabletop.pregrasp_pose from tabletop.HOME_Q). For each leg and each object the
person may reach for, candidate wrist positions on a grid between the person and the object are
tried; a candidate is kept when the ellipsoid cuts the straight joint-space path (FCL distance
along it < 0) while start and goal keep at least 5 cm from it. The deepest cut per leg is kept,
and each kept scenario gets a moving variant (the wrist advancing 2 cm toward the target per
replan, 5 replans).
"""

import sys

import numpy as np
import yaml

import bi_tabletop as tt
from bi_cli import existing_output

from .planner import Planner
from .scenarios import ellipsoid_spheres

LEGS = (("bowl", "milk"), ("milk", "bowl"), ("bowl", "banana"), ("banana", "bowl"),
        ("bowl", "cereal"), ("cereal", "bowl"), ("milk", "cereal"), ("cereal", "milk"),
        ("home", "banana"), ("home", "milk"))


def pregrasp_configs(kin):
    seed = np.array(tt.HOME_Q)
    out = {"home": seed}
    for name in tt.OBJECT_NAMES + (tt.BOWL_NAME,):
        q, ok = kin.ik(tt.pregrasp_pose(name), seed)
        if not ok:
            raise RuntimeError(f"no IK for the pre-grasp above {name}")
        out[name] = q
    return out


def build(planner):
    Q = pregrasp_configs(planner.kin)
    res = planner.params.verify_resolution
    scenarios = []
    for a, b in LEGS:
        best = None
        for target in tt.OBJECT_NAMES:
            if target in (a, b):
                continue
            T = np.array(tt.OBJECT_POSITIONS[target])
            for dx in (0.15, 0.25, 0.35, 0.45):
                for dy in (-0.30, -0.15, 0.0, 0.15, 0.30):
                    for z in (0.25, 0.35, 0.45, 0.55):
                        w = np.array([T[0] + dx, T[1] + dy, z])
                        sph = ellipsoid_spheres(w, T)
                        scene = planner.build_scene(sph)
                        ends = scene.check(np.vstack([Q[a], Q[b]]))
                        if ends.person_distance < 0.05:
                            continue
                        d = scene.verify_path(np.vstack([Q[a], Q[b]]), res, (-np.inf,) * 3).person_distance
                        if d < 0 and (best is None or d < best[0]):
                            best = (d, target, w)
        if best is None:
            continue
        d, target, w = best
        base = {"name": f"{a}_to_{b}_person_{target}",
                "start": [round(float(v), 6) for v in Q[a]],
                "goal": [round(float(v), 6) for v in Q[b]],
                "obstacles": [{"ellipsoid": {"wrist": [round(float(v), 4) for v in w],
                                             "target": [round(float(v), 4) for v in tt.OBJECT_POSITIONS[target]]}}]}
        scenarios.append(base)
        step = np.array(tt.OBJECT_POSITIONS[target]) - w
        step = 0.02 * step / np.linalg.norm(step)
        moving = dict(base, name=base["name"] + "_moving",
                      motion={"wrist_step": [round(float(v), 4) for v in step], "replans": 5})
        scenarios.append(moving)
    return scenarios


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    force = "--force" in argv
    argv = [a for a in argv if a != "--force"]
    if len(argv) != 1:
        print("usage: python -m chomp_lite.make_scenarios OUT.yaml [--force]", file=sys.stderr)
        return 2
    refused = existing_output(argv[0], force, "scenarios file", "make_scenarios")
    if refused:
        print(refused, file=sys.stderr)
        return 2
    scs = build(Planner())
    header = ("# chomp-bench scenarios on the paper's tabletop (bi_tabletop), written by\n"
              "# `python -m chomp_lite.make_scenarios`: pick-and-place legs between pre-grasp poses\n"
              "# where the person's wrist-to-target ellipsoid cuts the straight joint-space path;\n"
              "# *_moving: the wrist advances 2 cm toward the target before each of 5 replans.\n")
    class NoAliases(yaml.SafeDumper):
        def ignore_aliases(self, data):
            return True

    with open(argv[0], "w") as f:
        f.write(header)
        yaml.dump({"scenarios": scs}, f, Dumper=NoAliases, sort_keys=False, default_flow_style=None)
    print(f"wrote {len(scs)} scenarios to {argv[0]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
