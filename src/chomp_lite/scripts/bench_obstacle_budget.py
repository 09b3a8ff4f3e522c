#!/usr/bin/env python3
"""Planning time with many obstacles, with and without the obstacle budget.

    bin/ws-env python src/chomp_lite/scripts/bench_obstacle_budget.py [--counts 2000 10000]

The person of milk_to_cereal_person_banana again as N small spheres scattered inside its own
spheres, then N small boxes behind the robot (x in [-1.5, -1] m); prints, per N and budget, the
result, the wall time against the 0.5 s limit and the number of obstacles the planner worked
with. A benchmark, not a test: times depend on load."""
import argparse
import os
import time

import numpy as np

from chomp_lite.parameters import ChompParameters
from chomp_lite.planner import Planner
from chomp_lite.scenarios import load_scenarios

SCENARIOS = os.path.join(os.path.dirname(__file__), "..", "config", "scenarios.yaml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--counts", type=int, nargs="+", default=[2000, 10000])
    args = ap.parse_args()
    sc = {s.name: s for s in load_scenarios(SCENARIOS)}["milk_to_cereal_person_banana"]
    person, boxes = sc.spheres_and_boxes(0)
    for budget in (ChompParameters().max_obstacle_spheres, 10 ** 9):
        planner = Planner(ChompParameters(max_obstacle_spheres=budget))
        for n in args.counts:
            rng = np.random.default_rng(0)
            spheres = [(person[i % len(person)].center + rng.normal(0, 0.3 * person[i % len(person)].radius, 3),
                        0.5 * person[i % len(person)].radius) for i in range(n)]
            t = time.perf_counter()
            r = planner.plan(sc.start, sc.goal, spheres, boxes)
            dt = time.perf_counter() - t
            used = len(planner.build_scene(spheres, boxes).obstacles.items)
            print(f"spheres {n:6d}  budget {'none' if budget == 10 ** 9 else budget:>4}  "
                  f"{'ok' if r.success else r.code.name:16s} {dt:6.3f} s (limit "
                  f"{planner.params.planning_time_limit} s)  obstacles used {used}")
    for budget in (ChompParameters().max_extra_boxes, 10 ** 9):
        planner = Planner(ChompParameters(max_extra_boxes=budget))
        for n in args.counts:
            rng = np.random.default_rng(0)
            extra = [((rng.uniform(-1.5, -1.0), rng.uniform(-1, 1), rng.uniform(0, 1)), (0.02, 0.02, 0.02))
                     for _ in range(n)]
            t = time.perf_counter()
            r = planner.plan(sc.start, sc.goal, person, list(boxes) + extra)
            dt = time.perf_counter() - t
            used = len(planner.build_scene(person, list(boxes) + extra).obstacles.items)
            print(f"boxes   {n:6d}  budget {'none' if budget == 10 ** 9 else budget:>4}  "
                  f"{'ok' if r.success else r.code.name:16s} {dt:6.3f} s (limit "
                  f"{planner.params.planning_time_limit} s)  obstacles used {used}")


if __name__ == "__main__":
    main()
