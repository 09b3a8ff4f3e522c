#!/usr/bin/env python3
"""Benchmark: the executive's obstacle check (hrc_demo.planning._Checker.valid) at the camera's
rate, with its certificate and without it (the peer: every check made), in the same run.

The person's wrist comes from the default dataset's test takes (camera frame -> base frame by
the scene's camera pose), one obstacle per frame as obstacle_node decides it
(ur5_virtual_obstacle.policy: the hand sphere, then the ellipsoid to the take's target once the
intent is confident, here from 30 % of the take on). Meanwhile the robot follows its approach
from home to another object (the next one along the row), sampled at the frame's time. Both
checkers answer every frame; the figures are the CPU per check and how many checks the
certificate answered; the answers must agree (the run fails otherwise).

  bin/ws-env python src/hrc_demo/scripts/bench_obstacle_checks.py [--takes N] [--json OUT]
"""
import argparse
import pathlib
import sys
import time

import numpy as np

from bi_cli import existing_output, write_json

ROOT = pathlib.Path(__file__).resolve().parents[3]
DATA = ROOT / "src" / "bi_intent_ros" / "data" / "mrl1_default"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--takes", type=int, default=0, help="test takes to replay (0: all)")
    ap.add_argument("--json", default=None, help="write the figures here (refuses to overwrite)")
    args = ap.parse_args(argv)
    if args.json:
        existing_output(args.json)

    from bi_intent.dataset import load_dataset
    from hrc_demo.planning import LibraryPlanner
    from hrc_demo.poses import task_poses
    from ur5_virtual_obstacle.policy import ObstaclePolicy

    ds = load_dataset(DATA)
    T = ds.scene.base_T_camera
    targets = {o.name: np.asarray(o.position, float) for o in ds.scene.objects}
    names = [o.name for o in ds.scene.objects]
    poses = task_poses()
    takes = ds.split("test")[: args.takes or None]
    with_cert, peer = LibraryPlanner(time_limit=1.0), LibraryPlanner(time_limit=1.0)
    peer.certificate = False
    paths = {}
    cpu = {"certificate": 0.0, "every check": 0.0}
    checks, invalid = 0, 0
    for take in takes:
        target = take.main_target
        other = names[(names.index(target) + 1) % len(names)]
        if other not in paths:
            r = with_cert.plan(poses.home, poses.grasp[other][0], [])
            if not r.success:
                sys.exit(f"bench_obstacle_checks: no approach to {other}: {r.reason}")
            paths[other] = r.path
        path = paths[other]
        wrist = take.points["wrist"] @ T[:3, :3].T + T[:3, 3]
        policy = ObstaclePolicy()
        for k, t in enumerate(take.t - take.t[0]):
            w = wrist[k] if np.all(np.isfinite(wrist[k])) else None
            confident = k >= 0.3 * len(take)
            ob = policy.decide(float(t), w, target if confident else "", 1.0 if confident else 0.0,
                               targets)
            if ob.spheres is None:
                continue
            spheres = list(zip(ob.spheres.centers, ob.spheres.radii))
            tp = float(t) % path.duration
            q = np.array([np.interp(tp, path.times, path.positions[:, j]) for j in range(6)])
            t0 = time.process_time()
            a = with_cert.valid(path, tp, spheres, q)
            t1 = time.process_time()
            b = peer.valid(path, tp, spheres, q)
            t2 = time.process_time()
            cpu["certificate"] += t1 - t0
            cpu["every check"] += t2 - t1
            if a != b:
                sys.exit(f"bench_obstacle_checks: {take.id} frame {k}: the certificate said {a}, "
                         f"the whole check {b}")
            checks += 1
            invalid += int(not a)
    answered = with_cert.certified
    out = {"takes": len(takes), "checks": checks, "invalid": invalid,
           "answered_by_certificate": answered,
           "cpu_ms_per_check": {k: 1000.0 * v / max(checks, 1) for k, v in cpu.items()}}
    print(f"[obstacle checks] {len(takes)} takes, {checks} checks ({invalid} invalid), "
          f"{answered} answered by the certificate ({100.0 * answered / max(checks, 1):.1f} %)")
    for k, v in out["cpu_ms_per_check"].items():
        print(f"  {k:12s} {v:6.3f} ms CPU per check")
    if args.json:
        write_json(args.json, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
